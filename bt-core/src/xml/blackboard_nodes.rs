//! What XML trees do with the blackboard: ports bound to `{key}`s, BT.CPP's blackboard
//! nodes (`Script`, `ScriptCondition`, `SetBlackboard`, `UnsetBlackboard`,
//! `Precondition`, `Switch2`..`Switch6`) and the scripted pre- and post-conditions.

use super::FromPort;
use crate::blackboard::{Blackboard, Layout, Value};
use crate::hooks::{NodeHooks, Pre};
use crate::script::Script;
use crate::{Children, ControlNode, Status};
use std::any::Any;
use std::ops::RangeInclusive;
use std::sync::{Arc, OnceLock};

/// How nodes reach the blackboard their context embeds.
pub(crate) struct Access<C> {
    pub(crate) get: fn(&C) -> &Blackboard,
    pub(crate) get_mut: fn(&mut C) -> &mut Blackboard,
}

impl<C> Clone for Access<C> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C> Copy for Access<C> {}

static NO_LAYOUT: Layout = Layout { scopes: Vec::new() };

/// Which blackboard scope a node uses; the tree's layout is filled in once loaded.
#[derive(Clone)]
pub(crate) struct Place {
    pub(crate) layout: Arc<OnceLock<Layout>>,
    pub(crate) scope: usize,
}

impl Place {
    fn layout(&self) -> &Layout {
        self.layout.get().unwrap_or(&NO_LAYOUT)
    }
}

/// A port's attribute: literal text, or a blackboard entry (`{key}`).
#[derive(Debug, Clone)]
pub(crate) enum PortValue {
    Literal(String),
    Key(String),
}

impl PortValue {
    pub(crate) fn parse(text: &str) -> PortValue {
        let t = text.trim();
        match t.strip_prefix('{').and_then(|k| k.strip_suffix('}')) {
            Some(key) if !key.is_empty() => PortValue::Key(key.trim().to_string()),
            _ => PortValue::Literal(text.to_string()),
        }
    }
}

/// The ports of one node of an XML tree: literal values, or blackboard entries read and
/// written in the node's scope (its SubTree's blackboard, through remapping).
///
/// ```
/// use bt_core::{Action, Blackboard, Port, PortMap, Registry, Status, Value};
///
/// /// Reads `speed`, writes `odometer`.
/// struct Drive(PortMap);
/// impl Action<Blackboard> for Drive {
///     fn on_start(&mut self, bb: &mut Blackboard) -> Status {
///         let speed: f64 = self.0.get(bb, "speed").ok().flatten().unwrap_or(0.0);
///         match self.0.set_value(bb, "odometer", Value::Double(speed * 2.0)) {
///             Ok(()) => Status::Success,
///             Err(_) => Status::Failure,
///         }
///     }
///     fn on_running(&mut self, bb: &mut Blackboard) -> Status {
///         self.on_start(bb)
///     }
/// }
///
/// let mut registry = Registry::<Blackboard>::new();
/// let ports = [Port::input::<f64>("speed"), Port::output("odometer")];
/// registry.register_action_with_ports("Drive", &ports, Drive);
/// let mut tree = registry.load_tree(r#"<root BTCPP_format="4"><BehaviorTree ID="M">
///   <Drive speed="{v}" odometer="{km}"/></BehaviorTree></root>"#)?;
/// let mut bb = Blackboard::new();
/// bb.set_value("v", Value::Double(0.25)).unwrap();
/// assert_eq!(tree.tick(&mut bb), Status::Success);
/// assert_eq!(bb.value("km"), Some(Value::Double(0.5)));
/// # Ok::<(), bt_core::Error>(())
/// ```
#[derive(Clone)]
pub struct PortMap {
    place: Place,
    ports: Vec<(String, PortValue)>,
}

impl PortMap {
    pub(crate) fn new(place: Place, ports: Vec<(String, PortValue)>) -> Self {
        PortMap { place, ports }
    }

    /// Ports in the root tree's scope, bound as `(port, attribute text)` pairs (a `{key}`
    /// or a literal), as an XML tree's top-level node has them: for leaves made outside
    /// XML, in Rust-built trees and unit tests.
    ///
    /// ```
    /// use bt_core::{Blackboard, PortMap, Value};
    /// let ports = PortMap::in_root_scope([("goal", "{g}"), ("speed", "0.5")]);
    /// let mut bb = Blackboard::new();
    /// ports.set_value(&mut bb, "goal", Value::Int(3)).unwrap();
    /// assert_eq!(bb.value("g"), Some(Value::Int(3)));
    /// assert_eq!(ports.get::<f64>(&bb, "speed"), Ok(Some(0.5)));
    /// ```
    pub fn in_root_scope<'a>(bindings: impl IntoIterator<Item = (&'a str, &'a str)>) -> Self {
        let layout = OnceLock::new();
        let _ = layout.set(Layout {
            scopes: vec![crate::blackboard::ScopeSpec::default()],
        });
        let ports = bindings
            .into_iter()
            .map(|(port, text)| (port.to_string(), PortValue::parse(text)))
            .collect();
        PortMap::new(
            Place {
                layout: Arc::new(layout),
                scope: 0,
            },
            ports,
        )
    }

    fn port(&self, port: &str) -> Option<&PortValue> {
        self.ports.iter().find(|(k, _)| k == port).map(|(_, v)| v)
    }

    /// An input port's value (`None`: the attribute is absent, or its entry does not
    /// exist yet); an error if it cannot be read as a `T`.
    pub fn get<T: FromPort>(&self, bb: &Blackboard, port: &str) -> Result<Option<T>, String> {
        match self.port(port) {
            None => Ok(None),
            Some(PortValue::Literal(text)) => T::from_port(text).map(Some),
            Some(PortValue::Key(key)) => {
                match self.place.layout().value(bb, self.place.scope, key) {
                    Some(v) => T::from_value(&v)
                        .map(Some)
                        .map_err(|e| format!("port '{port}' ({{{key}}}): {e}")),
                    None => Ok(None),
                }
            }
        }
    }

    /// An input port's entry of any type (one stored with [`PortMap::set`] or
    /// [`Blackboard::set`]); `None` for literal ports.
    pub fn get_any<'b, T: Any>(&self, bb: &'b Blackboard, port: &str) -> Option<&'b T> {
        match self.port(port)? {
            PortValue::Key(key) => self.place.layout().get(bb, self.place.scope, key),
            PortValue::Literal(_) => None,
        }
    }

    /// Writes an output port's entry (`{key}`, or a bare key name).
    pub fn set_value(&self, bb: &mut Blackboard, port: &str, value: Value) -> Result<(), String> {
        let key = self.output_key(port)?;
        self.place
            .layout()
            .set_value(bb, self.place.scope, &key, value)
    }

    /// Writes an output port's entry with a value of any `Send` type.
    pub fn set<T: Any + Send>(
        &self,
        bb: &mut Blackboard,
        port: &str,
        value: T,
    ) -> Result<(), String> {
        let key = self.output_key(port)?;
        self.place.layout().set(bb, self.place.scope, &key, value);
        Ok(())
    }

    fn output_key(&self, port: &str) -> Result<String, String> {
        match self.port(port) {
            Some(PortValue::Key(k)) | Some(PortValue::Literal(k)) => Ok(k.trim().to_string()),
            None => Err(format!("output port '{port}' is not connected")),
        }
    }
}

fn run<C>(access: Access<C>, place: &Place, ctx: &mut C, script: &Script) -> Result<Value, ()> {
    let bb = (access.get_mut)(ctx);
    script
        .run(place.layout(), place.scope, bb)
        .map_err(|e| bb.record_error(e))
}

fn test<C>(access: Access<C>, place: &Place, ctx: &mut C, script: &Script) -> Result<bool, ()> {
    let bb = (access.get_mut)(ctx);
    script
        .test(place.layout(), place.scope, bb)
        .map_err(|e| bb.record_error(e))
}

const LEAF: RangeInclusive<usize> = 0..=0;

/// BT.CPP `Script code="…"`: runs the code and succeeds; fails if it errs.
pub(crate) struct ScriptNode<C> {
    pub(crate) code: String,
    pub(crate) script: Script,
    pub(crate) condition: bool,
    pub(crate) place: Place,
    pub(crate) access: Access<C>,
}

impl<C> ControlNode<C> for ScriptNode<C> {
    fn tick(&mut self, ctx: &mut C, _: &mut Children<'_, C>) -> Status {
        if self.condition {
            match test(self.access, &self.place, ctx, &self.script) {
                Ok(b) => Status::from(b),
                Err(()) => Status::Failure,
            }
        } else {
            match run(self.access, &self.place, ctx, &self.script) {
                Ok(_) => Status::Success,
                Err(()) => Status::Failure,
            }
        }
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        LEAF
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![("code".into(), self.code.clone())]
    }
}

/// BT.CPP `SetBlackboard output_key value` and `UnsetBlackboard key`.
pub(crate) struct SetBlackboard<C> {
    pub(crate) key: String,
    /// `None`: unset.
    pub(crate) value: Option<PortValue>,
    pub(crate) place: Place,
    pub(crate) access: Access<C>,
}

impl<C> ControlNode<C> for SetBlackboard<C> {
    fn tick(&mut self, ctx: &mut C, _: &mut Children<'_, C>) -> Status {
        let layout = self.place.layout();
        let bb = (self.access.get_mut)(ctx);
        let value = match &self.value {
            None => {
                layout.remove(bb, self.place.scope, &self.key);
                return Status::Success;
            }
            Some(PortValue::Literal(text)) => Value::Str(text.clone()),
            Some(PortValue::Key(k)) => match layout.value(bb, self.place.scope, k) {
                Some(v) => v,
                None => {
                    bb.record_error(format!("SetBlackboard: '{k}' is not on the blackboard"));
                    return Status::Failure;
                }
            },
        };
        match layout.set_value(bb, self.place.scope, &self.key, value) {
            Ok(()) => Status::Success,
            Err(e) => {
                bb.record_error(e);
                Status::Failure
            }
        }
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        LEAF
    }
    fn attributes(&self) -> Vec<(String, String)> {
        let text = |v: &PortValue| match v {
            PortValue::Literal(t) => t.clone(),
            PortValue::Key(k) => format!("{{{k}}}"),
        };
        match &self.value {
            None => vec![("key".into(), self.key.clone())],
            Some(v) => vec![
                ("output_key".into(), self.key.clone()),
                ("value".into(), text(v)),
            ],
        }
    }
}

/// BT.CPP `Precondition if="…" else="…"`: ticks the child while the condition holds
/// (the condition is checked when the child is not running), else returns `else`.
pub(crate) struct Precondition<C> {
    pub(crate) code: String,
    pub(crate) script: Script,
    pub(crate) otherwise: Status,
    pub(crate) place: Place,
    pub(crate) access: Access<C>,
}

impl<C> ControlNode<C> for Precondition<C> {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        if children.status(0) != Some(Status::Running) {
            match test(self.access, &self.place, ctx, &self.script) {
                Ok(true) => {}
                Ok(false) => return self.otherwise,
                Err(()) => return Status::Failure,
            }
        }
        let status = children.tick(0, ctx);
        if status.is_completed() {
            children.halt(0, ctx);
        }
        status
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        1..=1
    }
    fn attributes(&self) -> Vec<(String, String)> {
        vec![
            ("if".into(), self.code.clone()),
            ("else".into(), self.otherwise.as_str().into()),
        ]
    }
}

/// BT.CPP `SwitchN variable case_1 … case_N`: ticks the child of the first case equal to
/// the variable (as text, or as numbers), else the last child (the default); a running
/// child of another case is halted first.
pub(crate) struct Switch<C> {
    pub(crate) variable: PortValue,
    pub(crate) cases: Vec<PortValue>,
    pub(crate) running: Option<usize>,
    pub(crate) place: Place,
    pub(crate) access: Access<C>,
}

impl<C> Switch<C> {
    fn read(&self, bb: &Blackboard, v: &PortValue) -> Option<String> {
        match v {
            PortValue::Literal(t) => Some(t.clone()),
            PortValue::Key(k) => self
                .place
                .layout()
                .value(bb, self.place.scope, k)
                .map(|v| v.to_text()),
        }
    }
}

fn same(a: &str, b: &str) -> bool {
    a == b || matches!((a.trim().parse::<f64>(), b.trim().parse::<f64>()), (Ok(x), Ok(y)) if x == y)
}

impl<C> ControlNode<C> for Switch<C> {
    fn tick(&mut self, ctx: &mut C, children: &mut Children<'_, C>) -> Status {
        let n = self.cases.len();
        let bb = (self.access.get)(ctx);
        let chosen = match self.read(bb, &self.variable) {
            Some(var) => (0..n)
                .find(|&k| {
                    self.read(bb, &self.cases[k])
                        .is_some_and(|c| same(&var, &c))
                })
                .unwrap_or(n),
            None => n,
        };
        if let Some(r) = self.running.filter(|&r| r != chosen) {
            children.halt(r, ctx);
        }
        let status = children.tick(chosen, ctx);
        match status {
            Status::Skipped => self.running = None,
            Status::Running => self.running = Some(chosen),
            _ => {
                children.halt_all(ctx);
                self.running = None;
            }
        }
        status
    }
    fn on_halted(&mut self, _ctx: &mut C) {
        self.running = None;
    }
    fn child_count(&self) -> RangeInclusive<usize> {
        let n = self.cases.len() + 1;
        n..=n
    }
    fn attributes(&self) -> Vec<(String, String)> {
        let text = |v: &PortValue| match v {
            PortValue::Literal(t) => t.clone(),
            PortValue::Key(k) => format!("{{{k}}}"),
        };
        let mut out = vec![("variable".into(), text(&self.variable))];
        for (k, c) in self.cases.iter().enumerate() {
            out.push((format!("case_{}", k + 1), text(c)));
        }
        out
    }
}

/// The scripted pre- and post-conditions of one node, BT.CPP 4's `_failureIf`,
/// `_successIf`, `_skipIf`, `_while` (checked in that order when the node starts;
/// `_while` also while it runs) and `_onSuccess`, `_onFailure`, `_post`, `_onHalted`.
pub(crate) struct ScriptHooks<C> {
    /// The attributes as written, for export.
    pub(crate) source: Vec<(String, String)>,
    pub(crate) pre: Vec<(PreKind, Script)>,
    pub(crate) on_success: Option<Script>,
    pub(crate) on_failure: Option<Script>,
    pub(crate) post: Option<Script>,
    pub(crate) on_halted: Option<Script>,
    pub(crate) place: Place,
    pub(crate) access: Access<C>,
}

/// Which pre-condition.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum PreKind {
    FailureIf,
    SuccessIf,
    SkipIf,
    While,
}

impl<C> NodeHooks<C> for ScriptHooks<C> {
    fn before(&mut self, ctx: &mut C, previous: Option<Status>) -> Pre {
        let starting = matches!(previous, None | Some(Status::Skipped));
        for (kind, script) in &self.pre {
            let resuming_while = previous == Some(Status::Running) && *kind == PreKind::While;
            if !(starting || resuming_while) {
                continue;
            }
            let Ok(holds) = test(self.access, &self.place, ctx, script) else {
                return Pre::Return(Status::Failure);
            };
            match (kind, holds) {
                (PreKind::FailureIf, true) => return Pre::Return(Status::Failure),
                (PreKind::SuccessIf, true) => return Pre::Return(Status::Success),
                (PreKind::SkipIf, true) => return Pre::Return(Status::Skipped),
                (PreKind::While, false) if starting => return Pre::Return(Status::Skipped),
                (PreKind::While, false) => return Pre::HaltAndSkip,
                _ => {}
            }
        }
        Pre::Tick
    }

    fn after(&mut self, ctx: &mut C, status: Status) {
        let chosen = match status {
            Status::Success => self.on_success.as_ref(),
            Status::Failure => self.on_failure.as_ref(),
            _ => None,
        };
        for script in chosen
            .into_iter()
            .chain(self.post.as_ref().filter(|_| status.is_completed()))
        {
            let _ = run(self.access, &self.place, ctx, script);
        }
    }

    fn halted(&mut self, ctx: &mut C) {
        if let Some(script) = &self.on_halted {
            let _ = run(self.access, &self.place, ctx, script);
        }
    }

    fn attributes(&self) -> Vec<(String, String)> {
        self.source.clone()
    }
}
