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

#[cfg(feature = "xml")]
#[allow(unused_imports)]
pub use xml_specs::*;

#[cfg(feature = "xml")]
mod xml_specs {
    use super::{Ctx, Scripted};
    use proptest::prelude::*;

    /// A random BT.CPP XML tree over every built-in and Nav2 node, and its scripted leaves
    /// (`L<n>`, each registered by [`xml_registry`]).
    #[derive(Clone, Debug)]
    pub enum XmlSpec {
        Action(Vec<u8>),
        Condition(Vec<bool>),
        Node(&'static str, String, Vec<XmlSpec>),
    }

    /// Control nodes with their attributes and child counts.
    const XML_CONTROLS: &[(&str, &str, usize, usize)] = &[
        ("Sequence", "", 1, 4),
        ("ReactiveSequence", "", 1, 4),
        ("SequenceWithMemory", "", 1, 4),
        ("Fallback", "", 1, 4),
        ("ReactiveFallback", "", 1, 4),
        (
            "Parallel",
            " success_count=\"-1\" failure_count=\"1\"",
            1,
            4,
        ),
        (
            "Parallel",
            " success_count=\"1\" failure_count=\"-1\"",
            1,
            4,
        ),
        ("ParallelAll", " max_failures=\"1\"", 1, 4),
        ("IfThenElse", "", 2, 3),
        ("WhileDoElse", "", 2, 3),
        ("PipelineSequence", "", 1, 4),
        ("RoundRobin", "", 1, 4),
        ("RecoveryNode", " number_of_retries=\"2\"", 2, 2),
        ("Inverter", "", 1, 1),
        ("ForceSuccess", "", 1, 1),
        ("ForceFailure", "", 1, 1),
        ("KeepRunningUntilFailure", "", 1, 1),
        ("Repeat", " num_cycles=\"2\"", 1, 1),
        ("RetryUntilSuccessful", " num_attempts=\"2\"", 1, 1),
        ("RunOnce", "", 1, 1),
        ("RunOnce", " then_skip=\"false\"", 1, 1),
        ("Timeout", " msec=\"350\"", 1, 1),
        ("Delay", " delay_msec=\"150\"", 1, 1),
        ("RateController", " hz=\"4\"", 1, 1),
    ];

    pub fn xml_strategy() -> impl Strategy<Value = XmlSpec> {
        let leaf = prop_oneof![
            3 => prop::collection::vec(0u8..4, 1..6).prop_map(XmlSpec::Action),
            1 => prop::collection::vec(any::<bool>(), 1..6).prop_map(XmlSpec::Condition),
        ];
        leaf.prop_recursive(4, 40, 4, |inner| {
            (0..XML_CONTROLS.len(), prop::collection::vec(inner, 4)).prop_map(|(k, kids)| {
                let (id, attrs, lo, hi) = XML_CONTROLS[k];
                let n = lo.max(kids.len().min(hi));
                XmlSpec::Node(id, attrs.to_string(), kids.into_iter().take(n).collect())
            })
        })
    }

    impl XmlSpec {
        /// The tree as a BT.CPP document; leaves are numbered in pre-order.
        pub fn to_xml(&self) -> String {
            fn write(s: &XmlSpec, n: &mut usize, out: &mut String) {
                *n += 1;
                match s {
                    XmlSpec::Action(_) | XmlSpec::Condition(_) => {
                        out.push_str(&format!("<L{n} name=\"L{n}\"/>"))
                    }
                    XmlSpec::Node(id, attrs, kids) => {
                        out.push_str(&format!("<{id} name=\"N{n}\"{attrs}>"));
                        for k in kids {
                            write(k, n, out);
                        }
                        out.push_str(&format!("</{id}>"));
                    }
                }
            }
            let mut out = String::from("<root BTCPP_format=\"4\"><BehaviorTree ID=\"T\">");
            write(self, &mut 0, &mut out);
            out + "</BehaviorTree></root>"
        }

        fn register(&self, n: &mut usize, registry: &mut bt_core::Registry<Ctx>) {
            *n += 1;
            let id = format!("L{n}");
            match self {
                XmlSpec::Action(script) => {
                    let script = script.clone();
                    registry.register_action(id, move || Scripted(script.clone()));
                }
                XmlSpec::Condition(script) => {
                    let script = script.clone();
                    registry.register_condition(id, move |c: &Ctx| script[c.tick % script.len()]);
                }
                XmlSpec::Node(_, _, kids) => kids.iter().for_each(|k| k.register(n, registry)),
            }
        }
    }

    /// The registry that loads [`XmlSpec::to_xml`]: its leaves and Nav2's nodes.
    pub fn xml_registry(spec: &XmlSpec) -> bt_core::Registry<Ctx> {
        let mut registry = bt_core::Registry::new();
        bt_core::nav2::register(&mut registry);
        spec.register(&mut 0, &mut registry);
        registry
    }
}
