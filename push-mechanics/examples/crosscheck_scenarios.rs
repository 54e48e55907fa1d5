//! Runs the pushes of the engine cross-check (`crosscheck/mujoco_crosscheck.py`) in the
//! quasi-static plant and prints them as JSON lines: scenario name, then the object's
//! world pose every 0.5 s.
//!
//! The box's floor support is taken at its corners, as rigid-body engines put it, so the
//! limit-surface constant is c = a/√2 rather than uniform pressure's 0.3826 a.
//!
//! `cargo run -p push-mechanics --example crosscheck_scenarios`

use push_mechanics::*;

/// Scenario: name, the box's start pose, the robot's constant command, duration.
pub fn scenarios(r_min: f64) -> Vec<(&'static str, Pose2, Unicycle, f64)> {
    let v = 0.05;
    vec![
        ("straight", Pose2::default(), Unicycle::new(v, 0.0), 4.0),
        (
            "overhang",
            Pose2 {
                x: 0.0,
                y: 0.1,
                theta: 0.0,
            },
            Unicycle::new(v, 0.0),
            3.0,
        ),
        (
            "turn_2rmin",
            Pose2::default(),
            Unicycle::new(v, v / (2.0 * r_min)),
            4.0,
        ),
        (
            "turn_half_rmin",
            Pose2::default(),
            Unicycle::new(v, v / (0.5 * r_min)),
            4.0,
        ),
    ]
}

fn main() -> Result<(), Error> {
    let a = 0.09;
    let shape = ObjectShape::square(a)?.with_limit_surface_c(a / 2f64.sqrt())?;
    let pusher = PusherGeometry::turtlebot3_burger();
    let cone = MotionCone::for_side(&shape, 2, &pusher, 0.2, 0.0)?;
    println!("{{\"r_min\":{}}}", cone.min_radius());
    for (name, object, u, duration) in scenarios(cone.min_radius()) {
        // The robot starts centred behind the box's side 2, at the origin's line y = 0.
        let robot = Pose2::new(object.x - 0.08, 0.0, 0.0)?;
        let mut plant = QuasiStaticPlant::new(
            shape.clone(),
            pusher.clone(),
            PlantParams::default(),
            robot,
            object,
        )?;
        plant.set_velocity(u)?;
        let mut samples = vec![];
        let steps = (duration / 0.5).round() as usize;
        for _ in 0..steps {
            plant.step(0.5, u)?;
            let o = plant.object();
            samples.push(format!(
                "[{:.6},{:.6},{:.6},{:.6}]",
                plant.time(),
                o.x,
                o.y,
                o.theta
            ));
        }
        println!(
            "{{\"name\":\"{name}\",\"v\":{},\"omega\":{},\"object0\":[{},{},{}],\"samples\":[{}]}}",
            u.v,
            u.omega,
            object.x,
            object.y,
            object.theta,
            samples.join(",")
        );
    }
    Ok(())
}
