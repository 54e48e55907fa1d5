//! Median and p99 MPC solve times over 1,000 solves per horizon (criterion reports no
//! percentiles): `cargo run --release -p push-mpc --example solve_times`

use push_mechanics::{ConvexPolygon, Pose2, ReferenceTrajectory, StickingModel, Unicycle};
use push_mpc::{LtvMpc, MpcConfig};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = StickingModel::centred(0.08)?;
    let reference = ReferenceTrajectory::from_commands(
        Pose2::new(0.0, 0.5, 0.0)?,
        &vec![Unicycle::new(0.05, 0.01); 400],
        0.1,
        &model,
        2,
    )?;
    let obstacles = [
        ConvexPolygon::rectangle(0.25, -1.0, 1.25, 0.25)?,
        ConvexPolygon::rectangle(0.25, 0.75, 1.25, 1.5)?,
    ];
    for n in [25usize, 50, 75] {
        let mut mpc = LtvMpc::new(MpcConfig::builder().horizon(n).build()?)?;
        let mut times = Vec::new();
        let mut iterations = Vec::new();
        for i in 0..1000 {
            let k = i % 200;
            let s = reference.samples()[k].state;
            let t = Instant::now();
            let sol = mpc.solve(Pose2 { y: s.y + 0.01, ..s }, &reference, k, &obstacles)?;
            times.push(t.elapsed().as_secs_f64() * 1e3);
            iterations.push(sol.iterations);
        }
        times.sort_by(f64::total_cmp);
        iterations.sort();
        println!(
            "N = {n:>2}: median {:.3} ms, p99 {:.3} ms, max {:.3} ms; iterations median {}",
            times[500], times[990], times[999], iterations[500]
        );
    }
    Ok(())
}
