//! The paper's behavior tree (Fig. 6) with scripted leaves, ticked at 5 Hz on a virtual
//! clock through a story: a plan is computed, the robot repositions (move away, align,
//! move into contact), pushes, loses contact and repositions again, finds its plan
//! infeasible and replans, and finally reaches the target. Each tick prints the tree with
//! statuses and what was halted; the end prints the tree as Graphviz DOT.
//!
//! `cargo run -p bt-core --example paper_tree` (add `-- --quiet` for the summary only)

use bt_core::{Action, Clock, Node, Status, Symbols, TickLoop, Tree, VirtualClock};
use std::ops::ControlFlow;
use std::time::Duration;

/// The world as the leaves see it: a toy stand-in for planner, MPC and motion capture.
#[derive(Debug, Default)]
struct World {
    tick: u32,
    plan_version: u32,
    plan_feasible: bool,
    in_contact: bool,
    far_from_object: bool,
    aligned: bool,
    progress: u32,
    log: Vec<String>,
}

const PUSHES_TO_TARGET: u32 = 12;

/// An action that takes `ticks` ticks, then applies `done` to the world.
struct Timed {
    name: &'static str,
    ticks: u32,
    left: u32,
    done: fn(&mut World),
}

impl Timed {
    fn node(name: &'static str, ticks: u32, done: fn(&mut World)) -> Node<World> {
        let action = Timed {
            name,
            ticks,
            left: 0,
            done,
        };
        Node::action(name, action)
    }
}

impl Action<World> for Timed {
    fn on_start(&mut self, _: &mut World) -> Status {
        self.left = self.ticks;
        Status::Running
    }
    fn on_running(&mut self, world: &mut World) -> Status {
        self.left -= 1;
        if self.left == 0 {
            (self.done)(world);
            Status::Success
        } else {
            Status::Running
        }
    }
    fn on_halted(&mut self, world: &mut World) {
        world.log.push(format!("{} halted", self.name));
    }
}

/// Pushes one step per tick; a real robot would run the MPC here.
struct Push;

impl Action<World> for Push {
    fn on_start(&mut self, world: &mut World) -> Status {
        world.log.push("pushing starts".into());
        self.on_running(world)
    }
    fn on_running(&mut self, world: &mut World) -> Status {
        world.progress += 1;
        Status::Running
    }
    fn on_halted(&mut self, world: &mut World) {
        world.log.push("PushAlongTrajectory! halted".into());
    }
}

fn paper_tree() -> Node<World> {
    let plan = Timed::node("ComputePlan!", 2, |w| {
        w.plan_version += 1;
        w.plan_feasible = true;
        w.log.push(format!("plan v{} ready", w.plan_version));
    });
    let move_away = Timed::node("MoveAway!", 2, |w| w.far_from_object = true);
    let align = Timed::node("AlignWithSide!", 2, |w| {
        w.aligned = true;
        // Aligning brings the robot near the object again: the memory sequence must not
        // restart at FarFromObject?.
        w.far_from_object = false;
    });
    let move_in = Timed::node("MoveInContact!", 2, |w| w.in_contact = w.aligned);
    Node::reactive_fallback(
        "ManipulationTask",
        vec![
            Node::condition("ObjectAtTarget?", |w: &World| {
                w.progress >= PUSHES_TO_TARGET
            }),
            Node::reactive_sequence(
                "Manipulate",
                vec![
                    Node::reactive_fallback(
                        "PlanIsFeasible",
                        vec![
                            Node::condition("ReferenceFeasible?", |w: &World| w.plan_feasible),
                            plan,
                        ],
                    ),
                    Node::reactive_fallback(
                        "RobotInContact",
                        vec![
                            Node::condition("ProperContact?", |w: &World| w.in_contact),
                            Node::sequence_with_memory(
                                "RepositionRobot",
                                vec![
                                    Node::reactive_fallback(
                                        "RobotIsFree",
                                        vec![
                                            Node::condition("FarFromObject?", |w: &World| {
                                                w.far_from_object
                                            }),
                                            move_away,
                                        ],
                                    ),
                                    align,
                                    move_in,
                                ],
                            ),
                        ],
                    ),
                    Node::action("PushAlongTrajectory!", Push),
                ],
            ),
        ],
    )
}

/// The story's external events, by tick.
fn disturb(world: &mut World) {
    match world.tick {
        9 => {
            world.in_contact = false;
            world.aligned = false;
            world
                .log
                .push("an external actor displaces the object: contact lost".into());
        }
        21 => {
            world.plan_feasible = false;
            world.in_contact = false;
            world.aligned = false;
            world
                .log
                .push("the object is shoved off its reference: plan infeasible".into());
        }
        _ => {}
    }
}

fn main() -> Result<(), bt_core::Error> {
    let quiet = std::env::args().any(|a| a == "--quiet");
    let clock = VirtualClock::new();
    let mut tree = Tree::new(paper_tree())?.with_clock(clock.clone());
    let mut world = World::default();
    let tick_loop = TickLoop::new(Duration::from_millis(200))?;
    let mut disturbances = 0;

    let report = tick_loop.run(
        &mut tree,
        &mut world,
        &clock,
        |tree, world, status, timing| {
            world.tick += 1;
            if !quiet {
                let active: Vec<_> = tree
                    .running_leaves()
                    .filter_map(|id| tree.name(id))
                    .collect();
                println!(
                    "--- tick {:>2}  t = {:>4.1} s  root {status}  active {}",
                    timing.tick,
                    timing.started.as_secs_f64(),
                    active.join(", ")
                );
                for line in world.log.drain(..) {
                    println!("    event: {line}");
                }
                print!("{}", tree.render_text(Symbols::Unicode));
            }
            world.log.clear();
            if world.tick == 9 || world.tick == 21 {
                disturbances += 1;
            }
            disturb(world);
            if status.is_running() && timing.tick < 100 {
                ControlFlow::Continue(())
            } else {
                ControlFlow::Break(())
            }
        },
    );
    if !quiet {
        println!("{}", tree.to_dot());
    }
    println!(
        "finished: root {:?} after {} ticks ({:.1} s of virtual time, {} overruns); {} plans computed, {} disturbances",
        report.last_status,
        report.ticks,
        clock.now().as_secs_f64(),
        report.overruns,
        world.plan_version,
        disturbances
    );
    if report.last_status == Some(Status::Success) {
        Ok(())
    } else {
        std::process::exit(1)
    }
}
