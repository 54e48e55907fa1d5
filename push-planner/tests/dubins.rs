//! Dubins paths against Walker's reference C library (fixtures from
//! `conformance/generate_dubins.py`): words, lengths and sampled poses within 1e-9.
#![allow(clippy::needless_range_loop)]

use push_mechanics::Pose2;
use push_planner::{DubinsPath, DubinsWord, Error};
use serde::Deserialize;
use std::f64::consts::PI;

#[derive(Deserialize)]
struct Fixture {
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    q0: [f64; 3],
    q1: [f64; 3],
    rho: f64,
    words: Vec<Option<[f64; 3]>>,
    error: i32,
    #[serde(rename = "type")]
    word: Option<usize>,
    param: Option<[f64; 3]>,
    length: Option<f64>,
    samples: Option<Vec<[f64; 4]>>,
}

fn pose(q: [f64; 3]) -> Pose2 {
    Pose2::new(q[0], q[1], q[2]).unwrap()
}

fn angle_close(a: f64, b: f64) -> bool {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d) < 1e-9
}

#[test]
fn matches_walkers_reference_library() {
    let fixture: Fixture =
        serde_json::from_str(include_str!("fixtures/dubins_walker.json")).unwrap();
    assert!(fixture.cases.len() > 4000);
    let mut checked_samples = 0;
    for (i, c) in fixture.cases.iter().enumerate() {
        let (q0, q1) = (pose(c.q0), pose(c.q1));
        for (w, expected) in DubinsWord::ALL.iter().zip(&c.words) {
            match (DubinsPath::with_word(q0, q1, c.rho, *w), expected) {
                (Ok(p), Some(e)) => {
                    for k in 0..3 {
                        let (a, b) = (p.normalized_params()[k], e[k]);
                        // Turn lengths are angles: 0 and 2π are the same turn.
                        let close = (a - b).abs() < 1e-9
                            || (k != 1 || *w == DubinsWord::Rlr || *w == DubinsWord::Lrl)
                                && angle_close(a, b);
                        assert!(close, "case {i} {w:?} param {k}: {a} vs {b}");
                    }
                }
                (Err(Error::NoPath(_)), None) => {}
                (got, want) => panic!("case {i} {w:?}: {got:?} vs {want:?}"),
            }
        }
        assert_eq!(
            c.error, 0,
            "the library finds a shortest path for every finite case"
        );
        let p = DubinsPath::shortest(q0, q1, c.rho).unwrap();
        // Equal-length words (e.g. LSL and LSR for straight ahead) may tie within rounding:
        // either is the same geometry, checked below by length and samples.
        let param = if DubinsWord::ALL[c.word.unwrap()] == p.word() {
            c.param.unwrap()
        } else {
            let w = DubinsWord::ALL.iter().position(|w| *w == p.word()).unwrap();
            c.words[w].unwrap()
        };
        for k in 0..3 {
            assert!(
                (p.normalized_params()[k] - param[k]).abs() < 1e-9
                    || angle_close(p.normalized_params()[k], param[k])
            );
        }
        let length = c.length.unwrap();
        assert!(
            (p.length() - length).abs() < 1e-9 * length.max(1.0),
            "case {i}: {} vs {length}",
            p.length()
        );
        for s in c.samples.as_ref().unwrap() {
            let q = p.sample(s[0]);
            let scale = c.rho.max(1.0);
            assert!(
                (q.x - s[1]).abs() < 1e-9 * scale && (q.y - s[2]).abs() < 1e-9 * scale,
                "case {i} at {}: {q:?} vs {s:?}",
                s[0]
            );
            assert!(
                angle_close(q.theta, s[3]),
                "case {i} heading {} vs {}",
                q.theta,
                s[3]
            );
            checked_samples += 1;
        }
    }
    assert!(checked_samples > 25_000);
}

#[test]
fn paths_end_where_asked_and_respect_the_radius() {
    let a = Pose2::new(0.3, -0.2, 2.0).unwrap();
    let b = Pose2::new(-1.0, 1.5, -0.5).unwrap();
    for rho in [0.1, 0.47, 2.0] {
        let p = DubinsPath::shortest(a, b, rho).unwrap();
        let end = p.end();
        assert!(end.distance(b) < 1e-9 && angle_close(end.theta, b.theta));
        assert!(p.length() >= DubinsPath::lower_bound(a, b) - 1e-12);
        let samples = p.sample_every(0.01).unwrap();
        for w in samples.windows(2) {
            assert!(w[0].1.distance(w[1].1) <= 0.01 + 1e-12);
            // Heading change per arc length never exceeds 1/ρ.
            let dth = push_mechanics::normalize_angle(w[1].1.theta - w[0].1.theta).abs();
            assert!(dth <= (w[1].0 - w[0].0) / rho + 1e-9);
        }
    }
    assert!(matches!(
        DubinsPath::shortest(a, b, 0.0),
        Err(Error::BadRadius(_))
    ));
    assert!(matches!(
        DubinsPath::shortest(a, b, f64::NAN),
        Err(Error::BadRadius(_))
    ));
    assert!(DubinsPath::shortest(
        Pose2 {
            x: f64::INFINITY,
            y: 0.0,
            theta: 0.0
        },
        b,
        1.0
    )
    .is_err());
    let p = DubinsPath::shortest(a, b, 0.5).unwrap();
    assert!(p.sample_every(0.0).is_err());
}

/// Between collinear poses rounding leaves a turn of about −1e-17 rad, which wrapped to a
/// full circle: a 10 cm straight push at heading 0.016 came out as a 3.05 m loop.
#[test]
fn regression_a_straight_push_is_not_a_full_circle() {
    let rho = 0.47;
    let mut worst: f64 = 0.0;
    for k in 0..2000 {
        let heading = -3.1 + 6.2 * k as f64 / 2000.0;
        let a = Pose2::new(0.575 + 0.1 * k as f64 / 7.0, 0.3497, heading).unwrap();
        for length in [0.1, 0.25, 0.5] {
            let b = Pose2::new(
                a.x + length * heading.cos(),
                a.y + length * heading.sin(),
                heading,
            )
            .unwrap();
            let path = DubinsPath::shortest(a, b, rho).unwrap();
            worst = worst.max(path.length() - length);
            // An arc of the radius, as the planner's free-end pushes and escapes build it.
            let phi = length / rho;
            let (s, c) = heading.sin_cos();
            let (ahead, aside) = (rho * phi.sin(), rho * (1.0 - phi.cos()));
            let end = Pose2::new(
                a.x + c * ahead - s * aside,
                a.y + s * ahead + c * aside,
                push_mechanics::normalize_angle(heading + phi),
            )
            .unwrap();
            let arc = DubinsPath::shortest(a, end, rho).unwrap();
            worst = worst.max(arc.length() - length);
        }
    }
    assert!(worst < 1e-6, "a path {worst} m longer than the push");
}

proptest::proptest! {
    /// `heading_to_point`: the path to the point at that heading is one turn and a straight
    /// (its third segment vanishes), and no heading of 720 reaches the point by a shorter
    /// Dubins path when the point lies beyond 3ρ of both turning circles (there a turn and
    /// a straight is the shortest way to a point); `None` only inside both circles.
    #[test]
    fn heading_to_point_ends_straight_and_is_shortest(
        x in -3.0f64..3.0, y in -3.0f64..3.0, th in -PI..PI,
        px in -3.0f64..3.0, py in -3.0f64..3.0, rho in 0.1f64..1.0,
    ) {
        let q0 = Pose2::new(x, y, th).unwrap();
        let p = push_mechanics::Vector2::new(px, py);
        let (s, c) = th.sin_cos();
        let left = (p - push_mechanics::Vector2::new(x - rho * s, y + rho * c)).norm();
        let right = (p - push_mechanics::Vector2::new(x + rho * s, y - rho * c)).norm();
        let Some(h) = DubinsPath::heading_to_point(q0, p, rho) else {
            proptest::prop_assert!(left < rho && right < rho);
            return Ok(());
        };
        let end = Pose2::new(px, py, h).unwrap();
        let cs = [DubinsWord::Lsl, DubinsWord::Lsr, DubinsWord::Rsr, DubinsWord::Rsl]
            .into_iter()
            .filter_map(|w| DubinsPath::with_word(q0, end, rho, w).ok())
            .filter(|path| path.segment_lengths()[2] < 1e-6)
            .map(|path| path.length())
            .fold(f64::INFINITY, f64::min);
        proptest::prop_assert!(cs.is_finite(), "no turn-and-straight path at {h}");
        if left > 3.0 * rho && right > 3.0 * rho {
            let best = (0..720)
                .map(|k| {
                    let e = Pose2::new(px, py, -PI + PI * k as f64 / 360.0).unwrap();
                    DubinsPath::shortest(q0, e, rho).unwrap().length()
                })
                .fold(f64::INFINITY, f64::min);
            proptest::prop_assert!(cs <= best + 1e-9, "{cs} against {best}");
        }
    }
}
