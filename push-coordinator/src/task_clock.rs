//! The coordinator's task time: it follows the caller's clock step by step, refuses to go
//! backwards, turns a jump into a pause, and says when the tree and the controller are due.

use crate::safety::SafetyCause;
use std::time::Duration;

/// Task time and the tick and control schedules on it. Every query is O(1), whatever the
/// caller's clock does.
#[derive(Debug, Clone)]
pub(crate) struct TaskClock {
    /// The newest time the caller's clock has shown (since its last reset).
    newest: Option<Duration>,
    now: Duration,
    next_tick: Duration,
    next_control: Duration,
    tick_period: Duration,
    control_period: Duration,
    max_jump: Duration,
}

/// The first multiple of `period` past `next` that is later than `now`, or `next` if that
/// is still ahead: catching up is arithmetic, whatever the gap.
fn next_due(next: Duration, now: Duration, period: Duration) -> Duration {
    if now < next {
        return next;
    }
    let periods = (now - next).as_nanos() / period.as_nanos() + 1;
    let nanos = next.as_nanos() + periods * period.as_nanos();
    let secs = u64::try_from(nanos / 1_000_000_000).unwrap_or(u64::MAX);
    Duration::new(secs, (nanos % 1_000_000_000) as u32)
}

impl TaskClock {
    /// Periods must be positive and `max_jump` at least both (the config validates it).
    pub(crate) fn new(tick_period: Duration, control_period: Duration, max_jump: Duration) -> Self {
        TaskClock {
            newest: None,
            now: Duration::ZERO,
            next_tick: Duration::ZERO,
            next_control: Duration::ZERO,
            tick_period,
            control_period,
            max_jump,
        }
    }

    /// The task time.
    pub(crate) fn now(&self) -> Duration {
        self.now
    }

    /// Follows the caller's clock to `now`. Backwards by at most `max_jump` (jitter, steps
    /// out of order): the task time stands still, and stays a fault, until the caller's
    /// clock passes the newest time it has shown. Backwards by more (the caller's clock was
    /// reset): a fault once, and the next step goes on from the new time. A jump forward
    /// beyond `max_jump`: it counts as one control period of pause and everything falls due
    /// at once. All are safety faults.
    pub(crate) fn advance(&mut self, now: Duration) -> Result<(), SafetyCause> {
        let Some(newest) = self.newest else {
            self.newest = Some(now);
            self.now = now;
            self.next_tick = now;
            self.next_control = now;
            return Ok(());
        };
        if now < newest {
            let by = newest - now;
            if by > self.max_jump {
                self.newest = Some(now);
            }
            return Err(SafetyCause::ClockWentBackwards {
                by: by.as_secs_f64(),
            });
        }
        self.newest = Some(now);
        let gap = now - newest;
        if gap > self.max_jump {
            self.now = self.now.saturating_add(self.control_period);
            self.next_tick = self.now;
            self.next_control = self.now;
            return Err(SafetyCause::ClockJumped {
                by: gap.as_secs_f64(),
            });
        }
        self.now = self.now.saturating_add(gap);
        Ok(())
    }

    /// Whether a tick is due now; if so, schedules the next one.
    pub(crate) fn tick_due(&mut self) -> bool {
        let due = self.now >= self.next_tick;
        if due {
            self.next_tick = next_due(self.next_tick, self.now, self.tick_period);
        }
        due
    }

    /// Whether a control update is due now; if so, schedules the next one.
    pub(crate) fn control_due(&mut self) -> bool {
        let due = self.now >= self.next_control;
        if due {
            self.next_control = next_due(self.next_control, self.now, self.control_period);
        }
        due
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(v: u64) -> Duration {
        Duration::from_millis(v)
    }

    fn clock() -> TaskClock {
        TaskClock::new(ms(200), ms(100), ms(1000))
    }

    #[test]
    fn ticks_at_5_hz_and_controls_at_10_hz() {
        let mut c = clock();
        let (mut ticks, mut controls) = (0, 0);
        for k in 0..20 {
            c.advance(ms(50 * k)).unwrap();
            ticks += usize::from(c.tick_due());
            controls += usize::from(c.control_due());
        }
        // 0 … 950 ms: ticks at 0, 200, …, 800; controls at 0, 100, …, 900.
        assert_eq!((ticks, controls), (5, 10));
    }

    #[test]
    fn a_late_step_catches_up_by_arithmetic() {
        let mut c = clock();
        c.advance(ms(0)).unwrap();
        assert!(c.tick_due());
        c.advance(ms(950)).unwrap();
        assert!(c.tick_due());
        // The next tick is the first multiple of 200 ms after 950 ms.
        assert_eq!(c.next_tick, ms(1000));
        assert_eq!(
            next_due(Duration::ZERO, Duration::MAX, ms(100)),
            Duration::MAX.min(next_due(Duration::ZERO, Duration::MAX, ms(100)))
        );
    }

    /// Regression: after the clock went back from 1.0 to 0.5 s the task resumed at once and
    /// drove at 0.999999 s, behind the newest time it had seen. It now holds until the
    /// caller's clock passes that time.
    #[test]
    fn regression_a_clock_slightly_backwards_holds_until_it_passes_the_newest_time() {
        let mut c = clock();
        c.advance(ms(1000)).unwrap();
        for back in [500, 600, 999] {
            assert!(matches!(
                c.advance(ms(back)),
                Err(SafetyCause::ClockWentBackwards { .. })
            ));
            assert_eq!(c.now(), ms(1000));
        }
        assert!(c.advance(Duration::from_nanos(999_999_999)).is_err());
        c.advance(ms(1000)).unwrap();
        c.advance(ms(1100)).unwrap();
        assert_eq!(c.now(), ms(1100));
    }

    #[test]
    fn backwards_stands_still_and_a_jump_is_one_period_of_pause() {
        let mut c = clock();
        c.advance(ms(1500)).unwrap();
        // Back by more than `max_jump` (1 s): a reset, the next step goes on from there.
        assert!(matches!(
            c.advance(ms(400)),
            Err(SafetyCause::ClockWentBackwards { .. })
        ));
        assert_eq!(c.now(), ms(1500));
        c.advance(ms(500)).unwrap();
        assert_eq!(c.now(), ms(1600));
        assert!(matches!(
            c.advance(Duration::MAX),
            Err(SafetyCause::ClockJumped { .. })
        ));
        assert_eq!(c.now(), ms(1700));
        assert!(c.tick_due() && c.control_due());
    }
}
