//! Rates with their 95 % intervals: Wilson's for independent draws, and a bootstrap over
//! trials for rates over checks, which are clustered by trial.

use push_mechanics::SplitMix64;

/// A rate `k / n` with its 95 % Wilson interval: `(rate, low, high)`; NaN for `n = 0`.
pub fn wilson(k: usize, n: usize) -> (f64, f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let (k, n, z) = (k as f64, n as f64, 1.96);
    let p = k / n;
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * ((p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt()) / d;
    (p, (c - h).max(0.0), (c + h).min(1.0))
}

/// A 95 % percentile interval of a rate over checks, resampling whole trials (`(count,
/// total)` per trial): checks within a trial are not independent, and this interval says
/// how much the rate moves with the trials drawn. 2,000 resamples from a fixed seed, so the
/// same checks give the same interval. NaN when no trial has a check.
pub fn cluster_bootstrap(per_trial: &[(usize, usize)]) -> (f64, f64) {
    const RESAMPLES: usize = 2000;
    let m = per_trial.len();
    if per_trial.iter().map(|p| p.1).sum::<usize>() == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mut rng = SplitMix64::new(0x0b00_7572_6170);
    let mut rates: Vec<f64> = (0..RESAMPLES)
        .filter_map(|_| {
            let (mut k, mut n) = (0, 0);
            for _ in 0..m {
                let (a, b) = per_trial[(rng.next_u64() % m as u64) as usize];
                k += a;
                n += b;
            }
            (n > 0).then(|| k as f64 / n as f64)
        })
        .collect();
    rates.sort_by(f64::total_cmp);
    let at = |q: f64| rates[((q * (rates.len() - 1) as f64).round() as usize).min(rates.len() - 1)];
    (at(0.025), at(0.975))
}

/// A rate over checks with both intervals.
#[derive(Clone, Copy, Debug)]
pub struct Rate {
    /// `(rate, low, high)`, Wilson.
    pub wilson: (f64, f64, f64),
    /// `(low, high)`, bootstrap over trials.
    pub boot: (f64, f64),
}

impl Rate {
    /// The rate of `hit` among the checks where `counted`, per trial `(trial, counted, hit)`.
    pub fn over(items: impl Iterator<Item = (u64, bool, bool)>) -> Rate {
        let mut per_trial: std::collections::BTreeMap<u64, (usize, usize)> = Default::default();
        for (trial, counted, hit) in items {
            let e = per_trial.entry(trial).or_default();
            if counted {
                e.1 += 1;
                e.0 += usize::from(hit);
            }
        }
        let pairs: Vec<(usize, usize)> = per_trial.into_values().collect();
        let (k, n) = pairs.iter().fold((0, 0), |(k, n), &(a, b)| (k + a, n + b));
        Rate {
            wilson: wilson(k, n),
            boot: cluster_bootstrap(&pairs),
        }
    }

    /// `12.3 % [10.1, 14.9] [9.8, 15.2]` (Wilson, then bootstrap), or `—`.
    pub fn text(&self) -> String {
        if self.wilson.0.is_nan() {
            return "—".into();
        }
        let w = self.wilson;
        format!(
            "{:.1} % [{:.1}, {:.1}] [{:.1}, {:.1}]",
            100.0 * w.0,
            100.0 * w.1,
            100.0 * w.2,
            100.0 * self.boot.0,
            100.0 * self.boot.1
        )
    }
}

/// `12.3 % [10.1, 14.9]`, or `—`.
pub fn pct(v: (f64, f64, f64)) -> String {
    if v.0.is_nan() {
        "—".into()
    } else {
        format!(
            "{:.1} % [{:.1}, {:.1}]",
            100.0 * v.0,
            100.0 * v.1,
            100.0 * v.2
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bootstrap_over_trials_widens_with_clustering() {
        // The same 10 failures in 100 checks: spread over 10 trials, or all in one of them.
        let spread: Vec<(usize, usize)> = (0..10).map(|_| (1, 10)).collect();
        let clustered: Vec<(usize, usize)> =
            (0..10).map(|t| (if t == 0 { 10 } else { 0 }, 10)).collect();
        let (a, b) = cluster_bootstrap(&spread);
        let (c, d) = cluster_bootstrap(&clustered);
        assert!(
            (a - 0.1).abs() < 1e-12 && (b - 0.1).abs() < 1e-12,
            "{a} {b}"
        );
        assert!(c == 0.0 && d >= 0.2, "{c} {d}");
        assert_eq!(cluster_bootstrap(&clustered), (c, d), "seeded");
        assert!(cluster_bootstrap(&[(0, 0)]).0.is_nan());
    }

    #[test]
    fn wilson_intervals() {
        let (p, lo, hi) = wilson(5, 10);
        assert!(
            (p - 0.5).abs() < 1e-12 && (lo - 0.2366).abs() < 1e-3 && (hi - 0.7634).abs() < 1e-3
        );
        let (p, lo, hi) = wilson(0, 50);
        assert!(p == 0.0 && lo == 0.0 && hi > 0.05 && hi < 0.08);
        assert!(wilson(0, 0).0.is_nan());
    }

    #[test]
    fn a_rate_counts_only_what_is_counted() {
        let r = Rate::over(
            [
                (0, true, true),
                (0, true, false),
                (1, false, true),
                (1, true, false),
            ]
            .into_iter(),
        );
        assert!((r.wilson.0 - 1.0 / 3.0).abs() < 1e-12);
    }
}
