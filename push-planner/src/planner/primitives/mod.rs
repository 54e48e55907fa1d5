//! Manipulation primitives: the ways the robot moves the object while holding one contact.
//!
//! A primitive owns its contact (one of [`Planner::contact_modes`](crate::Planner::contact_modes),
//! named by its index), the robot+object footprint its motions sweep, its turning limit
//! from the contact's motion cone, and its motions: the lattice steps the search takes
//! off the guide's path (free end poses) and the joins that bring a push back onto it.
//! The A* layer asks a primitive for its footprint, its lattice steps and its joins; a new
//! way of pushing is one new file here, registered in [`Planner::new`](crate::Planner::new)
//! (see "Adding a primitive" in docs/ARCHITECTURE.md). The escape and placement pushes
//! still build their straight and turning pushes themselves, at the pushing radius.

mod side_push;

pub(crate) use side_push::along_arc;

pub use side_push::SidePush;

use crate::{DubinsPath, Footprint};
use push_mechanics::{Pose2, SideContact};

/// One way of pushing the object in one contact: what the planner's search may do with it.
///
/// Every motion is a forward, curvature-bounded path of the robot's axle centre (world
/// frame) along which the object stays in the primitive's contact; the object's pose
/// along it follows from [`Primitive::contact`]'s sticking model, so that Alg. 1, the MPC
/// and the timing treat every primitive alike.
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
    /// Its tightest turn (m): no motion of it curves more, and the contact's motion cone
    /// allows every one (no slip).
    fn turning_radius(&self) -> f64;
    /// The motions of one lattice step from the robot at `from` (world frame), ending
    /// wherever they end: the search's successors off the guide's path.
    fn steps(&self, from: Pose2) -> Vec<DubinsPath>;
    /// The motion from the robot at `from` to the robot at `to` (world frame), if this
    /// primitive can make one: how a push rejoins the guide's path or reaches the target.
    fn join(&self, from: Pose2, to: Pose2) -> Option<DubinsPath>;
}
