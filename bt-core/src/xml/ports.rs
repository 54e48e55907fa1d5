//! Typed port values read from an element's attributes.

use crate::Error;

/// A type a port value can be parsed into, with BehaviorTree.CPP's lenient rules (a
/// `FromStr` that also accepts `True`/`1` for booleans and surrounding blanks).
pub trait FromPort: Sized {
    /// Parses the attribute text, or says why it cannot.
    fn from_port(text: &str) -> Result<Self, String>;

    /// Converts a blackboard value (default: through its text).
    fn from_value(value: &crate::Value) -> Result<Self, String> {
        match value {
            crate::Value::Double(d) => Self::from_port(&d.to_string()),
            v => Self::from_port(&v.to_text()),
        }
    }
}

impl FromPort for bool {
    fn from_port(text: &str) -> Result<Self, String> {
        match text.trim() {
            "true" | "True" | "TRUE" | "1" => Ok(true),
            "false" | "False" | "FALSE" | "0" => Ok(false),
            t => Err(format!("\"{t}\" is not true/false")),
        }
    }
}

impl FromPort for String {
    fn from_port(text: &str) -> Result<Self, String> {
        Ok(text.to_string())
    }
}

macro_rules! number_port {
    ($($t:ty: $what:literal),*) => {$(
        impl FromPort for $t {
            fn from_port(text: &str) -> Result<Self, String> {
                text.trim()
                    .parse::<$t>()
                    .map_err(|_| format!("\"{}\" is not {}", text.trim(), $what))
            }
        }
    )*};
}
number_port!(i32: "an integer", i64: "an integer", u32: "a count", u64: "a count",
    usize: "a count", f32: "a number", f64: "a number");

/// The ports of one XML element, as the `Registry` hands them to a node's factory: each
/// value parsed into the type the node wants, any problem a typed error naming the
/// element's line and column.
///
/// ```
/// use bt_core::{nav2, Registry, Status};
/// let mut registry = Registry::<()>::new();
/// registry.register_control("Rate", &["hz"], |ports| {
///     Ok(Box::new(nav2::RateController::new(ports.get_or("hz", 10.0)?)))
/// });
/// registry.register_action_fn("Plan", |_: &mut ()| Status::Success);
/// let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="M">
///   <Rate hz="fast"><Plan/></Rate></BehaviorTree></root>"#;
/// let err = registry.load(xml).err().unwrap();
/// assert_eq!(err.to_string(), "node 'Rate' at 2:3: attribute 'hz' \"fast\" is not a number");
/// ```
pub struct Ports<'a> {
    pub(crate) id: &'a str,
    pub(crate) values: Vec<(&'a str, &'a str)>,
    pub(crate) line: u32,
    pub(crate) column: u32,
    pub(crate) place: super::blackboard_nodes::Place,
}

impl Ports<'_> {
    /// The port's literal value, `None` if the attribute is absent; an error if it is a
    /// blackboard entry (`{key}`: read it on each tick through [`Ports::bind`]).
    pub fn get<T: FromPort>(&self, port: &str) -> Result<Option<T>, Error> {
        use super::blackboard_nodes::PortValue;
        match self.values.iter().find(|(k, _)| *k == port) {
            None => Ok(None),
            Some((_, text)) => match PortValue::parse(text) {
                PortValue::Key(_) => Err(self.error(
                    port,
                    "is a blackboard entry ({key}): read it on each tick through Ports::bind",
                )),
                PortValue::Literal(_) => T::from_port(text)
                    .map(Some)
                    .map_err(|problem| self.error(port, &problem)),
            },
        }
    }

    /// The node's ports bound to its blackboard scope, for a node that reads inputs or
    /// writes outputs (`{key}`) on each tick (its context must have a blackboard:
    /// [`Registry::with_blackboard`](crate::Registry::with_blackboard)).
    pub fn bind(&self) -> super::PortMap {
        use super::blackboard_nodes::PortValue;
        let values = self
            .values
            .iter()
            .filter(|(k, _)| !matches!(*k, "ID" | "name"))
            .map(|(k, v)| (k.to_string(), PortValue::parse(v)))
            .collect();
        super::PortMap::new(self.place.clone(), values)
    }

    /// The port's value, or `default` if the attribute is absent.
    pub fn get_or<T: FromPort>(&self, port: &str, default: T) -> Result<T, Error> {
        Ok(self.get(port)?.unwrap_or(default))
    }

    /// The port's value; an error if the attribute is absent.
    pub fn require<T: FromPort>(&self, port: &str) -> Result<T, Error> {
        self.get(port)?
            .ok_or_else(|| self.error(port, "is missing"))
    }

    /// A typed error about `port`, at this element (for a factory's own checks).
    pub fn error(&self, port: &str, problem: &str) -> Error {
        Error::BadAttribute {
            id: self.id.into(),
            attribute: port.into(),
            problem: problem.into(),
            line: self.line,
            column: self.column,
        }
    }
}

/// Which way a leaf's port carries values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PortDirection {
    /// Read by the node.
    Input,
    /// Written by the node: a blackboard entry (`{key}` or a bare key name).
    Output,
    /// Both.
    InOut,
}

/// A port a leaf declares when it is registered ([`Registry::register_action_with_ports`]
/// and [`Registry::register_condition_with_ports`]): its name, direction, and for typed
/// inputs the type a literal value must parse as, checked when the tree loads (a typed
/// error naming the line and column), as BT.CPP's `InputPort<T>`.
///
/// [`Registry::register_action_with_ports`]: crate::Registry::register_action_with_ports
/// [`Registry::register_condition_with_ports`]: crate::Registry::register_condition_with_ports
///
/// ```
/// use bt_core::{Blackboard, Error, Port, PortMap, Registry};
/// let mut registry = Registry::<Blackboard>::new();
/// registry.register_condition_with_ports(
///     "Near",
///     &[Port::input::<f64>("radius"), Port::input_any("target")],
///     |_: &Blackboard, _: &PortMap| true,
/// );
/// let err = registry.load(r#"<root BTCPP_format="4"><BehaviorTree ID="M">
///   <Near radius="far" target="{goal}"/></BehaviorTree></root>"#).err().unwrap();
/// assert!(matches!(err, Error::BadAttribute { line: 2, column: 3, .. }), "{err}");
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Port {
    pub(crate) name: &'static str,
    pub(crate) direction: PortDirection,
    check: Option<Check>,
}

/// Whether a literal value parses as the port's type.
type Check = fn(&str) -> Result<(), String>;

fn parses_as<T: FromPort>(text: &str) -> Result<(), String> {
    T::from_port(text).map(|_| ())
}

impl Port {
    /// An input whose literal values must parse as `T`.
    pub fn input<T: FromPort>(name: &'static str) -> Port {
        Port {
            name,
            direction: PortDirection::Input,
            check: Some(parses_as::<T>),
        }
    }
    /// An input of any type (read as the node likes).
    pub fn input_any(name: &'static str) -> Port {
        Port {
            name,
            direction: PortDirection::Input,
            check: None,
        }
    }
    /// An output: the blackboard entry the node writes.
    pub fn output(name: &'static str) -> Port {
        Port {
            name,
            direction: PortDirection::Output,
            check: None,
        }
    }
    /// An input and output of any type.
    pub fn inout(name: &'static str) -> Port {
        Port {
            name,
            direction: PortDirection::InOut,
            check: None,
        }
    }
    /// The port's name.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// Checks an attribute's text against the declaration.
    pub(crate) fn check(&self, text: &str) -> Result<(), String> {
        let key = text
            .trim()
            .strip_prefix('{')
            .and_then(|k| k.strip_suffix('}'));
        match (self.direction, key) {
            (_, Some(k)) if !k.trim().is_empty() => Ok(()),
            (PortDirection::Output, _)
                if text
                    .trim()
                    .chars()
                    .all(|c| c.is_alphanumeric() || c == '_' || c == '@')
                    && !text.trim().is_empty() =>
            {
                Ok(())
            }
            (PortDirection::Output, _) => Err(format!(
                "\"{text}\" is not a blackboard entry ({{key}}) for an output"
            )),
            (_, _) => self.check.map_or(Ok(()), |check| check(text)),
        }
    }
}
