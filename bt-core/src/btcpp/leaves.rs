//! BT.CPP's built-in leaves: `AlwaysSuccess`, `AlwaysFailure`, `Sleep`.

use crate::{Children, ControlNode, Status};
use std::ops::RangeInclusive;
use std::time::Duration;

/// BT.CPP `AlwaysSuccess` / `AlwaysFailure`: a leaf that returns a fixed status.
#[derive(Debug)]
pub struct Always(pub Status);

impl<C> ControlNode<C> for Always {
    fn tick(&mut self, _ctx: &mut C, _children: &mut Children<'_, C>) -> Status {
        self.0
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        0..=0
    }
}

/// BT.CPP `Sleep msec=T`: a leaf that runs until T has passed since it started
/// (succeeding at once if T is zero). Time is the tree's clock.
#[derive(Debug)]
pub struct Sleep {
    duration: Duration,
    since: Duration,
}

impl Sleep {
    /// BT.CPP's port `msec`.
    pub fn new(duration: Duration) -> Self {
        Sleep {
            duration,
            since: Duration::ZERO,
        }
    }
}

impl<C> ControlNode<C> for Sleep {
    fn tick(&mut self, _ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let now = children.now();
        if children.previous_status() != Some(Status::Running) {
            if self.duration.is_zero() {
                return Status::Success;
            }
            self.since = now;
            return Status::Running;
        }
        if now.saturating_sub(self.since) >= self.duration {
            Status::Success
        } else {
            Status::Running
        }
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        0..=0
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("msec".into(), self.duration.as_millis().to_string())]
    }
}
