//! The miss policy of `LtvMpc::solve`: iteration limits, not wall-clock time, decide; a
//! missed solve is bridged by the previous solution for a bounded number of calls.

use push_mechanics::{Pose2, ReferenceTrajectory, Unicycle};
use push_mpc::{Error, LtvMpc, MpcConfig, SolveStatus};

fn reference() -> ReferenceTrajectory {
    let config = MpcConfig::builder().build().unwrap();
    ReferenceTrajectory::from_commands(
        Pose2::default(),
        &[Unicycle::new(0.05, 0.03); 120],
        0.1,
        config.model(),
        2,
    )
    .unwrap()
}

/// A state far enough off the reference that a starved solver cannot finish.
fn hard(reference: &ReferenceTrajectory, k: usize) -> Pose2 {
    let s = reference.samples()[k].state;
    Pose2::new(s.x + 0.2, s.y - 0.3, s.theta + 2.5).unwrap()
}

/// An iteration limit that solves an on-reference window but not the hard state's.
fn starved_limit(reference: &ReferenceTrajectory) -> u32 {
    let strict = |limit| {
        LtvMpc::new(
            MpcConfig::builder()
                .max_iterations(limit)
                .max_consecutive_misses(0)
                .build()
                .unwrap(),
        )
        .unwrap()
    };
    (1..50)
        .find(|&limit| {
            let mut mpc = strict(limit);
            let easy = mpc.solve(reference.samples()[0].state, reference, 0, &[]);
            let mut mpc = strict(limit);
            let hard = mpc.solve(hard(reference, 1), reference, 1, &[]);
            easy.is_ok() && hard.is_err()
        })
        .expect("some limit separates the easy window from the hard one")
}

#[test]
fn missed_solves_are_bridged_by_the_shifted_previous_solution_then_fail() {
    let reference = reference();
    let limit = starved_limit(&reference);
    let config = MpcConfig::builder()
        .max_iterations(limit)
        .max_consecutive_misses(2)
        .build()
        .unwrap();
    let mut mpc = LtvMpc::new(config).unwrap();
    let fresh = mpc
        .solve(reference.samples()[0].state, &reference, 0, &[])
        .unwrap();
    assert!(fresh.status.is_fresh());
    // Two misses are bridged: the kept inputs, advanced by the steps elapsed.
    for k in 1..=2 {
        let sol = mpc.solve(hard(&reference, k), &reference, k, &[]).unwrap();
        assert_eq!(sol.status, SolveStatus::Shifted);
        assert!(!sol.status.is_fresh());
        assert_eq!(sol.command, fresh.inputs[k]);
        assert_eq!(sol.prediction[0], hard(&reference, k));
        assert_eq!(sol.prediction.len(), fresh.prediction.len());
        assert_eq!(mpc.consecutive_misses(), k as u32);
    }
    // The third in a row fails and names the solver's status.
    match mpc.solve(hard(&reference, 3), &reference, 3, &[]) {
        Err(Error::Solver { status, .. }) => assert_eq!(status, "MaxIterations"),
        other => panic!("expected a solver error, got {other:?}"),
    }
    // A fresh solve clears the count.
    let back = mpc
        .solve(reference.samples()[4].state, &reference, 4, &[])
        .unwrap();
    assert!(back.status.is_fresh());
    assert_eq!(mpc.consecutive_misses(), 0);
}

#[test]
fn a_kept_solution_from_another_reference_or_a_later_window_is_not_reused() {
    let reference = reference();
    let limit = starved_limit(&reference);
    let mut mpc = LtvMpc::new(MpcConfig::builder().max_iterations(limit).build().unwrap()).unwrap();
    mpc.solve(reference.samples()[5].state, &reference, 5, &[])
        .unwrap();
    // Going back in the reference: nothing to shift.
    assert!(mpc.solve(hard(&reference, 4), &reference, 4, &[]).is_err());
    mpc.solve(reference.samples()[5].state, &reference, 5, &[])
        .unwrap();
    // Another reference (other length): nothing to shift.
    let other = ReferenceTrajectory::new(reference.samples()[..60].to_vec(), 2).unwrap();
    assert!(mpc.solve(hard(&other, 6), &other, 6, &[]).is_err());
    // After reset: nothing kept.
    mpc.solve(reference.samples()[5].state, &reference, 5, &[])
        .unwrap();
    mpc.reset();
    assert!(mpc.solve(hard(&reference, 6), &reference, 6, &[]).is_err());
}

#[test]
fn without_a_deadline_results_do_not_depend_on_load() {
    // Same inputs, same bytes: solved twice, once while other threads keep the cores busy.
    let reference = reference();
    let solve_all = || {
        let mut mpc = LtvMpc::new(MpcConfig::builder().build().unwrap()).unwrap();
        (0..40)
            .map(|k| {
                let s = reference.samples()[k].state;
                let state = Pose2::new(s.x + 0.01, s.y - 0.01, s.theta + 0.05).unwrap();
                let sol = mpc.solve(state, &reference, k, &[]).unwrap();
                (
                    sol.command.v.to_bits(),
                    sol.command.omega.to_bits(),
                    sol.iterations,
                )
            })
            .collect::<Vec<_>>()
    };
    let quiet = solve_all();
    let stop = std::sync::atomic::AtomicBool::new(false);
    let busy = std::thread::scope(|scope| {
        for _ in 0..4 {
            scope.spawn(|| {
                let mut x = 0u64;
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                    std::hint::black_box(x);
                }
            });
        }
        let r = solve_all();
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        r
    });
    assert_eq!(quiet, busy);
}

#[test]
fn a_deadline_is_validated() {
    assert!(MpcConfig::builder().deadline(Some(0.0)).build().is_err());
    assert!(MpcConfig::builder()
        .deadline(Some(f64::NAN))
        .build()
        .is_err());
    assert!(MpcConfig::builder().deadline(Some(0.02)).build().is_ok());
    assert!(MpcConfig::builder().max_iterations(0).build().is_err());
}
