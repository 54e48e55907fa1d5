//! The tree files shipped with the examples run as the README says.

use push_coordinator::{CoordinatorEvent, Scenario};

/// `examples/trees/patient.xml`: RecoveringTask with one more recovery branch (a 2 s wait,
/// then one more plan). With a planner that can find nothing, the task makes the
/// recovering tree's four attempts, waits two seconds of task time, makes a fifth, and
/// only then fails.
#[test]
fn the_patient_tree_waits_and_plans_once_more_before_it_fails() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let mut s = Scenario::from_file(format!("{dir}/patient.json")).unwrap();
    s.coordinator.planner.max_expansions = 3;
    s.time_limit = 60.0;
    let e = s.run(|_, _, _| {}).unwrap();
    assert!(!e.success);
    let failed: Vec<(u32, f64)> = e
        .log
        .records
        .iter()
        .flat_map(|r| {
            r.events.iter().filter_map(move |ev| match ev {
                CoordinatorEvent::PlanFailed { attempt, .. } => Some((*attempt, r.t)),
                _ => None,
            })
        })
        .collect();
    let attempts: Vec<u32> = failed.iter().map(|f| f.0).collect();
    assert_eq!(attempts, [1, 2, 3, 4, 5], "{failed:?}");
    // The fifth after the settle time.
    assert!(failed[4].1 - failed[3].1 >= 2.0, "{failed:?}");
    assert!(e.reason.contains("ComputePlan!"), "{}", e.reason);
}
