//! Manipulation primitives: the ways the robot moves the object while holding one contact.
//!
//! A primitive owns its contact (one of [`Planner::contact_modes`](crate::Planner::contact_modes),
//! named by its index), the robot+object footprint its motions sweep, its turning limit
//! from push-mechanics (the contact's motion cone, or the sliding model), its motions (the
//! lattice steps the search takes off the guide's path, with free end poses, and the
//! joins that bring a push back onto it), the object along them and how a plan's action
//! carries them out ([`PushMotion`]). The A* layer asks primitives for all of it; a new
//! way of pushing is one new file here, registered in [`Planner::new`](crate::Planner::new)
//! (see "Adding a primitive" in docs/ARCHITECTURE.md). The escape and placement pushes
//! still build their straight and turning pushes themselves, at the pushing radius.

mod side_push;
mod sliding_turn;

pub(crate) use side_push::along_arc;

pub use side_push::SidePush;
pub use sliding_turn::SlidingTurnPush;

use crate::{DubinsPath, Footprint, PushMotion};
use push_mechanics::{Pose2, SideContact};

/// One way of pushing the object in one contact: what the planner's search may do with it.
///
/// Every motion is a forward, curvature-bounded path of the robot's axle centre (world
/// frame) along which the object stays on the bumper; the object along it is
/// [`Primitive::pushing_state`]'s, and [`Primitive::motion`] says how a plan's action
/// carries it out (a sticking push the MPC tracks, or a commanded sliding turn).
///
/// ```
/// use push_planner::{Primitive, SidePush};
/// use push_mechanics::*;
/// let contact = SideContact::new(&ObjectShape::square(0.09).unwrap(), 2,
///     &PusherGeometry::turtlebot3_burger(), 0.2).unwrap();
/// let push = SidePush::new(contact, 0.47, 0.1).unwrap();
/// let from = Pose2::new(0.0, 0.0, 0.0).unwrap();
/// // Straight, left and right, each one lattice step long.
/// let steps = push.steps(from);
/// assert_eq!(steps.len(), 3);
/// assert!(steps.iter().all(|p| (p.length() - 0.1).abs() < 1e-9));
/// // A join to a pose ahead at the pushing radius.
/// let to = Pose2::new(1.0, 0.2, 0.3).unwrap();
/// assert!(push.join(from, to).unwrap().rho() == 0.47);
/// ```
pub trait Primitive: std::fmt::Debug + Send + Sync {
    /// Its name, as logs and pictures show it.
    fn name(&self) -> &'static str;
    /// The contact it pushes with.
    fn contact(&self) -> &SideContact;
    /// Robot and object together while it pushes (robot frame): what its motions sweep.
    fn footprint(&self) -> &Footprint;
    /// Its tightest turn (m): no motion of it curves more. For a sticking push the
    /// contact's motion cone allows it (no slip).
    fn turning_radius(&self) -> f64;
    /// How a plan's action carries out its motions; [`PushMotion::Sticking`] motions keep
    /// the contact mode they start in.
    fn motion(&self) -> PushMotion;
    /// The pushing state (object centre, robot heading; world frame) `s` metres along
    /// `path`, one of its motions.
    fn pushing_state(&self, path: &DubinsPath, s: f64) -> Pose2;
    /// The motions of one lattice step from the robot at `from` (world frame), ending
    /// wherever they end: the search's successors off the guide's path.
    fn steps(&self, from: Pose2) -> Vec<DubinsPath>;
    /// The motion from the robot at `from` to the robot at `to` (world frame), if this
    /// primitive can make one: how a push rejoins the guide's path or reaches the target.
    fn join(&self, from: Pose2, to: Pose2) -> Option<DubinsPath>;
    /// Its motion that ends with the robot at `end` (world frame), if it has one whose
    /// start it does not choose: how the search aims a primitive that joins no two poses
    /// (the sliding turn) at the target. None by default.
    fn ending_at(&self, end: Pose2) -> Option<DubinsPath> {
        let _ = end;
        None
    }
}
