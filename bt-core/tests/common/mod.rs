// Shared by several test binaries: random trees of scripted leaves.
#![allow(dead_code)]

use bt_core::{Action, Node, ParallelPolicy, Status};
use proptest::prelude::*;
use std::time::Duration;

/// The context of scripted trees: the tick number the leaves' scripts are indexed by.
#[derive(Default)]
pub struct Ctx {
    pub tick: usize,
    pub halts: usize,
}

/// A random tree description.
#[derive(Clone, Debug)]
pub enum Spec {
    Action(Vec<u8>),
    Condition(Vec<bool>),
    Sequence(bool, Vec<Spec>),
    Fallback(bool, Vec<Spec>),
    Parallel(u8, Vec<Spec>),
    Decorator(u8, u32, Vec<bool>, Box<Spec>),
}

pub fn status_of(code: u8) -> Status {
    match code % 4 {
        0 => Status::Success,
        1 => Status::Failure,
        _ => Status::Running,
    }
}

pub struct Scripted(pub Vec<u8>);

impl Action<Ctx> for Scripted {
    fn on_start(&mut self, ctx: &mut Ctx) -> Status {
        status_of(self.0[ctx.tick % self.0.len()])
    }
    fn on_running(&mut self, ctx: &mut Ctx) -> Status {
        status_of(self.0[ctx.tick % self.0.len()])
    }
    fn on_halted(&mut self, ctx: &mut Ctx) {
        ctx.halts += 1;
    }
}

pub fn build(spec: &Spec, counter: &mut usize) -> Node<Ctx> {
    *counter += 1;
    let me = *counter;
    let name = format!("n{me}");
    match spec {
        Spec::Action(script) => Node::action(name, Scripted(script.clone())),
        Spec::Condition(script) => {
            let script = script.clone();
            Node::condition(name, move |c: &Ctx| script[c.tick % script.len()])
        }
        Spec::Sequence(memory, kids) => {
            let kids = kids.iter().map(|k| build(k, counter)).collect();
            if *memory {
                Node::sequence_with_memory(name, kids)
            } else {
                Node::reactive_sequence(name, kids)
            }
        }
        Spec::Fallback(memory, kids) => {
            let kids = kids.iter().map(|k| build(k, counter)).collect();
            if *memory {
                Node::fallback_with_memory(name, kids)
            } else {
                Node::reactive_fallback(name, kids)
            }
        }
        Spec::Parallel(policy, kids) => {
            let n = kids.len();
            let kids = kids.iter().map(|k| build(k, counter)).collect();
            let policy = match policy % 4 {
                0 => ParallelPolicy::success_on_all(false),
                1 => ParallelPolicy::success_on_all(true),
                2 => ParallelPolicy::success_on_one(),
                _ => ParallelPolicy::thresholds(1 + (*policy as usize / 4) % n, 1 + n / 2),
            };
            Node::parallel(name, policy, kids)
        }
        Spec::Decorator(kind, n, script, child) => {
            let child = build(child, counter);
            let n = 1 + n % 3;
            match kind % 10 {
                0 => Node::inverter(name, child),
                1 => Node::force_success(name, child),
                2 => Node::force_failure(name, child),
                3 => Node::repeat(name, n, child),
                4 => Node::retry(name, n, child),
                5 => Node::timeout(name, Duration::from_millis(150 * u64::from(n)), child),
                6 => Node::run_once(name, child),
                _ => {
                    let script = script.clone();
                    Node::guard(
                        name,
                        format!("g{me}"),
                        move |c: &Ctx| script[c.tick % script.len()],
                        child,
                    )
                }
            }
        }
    }
}

pub fn spec_strategy() -> impl Strategy<Value = Spec> {
    let leaf = prop_oneof![
        3 => prop::collection::vec(0u8..4, 1..6).prop_map(Spec::Action),
        1 => prop::collection::vec(any::<bool>(), 1..6).prop_map(Spec::Condition),
    ];
    leaf.prop_recursive(4, 40, 4, |inner| {
        prop_oneof![
            (any::<bool>(), prop::collection::vec(inner.clone(), 1..5))
                .prop_map(|(m, k)| Spec::Sequence(m, k)),
            (any::<bool>(), prop::collection::vec(inner.clone(), 1..5))
                .prop_map(|(m, k)| Spec::Fallback(m, k)),
            (any::<u8>(), prop::collection::vec(inner.clone(), 1..5))
                .prop_map(|(p, k)| Spec::Parallel(p, k)),
            (
                any::<u8>(),
                any::<u32>(),
                prop::collection::vec(prop::bool::weighted(0.8), 1..6),
                inner
            )
                .prop_map(|(d, n, s, c)| Spec::Decorator(d, n, s, Box::new(c))),
        ]
    })
}
