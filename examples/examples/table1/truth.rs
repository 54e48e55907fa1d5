//! The ground truth of a check: can the system still follow this plan from the true state?
//!
//! From the true (noise-free) plant state, with the robot's actuation under the same
//! mismatch (commands on their way included), up to three rollouts follow the reference:
//! the MPC at N = 25, the MPC at N = 50 (inputs free over the whole horizon: the best
//! controller we have, not the condition's), and a **Dubins rejoin**: the shortest
//! collision-free pushing path of Alg. 1 to a reference sample, then the reference from
//! there, tracked by the MPC at N = 25. No replanning. Each runs for 7.5 s (or to the
//! reference's end). A rollout succeeds if the plant reports no collision, proper contact is
//! never lost for more than 0.5 s, and at its end the object is within [`END_DISTANCE`] of
//! the nearest sample of the reference, a quarter of the rollout's samples (or the end)
//! past the one nearest at its start (so that a stalled push is no success).
//!
//! The best rollout decides. If the robot is not in proper contact (after a shove), it is
//! first put there, at rest: the state the tree's repositioning would reach. A check where
//! every rollout's MPC failed has no truth; one whose every failing rollout lost contact is
//! marked (`contact_lost`).

use crate::study::per_side;
use push_mechanics::{
    proper_contact, Actuator, ContactTolerance, ObjectShape, PusherGeometry, QuasiStaticPlant,
    ReferenceSample, ReferenceTrajectory, SideContact, Unicycle,
};
use push_mpc::{LtvMpc, MpcConfig};
use push_planner::{CollisionWorld, Feasibility, FeasibilityChecker, FeasibilityConfig};

/// How far (m) the object may end from the nearest reference sample.
pub const END_DISTANCE: f64 = 0.05;
/// Rollout length (samples of 0.1 s).
const STEPS: usize = 75;

/// How a ground-truth rollout ended.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rollout {
    Feasible,
    Collision,
    ContactLost,
    Deviated,
}

/// The truth of one check: `None` if every rollout's MPC failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    /// Feasible (some rollout followed the plan).
    pub feasible: Option<bool>,
    /// Infeasible only because every failing rollout lost contact.
    pub contact_lost: bool,
}

/// The rollouts' controllers and what they need, prepared once per trial.
pub struct GroundTruth {
    shape: ObjectShape,
    pusher: PusherGeometry,
    contacts: Vec<Option<SideContact>>,
    /// Alg. 1 (the paper's, no tube) per side, for the rejoin path.
    rejoin: Vec<Option<FeasibilityChecker>>,
    /// MPC at N = 25 and N = 50 per side.
    mpc: Vec<Option<[LtvMpc; 2]>>,
    obstacles: Vec<push_mechanics::ConvexPolygon>,
    actuator: Actuator,
}

impl GroundTruth {
    /// For `contacts` (per side), pushing radius `radius`, the obstacles, and a robot at
    /// rest under `actuator`'s mismatch.
    pub fn new(
        contacts: &[Option<SideContact>],
        radius: f64,
        obstacles: Vec<push_mechanics::ConvexPolygon>,
        actuator: Actuator,
    ) -> Result<Self, Box<dyn std::error::Error>> {
        let any = contacts
            .iter()
            .flatten()
            .next()
            .ok_or("no side fits on the bumper")?;
        let mpc = |c: &SideContact, n| {
            MpcConfig::builder()
                .pushing(c)
                .horizon(n)
                .build()
                .and_then(LtvMpc::new)
        };
        Ok(GroundTruth {
            shape: any.shape().clone(),
            pusher: any.pusher().clone(),
            rejoin: per_side(contacts, |c| {
                FeasibilityChecker::new(c, radius, FeasibilityConfig::default())
            })?,
            mpc: per_side(contacts, |c| {
                Ok::<_, push_mpc::Error>([mpc(c, 25)?, mpc(c, 50)?])
            })?,
            contacts: contacts.to_vec(),
            obstacles,
            actuator,
        })
    }

    /// The truth for following `reference` from sample `k`, the plant and actuation as
    /// they are (`world`: the collision world Alg. 1 plans the rejoin in).
    pub fn judge(
        &mut self,
        plant: &QuasiStaticPlant,
        actuator: &Actuator,
        reference: &ReferenceTrajectory,
        k: usize,
        world: &CollisionWorld,
    ) -> Truth {
        let side = reference.side();
        let Some(contact) = self.contacts.get(side).cloned().flatten() else {
            return Truth {
                feasible: None,
                contact_lost: false,
            };
        };
        let (mut plant, mut actuator) = (plant.clone(), actuator.clone());
        if !in_contact(&self.shape, &self.pusher, &plant, side) {
            let object = plant.object();
            if plant.place(contact.robot_pose(object), object).is_err() {
                // No room for the robot at the side: the plan cannot be followed.
                return Truth {
                    feasible: Some(false),
                    contact_lost: false,
                };
            }
            actuator = self.actuator.clone();
        }
        let k = k.min(reference.len() - 1);
        let mut outcomes = Vec::new();
        for m in 0..2 {
            match self.rollout(m, &plant, &actuator, reference, reference, k) {
                Some(Rollout::Feasible) => return feasible(),
                Some(r) => outcomes.push(r),
                None => {}
            }
        }
        if let Some(rejoin) = self.rejoin_reference(&plant, reference, world) {
            match self.rollout(0, &plant, &actuator, &rejoin, reference, 0) {
                Some(Rollout::Feasible) => return feasible(),
                Some(r) => outcomes.push(r),
                None => {}
            }
        }
        if outcomes.is_empty() {
            return Truth {
                feasible: None,
                contact_lost: false,
            };
        }
        Truth {
            feasible: Some(false),
            contact_lost: outcomes.iter().all(|&r| r == Rollout::ContactLost),
        }
    }

    /// Alg. 1's rejoin path from the true object pose as a reference (at the speed of the
    /// sample it reaches), then the reference from that sample on; `None` if Alg. 1 finds
    /// no path (or the object is already on the reference: nothing to rejoin).
    fn rejoin_reference(
        &self,
        plant: &QuasiStaticPlant,
        reference: &ReferenceTrajectory,
        world: &CollisionWorld,
    ) -> Option<ReferenceTrajectory> {
        let side = reference.side();
        let checker = self.rejoin.get(side)?.as_ref()?;
        let contact = self.contacts.get(side)?.as_ref()?;
        let Ok(Feasibility::Feasible { index, path, .. }) =
            checker.check(reference, plant.object(), world)
        else {
            return None;
        };
        let samples = reference.samples();
        let v = samples[index].u.v.max(0.02);
        let dt = ReferenceTrajectory::DEFAULT_SAMPLE_TIME;
        let n = (path.length() / (v * dt)).ceil() as usize;
        let model = contact.model();
        let mut out: Vec<ReferenceSample> = (0..n)
            .map(|i| {
                let s = i as f64 * v * dt;
                ReferenceSample {
                    t: i as f64 * dt,
                    state: model.object_state(path.sample(s)),
                    u: Unicycle::new(v, v * path.curvature_at(s)),
                }
            })
            .collect();
        let t0 = samples[index].t - n as f64 * dt;
        out.extend(
            samples[index..]
                .iter()
                .map(|s| ReferenceSample { t: s.t - t0, ..*s }),
        );
        ReferenceTrajectory::new(out, side).ok()
    }

    /// One rollout of `tracked` from sample `k` with the `m`-th MPC (judged against
    /// `reference`); `None` if its MPC failed.
    fn rollout(
        &mut self,
        m: usize,
        plant: &QuasiStaticPlant,
        actuator: &Actuator,
        tracked: &ReferenceTrajectory,
        reference: &ReferenceTrajectory,
        k: usize,
    ) -> Option<Rollout> {
        let side = tracked.side();
        let (mut p, mut a) = (plant.clone(), actuator.clone());
        let steps = STEPS.min(tracked.len().saturating_sub(k).max(1));
        let start = reference.nearest_index(state_of(&p));
        let mut lost = 0;
        let obstacles = &self.obstacles;
        let mpc = &mut self.mpc.get_mut(side)?.as_mut()?[m];
        mpc.reset();
        for i in 0..steps {
            // A failed solve (or a shifted one: the rollout's controller has missed) says
            // nothing about the plan: no truth from this rollout.
            let sol = mpc
                .solve(state_of(&p), tracked, k + i, obstacles)
                .ok()
                .filter(|s| s.status.is_fresh())?;
            // Through the same actuation as the trial's robot (delay, gains, slip).
            a.command(p.time(), sol.command);
            let mut hit = false;
            let until = p.time() + 0.1;
            let driven = a.drive(&mut p, until, |out| {
                hit |= out.robot_collision.is_some() || out.object_collision.is_some();
            });
            if driven.is_err() || hit {
                return Some(Rollout::Collision);
            }
            lost = if in_contact(&self.shape, &self.pusher, &p, side) {
                0
            } else {
                lost + 1
            };
            if lost > 5 {
                return Some(Rollout::ContactLost);
            }
        }
        let end = state_of(&p);
        let nearest = reference.nearest_index(end);
        let progressed = nearest >= (start + steps / 4).min(reference.len() - 1);
        let close = reference.samples()[nearest].state.distance(end) <= END_DISTANCE;
        Some(if progressed && close {
            Rollout::Feasible
        } else {
            Rollout::Deviated
        })
    }
}

/// Robot and object in proper contact on `side`, in the plant's true poses.
fn in_contact(
    shape: &ObjectShape,
    pusher: &PusherGeometry,
    plant: &QuasiStaticPlant,
    side: usize,
) -> bool {
    proper_contact(
        plant.robot(),
        plant.object(),
        shape,
        side,
        pusher,
        ContactTolerance::default(),
    )
    .is_ok_and(|c| c.is_proper())
}

fn feasible() -> Truth {
    Truth {
        feasible: Some(true),
        contact_lost: false,
    }
}

/// The pushing state the MPC sees: object centre and robot heading.
fn state_of(p: &QuasiStaticPlant) -> push_mechanics::Pose2 {
    push_mechanics::Pose2 {
        x: p.object().x,
        y: p.object().y,
        theta: p.robot().theta,
    }
}
