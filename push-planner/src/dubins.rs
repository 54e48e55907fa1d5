//! Dubins shortest paths (forward only, the six words), after Walker's reference library.

use crate::Error;
use push_mechanics::{normalize_angle, Pose2, Vector2};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The six Dubins words, in the reference library's order (L: left, R: right, S: straight).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum DubinsWord {
    /// Left, straight, left.
    Lsl,
    /// Left, straight, right.
    Lsr,
    /// Right, straight, left.
    Rsl,
    /// Right, straight, right.
    Rsr,
    /// Right, left, right.
    Rlr,
    /// Left, right, left.
    Lrl,
}

/// One segment of a Dubins path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Segment {
    /// Turning left at the minimum radius.
    Left,
    /// Straight.
    Straight,
    /// Turning right at the minimum radius.
    Right,
}

impl DubinsWord {
    /// All six, in the reference library's order.
    pub const ALL: [DubinsWord; 6] = [
        DubinsWord::Lsl,
        DubinsWord::Lsr,
        DubinsWord::Rsl,
        DubinsWord::Rsr,
        DubinsWord::Rlr,
        DubinsWord::Lrl,
    ];

    /// The word's three segments.
    pub fn segments(self) -> [Segment; 3] {
        use Segment::*;
        match self {
            DubinsWord::Lsl => [Left, Straight, Left],
            DubinsWord::Lsr => [Left, Straight, Right],
            DubinsWord::Rsl => [Right, Straight, Left],
            DubinsWord::Rsr => [Right, Straight, Right],
            DubinsWord::Rlr => [Right, Left, Right],
            DubinsWord::Lrl => [Left, Right, Left],
        }
    }
}

/// Rounding slack of the words' formulas: a squared length down to `-SQ_SLACK` is 0,
/// and a turn within `ANGLE_SLACK` rad of a full circle is no turn. Between poses on one
/// straight line or arc rounding leaves p² ≈ −1e-17 and arcs of −1e-8, which would drop
/// the word or wrap to full circles (a 10 cm straight push came out as a 3 m loop).
const SQ_SLACK: f64 = 1e-12;
const ANGLE_SLACK: f64 = 1e-6;

/// `x` in [0, 2π), a turn within [`ANGLE_SLACK`] of a full circle being none.
fn mod2pi(x: f64) -> f64 {
    let m = x - 2.0 * PI * (x / (2.0 * PI)).floor();
    if m > 2.0 * PI - ANGLE_SLACK {
        0.0
    } else {
        m
    }
}

struct Intermediate {
    alpha: f64,
    beta: f64,
    d: f64,
    sa: f64,
    sb: f64,
    ca: f64,
    cb: f64,
    c_ab: f64,
    d_sq: f64,
}

impl Intermediate {
    fn new(q0: Pose2, q1: Pose2, rho: f64) -> Self {
        let (dx, dy) = (q1.x - q0.x, q1.y - q0.y);
        let d = (dx * dx + dy * dy).sqrt() / rho;
        let theta = if d > 0.0 { mod2pi(dy.atan2(dx)) } else { 0.0 };
        let alpha = mod2pi(q0.theta - theta);
        let beta = mod2pi(q1.theta - theta);
        Intermediate {
            alpha,
            beta,
            d,
            sa: alpha.sin(),
            sb: beta.sin(),
            ca: alpha.cos(),
            cb: beta.cos(),
            c_ab: (alpha - beta).cos(),
            d_sq: d * d,
        }
    }

    /// Normalised segment lengths of `word`, or `None` if it cannot connect.
    fn word(&self, word: DubinsWord) -> Option<[f64; 3]> {
        let Intermediate {
            alpha,
            beta,
            d,
            sa,
            sb,
            ca,
            cb,
            c_ab,
            d_sq,
        } = *self;
        match word {
            DubinsWord::Lsl => {
                let p_sq = 2.0 + d_sq - 2.0 * c_ab + 2.0 * d * (sa - sb);
                (p_sq >= -SQ_SLACK).then(|| {
                    let t1 = (cb - ca).atan2(d + sa - sb);
                    [mod2pi(t1 - alpha), p_sq.max(0.0).sqrt(), mod2pi(beta - t1)]
                })
            }
            DubinsWord::Rsr => {
                let p_sq = 2.0 + d_sq - 2.0 * c_ab + 2.0 * d * (sb - sa);
                (p_sq >= -SQ_SLACK).then(|| {
                    let t1 = (ca - cb).atan2(d - sa + sb);
                    [mod2pi(alpha - t1), p_sq.max(0.0).sqrt(), mod2pi(t1 - beta)]
                })
            }
            DubinsWord::Lsr => {
                let p_sq = -2.0 + d_sq + 2.0 * c_ab + 2.0 * d * (sa + sb);
                (p_sq >= -SQ_SLACK).then(|| {
                    let p = p_sq.max(0.0).sqrt();
                    let t0 = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
                    [mod2pi(t0 - alpha), p, mod2pi(t0 - mod2pi(beta))]
                })
            }
            DubinsWord::Rsl => {
                let p_sq = -2.0 + d_sq + 2.0 * c_ab - 2.0 * d * (sa + sb);
                (p_sq >= -SQ_SLACK).then(|| {
                    let p = p_sq.max(0.0).sqrt();
                    let t0 = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
                    [mod2pi(alpha - t0), p, mod2pi(beta - t0)]
                })
            }
            DubinsWord::Rlr => {
                let t0 = (6.0 - d_sq + 2.0 * c_ab + 2.0 * d * (sa - sb)) / 8.0;
                let phi = (ca - cb).atan2(d - sa + sb);
                (t0.abs() <= 1.0).then(|| {
                    let p = mod2pi(2.0 * PI - t0.acos());
                    let t = mod2pi(alpha - phi + mod2pi(p / 2.0));
                    [t, p, mod2pi(alpha - beta - t + mod2pi(p))]
                })
            }
            DubinsWord::Lrl => {
                let t0 = (6.0 - d_sq + 2.0 * c_ab + 2.0 * d * (sb - sa)) / 8.0;
                let phi = (ca - cb).atan2(d + sa - sb);
                (t0.abs() <= 1.0).then(|| {
                    let p = mod2pi(2.0 * PI - t0.acos());
                    let t = mod2pi(-alpha - phi + p / 2.0);
                    [t, p, mod2pi(mod2pi(beta) - alpha - t + mod2pi(p))]
                })
            }
        }
    }
}

/// A forward-only, curvature-bounded path between two poses (world frame): three
/// segments, each a turn at radius ρ or a straight line.
///
/// ```
/// use push_planner::{DubinsPath, DubinsWord};
/// use push_mechanics::Pose2;
/// let a = Pose2::new(0.0, 0.0, 0.0).unwrap();
/// let b = Pose2::new(1.0, 0.0, 0.0).unwrap();
/// let path = DubinsPath::shortest(a, b, 0.47).unwrap();
/// assert_eq!(path.word(), DubinsWord::Lsl); // a straight line is LSL with empty turns
/// assert!((path.length() - 1.0).abs() < 1e-12);
/// let mid = path.sample(0.5);
/// assert!((mid.x - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DubinsPath {
    start: Pose2,
    rho: f64,
    word: DubinsWord,
    params: [f64; 3],
}

fn check(q: Pose2, rho: f64) -> Result<Pose2, Error> {
    if !(rho.is_finite() && rho > 0.0) {
        return Err(Error::BadRadius(rho));
    }
    Ok(q.validated()?)
}

impl DubinsPath {
    /// The shortest of the six words from `q0` to `q1` at turning radius `rho`.
    pub fn shortest(q0: Pose2, q1: Pose2, rho: f64) -> Result<Self, Error> {
        let (q0, q1) = (check(q0, rho)?, check(q1, rho)?);
        let inter = Intermediate::new(q0, q1, rho);
        let mut best: Option<(f64, DubinsWord, [f64; 3])> = None;
        for word in DubinsWord::ALL {
            if let Some(p) = inter.word(word) {
                let cost = p[0] + p[1] + p[2];
                if best.is_none_or(|b| cost < b.0) {
                    best = Some((cost, word, p));
                }
            }
        }
        // LSL always exists (p² ≥ 0 by the triangle inequality), so `best` is set.
        let (_, word, params) = best.ok_or(Error::NoPath(DubinsWord::Lsl))?;
        Ok(DubinsPath {
            start: q0,
            rho,
            word,
            params,
        })
    }

    /// The path of one word, or [`Error::NoPath`] if that word cannot connect the poses.
    pub fn with_word(q0: Pose2, q1: Pose2, rho: f64, word: DubinsWord) -> Result<Self, Error> {
        let (q0, q1) = (check(q0, rho)?, check(q1, rho)?);
        let params = Intermediate::new(q0, q1, rho)
            .word(word)
            .ok_or(Error::NoPath(word))?;
        Ok(DubinsPath {
            start: q0,
            rho,
            word,
            params,
        })
    }

    /// One arc of `angle` (rad, its magnitude; at most a full turn) at radius `rho` from
    /// `q0`, turning left or right: a word with empty second and third segments.
    ///
    /// ```
    /// use push_planner::{DubinsPath, DubinsWord};
    /// use push_mechanics::{Pose2, TurnDirection};
    /// let q0 = Pose2::new(0.0, 0.0, 0.0).unwrap();
    /// let quarter = DubinsPath::arc(q0, 0.5, TurnDirection::Right, std::f64::consts::FRAC_PI_2).unwrap();
    /// assert_eq!(quarter.word(), DubinsWord::Rsr);
    /// let end = quarter.end();
    /// assert!((end.x - 0.5).abs() < 1e-12 && (end.y + 0.5).abs() < 1e-12);
    /// assert!(DubinsPath::arc(q0, 0.5, TurnDirection::Left, f64::NAN).is_err());
    /// ```
    pub fn arc(
        q0: Pose2,
        rho: f64,
        direction: push_mechanics::TurnDirection,
        angle: f64,
    ) -> Result<Self, Error> {
        let q0 = check(q0, rho)?;
        let angle = angle.abs();
        if !(angle.is_finite() && angle <= 2.0 * PI) {
            return Err(Error::Config {
                field: "arc angle",
                problem: "must be finite and at most a full turn",
            });
        }
        let word = match direction {
            push_mechanics::TurnDirection::Left => DubinsWord::Lsl,
            push_mechanics::TurnDirection::Right => DubinsWord::Rsr,
        };
        Ok(DubinsPath {
            start: q0,
            rho,
            word,
            params: [angle, 0.0, 0.0],
        })
    }

    /// The heading a forward path at turning radius `rho` arrives with at the point `p`
    /// when the heading there is free and the path is one turn then a straight (the
    /// shortest such path, left or right): the path that ends straight, so a tracker a
    /// little off it can still rejoin before the end. `None` where `p` lies inside both
    /// turning circles (only a turn-turn path reaches it) or an input is not finite.
    ///
    /// ```
    /// use push_planner::DubinsPath;
    /// use push_mechanics::{Pose2, Vector2};
    /// // A point straight ahead is reached straight; (0.5, 2) after a quarter turn left at
    /// // ρ = 0.5 and 1.5 m straight on.
    /// let q0 = Pose2::new(0.0, 0.0, 0.0).unwrap();
    /// assert!(DubinsPath::heading_to_point(q0, Vector2::new(2.0, 0.0), 0.5).unwrap().abs() < 1e-12);
    /// let h = DubinsPath::heading_to_point(q0, Vector2::new(0.5, 2.0), 0.5).unwrap();
    /// assert!((h - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    /// ```
    pub fn heading_to_point(q0: Pose2, p: Vector2<f64>, rho: f64) -> Option<f64> {
        if !(rho.is_finite() && rho > 0.0 && p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let q0 = q0.validated().ok()?;
        let (s, c) = q0.theta.sin_cos();
        // Left turn (+1) and right turn (−1): the circle's centre, the tangent from it to
        // `p`, and the length of the arc plus the straight.
        let mut best: Option<(f64, f64)> = None;
        for turn in [1.0, -1.0] {
            let centre = Vector2::new(q0.x - turn * rho * s, q0.y + turn * rho * c);
            let d = (p - centre).norm();
            if d < rho {
                continue;
            }
            let bearing = (p.y - centre.y).atan2(p.x - centre.x);
            let heading = bearing - turn * (rho / d).acos() + turn * 0.5 * PI;
            let arc = (turn * (heading - q0.theta)).rem_euclid(2.0 * PI) * rho;
            let length = arc + (d * d - rho * rho).sqrt();
            if best.is_none_or(|b| length < b.0) {
                best = Some((length, normalize_angle(heading)));
            }
        }
        best.map(|b| b.1)
    }

    /// A cheap lower bound on any Dubins path's length between two poses: their distance.
    pub fn lower_bound(q0: Pose2, q1: Pose2) -> f64 {
        q0.distance(q1)
    }

    /// The word.
    pub fn word(&self) -> DubinsWord {
        self.word
    }
    /// The turning radius (m).
    pub fn rho(&self) -> f64 {
        self.rho
    }
    /// The start pose.
    pub fn start(&self) -> Pose2 {
        self.start
    }
    /// Segment lengths (m).
    pub fn segment_lengths(&self) -> [f64; 3] {
        self.params.map(|p| p * self.rho)
    }
    /// Segment lengths divided by ρ (the reference library's `param`).
    pub fn normalized_params(&self) -> [f64; 3] {
        self.params
    }
    /// Total length (m).
    pub fn length(&self) -> f64 {
        (self.params[0] + self.params[1] + self.params[2]) * self.rho
    }
    /// The end pose.
    pub fn end(&self) -> Pose2 {
        self.sample(self.length())
    }

    /// The signed curvature (1/m) at arc length `s`: +1/ρ left, −1/ρ right, 0 straight.
    pub fn curvature_at(&self, s: f64) -> f64 {
        let t = (s / self.rho).clamp(0.0, self.params.iter().sum());
        let seg = if t < self.params[0] {
            0
        } else if t < self.params[0] + self.params[1] {
            1
        } else {
            2
        };
        match self.word.segments()[seg] {
            Segment::Left => 1.0 / self.rho,
            Segment::Right => -1.0 / self.rho,
            Segment::Straight => 0.0,
        }
    }

    /// The pose at arc length `s` (m), clamped to `[0, length]`; heading in (−π, π].
    pub fn sample(&self, s: f64) -> Pose2 {
        let t = (s / self.rho).clamp(0.0, self.params.iter().sum());
        let segs = self.word.segments();
        let q0 = [0.0, 0.0, self.start.theta];
        let q1 = segment(self.params[0], q0, segs[0]);
        let q2 = segment(self.params[1], q1, segs[1]);
        let q = if t < self.params[0] {
            segment(t, q0, segs[0])
        } else if t < self.params[0] + self.params[1] {
            segment(t - self.params[0], q1, segs[1])
        } else {
            segment(t - self.params[0] - self.params[1], q2, segs[2])
        };
        Pose2 {
            x: q[0] * self.rho + self.start.x,
            y: q[1] * self.rho + self.start.y,
            theta: normalize_angle(q[2]),
        }
    }

    /// Poses every `step` metres from the start, plus the end pose (so consecutive samples
    /// are at most `step` apart along the path).
    pub fn sample_every(&self, step: f64) -> Result<Vec<(f64, Pose2)>, Error> {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::BadStep {
                what: "sampling step",
                value: step,
            });
        }
        let length = self.length();
        let n = (length / step).ceil();
        if n.is_nan() || n >= crate::MAX_PATH_CHECKS as f64 {
            return Err(Error::TooLarge {
                what: "Dubins path samples",
                size: n,
                limit: crate::MAX_PATH_CHECKS,
            });
        }
        let n = n as usize;
        let mut out = Vec::with_capacity(n + 1);
        for i in 0..n {
            let s = i as f64 * step;
            out.push((s, self.sample(s)));
        }
        out.push((length, self.end()));
        Ok(out)
    }
}

/// Moves along one unit-radius segment by `t` from `qi` (the reference library's
/// `dubins_segment`).
fn segment(t: f64, qi: [f64; 3], kind: Segment) -> [f64; 3] {
    let (st, ct) = qi[2].sin_cos();
    let q = match kind {
        Segment::Left => [(qi[2] + t).sin() - st, -(qi[2] + t).cos() + ct, t],
        Segment::Right => [-(qi[2] - t).sin() + st, (qi[2] - t).cos() - ct, -t],
        Segment::Straight => [ct * t, st * t, 0.0],
    };
    [q[0] + qi[0], q[1] + qi[1], q[2] + qi[2]]
}
