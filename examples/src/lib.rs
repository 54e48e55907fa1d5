//! Scenario files and an episode driver shared by the examples and their tests.
//!
//! The scenario format and its episode driver live in push-coordinator
//! ([`push_coordinator::scenario`], fields in its docs); this crate re-exports them.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

/// The repository README's examples, compiled and run as doctests (this crate is not
/// published, so it may reach outside its folder).
#[doc = include_str!("../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub mod bridge;
pub mod cli;
pub mod families;

pub use push_coordinator::{Episode, GridSpec, MismatchSpec, Scenario};
