#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod error;
mod input_file;
mod pose;
pub mod seconds;
pub mod settings;
pub use settings::Validate;
mod shape;

pub use error::Error;
pub use input_file::{
    read_user_file, read_user_text, FileProblem, MAX_DATA_BYTES, MAX_SETTINGS_BYTES,
};
pub use nalgebra::{Isometry2, Vector2};
pub use pose::{integrate_arc, normalize_angle, Pose2, Unicycle, MAX_COORDINATE};
pub use shape::{ObjectShape, Side, MAX_REGULAR_SIDES};
mod tolerance;
pub use tolerance::PoseTolerance;
mod cone;
mod contact;
mod kinematics;
mod pusher;
mod reference;
mod side_contact;
mod sliding_turn;

pub use cone::MotionCone;
pub use contact::{
    contact_offset, ideal_robot_pose, object_pose_in_contact, proper_contact, ContactFault,
    ContactTolerance, ProperContact,
};
pub use kinematics::{Discretization, StickingModel};
pub use pusher::{PusherGeometry, VelocityLimits};
pub use reference::{ReferenceSample, ReferenceTrajectory};
pub use side_contact::SideContact;
pub use sliding_turn::{SlidingTurn, TurnDirection};
mod collide;
mod plant;
mod rng;

pub use plant::{ContactMode, ContactState, PlantParams, PoseNoise, QuasiStaticPlant, StepOutcome};
pub use rng::SplitMix64;

mod polygon;
pub use polygon::{polygon_distance, separation, ConvexPolygon};
mod mismatch;
pub use mismatch::{Actuator, ModelMismatch, MAX_DELAY};
