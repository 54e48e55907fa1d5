//! Typed port values read from an element's attributes.

use crate::Error;

/// A type a port value can be parsed into, with BehaviorTree.CPP's lenient rules (a
/// `FromStr` that also accepts `True`/`1` for booleans and surrounding blanks).
pub trait FromPort: Sized {
    /// Parses the attribute text, or says why it cannot.
    fn from_port(text: &str) -> Result<Self, String>;

    /// The type's name in BT.CPP's `TreeNodesModel` (`double`, `std::string`, ...), so
    /// that Groot2 shows a port's type as BT.CPP would.
    fn type_name() -> &'static str {
        std::any::type_name::<Self>()
    }

    /// Converts a blackboard value (default: through its text).
    fn from_value(value: &crate::Value) -> Result<Self, String> {
        match value {
            crate::Value::Double(d) => Self::from_port(&d.to_string()),
            v => Self::from_port(&v.to_text()),
        }
    }
}

impl FromPort for bool {
    fn type_name() -> &'static str {
        "bool"
    }
    fn from_port(text: &str) -> Result<Self, String> {
        match text.trim() {
            "true" | "True" | "TRUE" | "1" => Ok(true),
            "false" | "False" | "FALSE" | "0" => Ok(false),
            t => Err(format!("\"{t}\" is not true/false")),
        }
    }
}

impl FromPort for String {
    fn type_name() -> &'static str {
        "std::string"
    }
    fn from_port(text: &str) -> Result<Self, String> {
        Ok(text.to_string())
    }
}

macro_rules! number_port {
    ($($t:ty: $cpp:literal, $what:literal),*) => {$(
        impl FromPort for $t {
            fn type_name() -> &'static str {
                $cpp
            }
            fn from_port(text: &str) -> Result<Self, String> {
                text.trim()
                    .parse::<$t>()
                    .map_err(|_| format!("\"{}\" is not {}", text.trim(), $what))
            }
        }
    )*};
}
number_port!(i32: "int", "an integer", i64: "long", "an integer", u32: "unsigned int", "a count",
    u64: "unsigned long", "a count", usize: "unsigned long", "a count", f32: "float", "a number",
    f64: "double", "a number");

/// The ports of one XML element, as the `Registry` hands them to a node's factory: each
/// value parsed into the type the node wants, any problem a typed error naming the
/// element's line and column.
///
/// ```
/// use bt_core::{nav2, Registry, Status};
/// let mut registry = Registry::<()>::new();
/// use bt_core::Port;
/// registry.register_control("Rate", &[Port::input::<f64>("hz").with_default(10)], |ports| {
///     Ok(Box::new(nav2::RateController::new(ports.require("hz")?)))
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

/// A port a leaf declares when it is registered ([`Registry::register_action_with_ports`],
/// [`Registry::register_action_fn_with_ports`] and
/// [`Registry::register_condition_with_ports`]), as BT.CPP's `InputPort<T>(name, default,
/// description)`: its name and direction; for typed inputs the type a literal value must
/// parse as; optionally a default value, a description, and whether the input is required.
/// Everything is checked when the tree loads, with a typed error naming the line and
/// column: a literal that does not parse, a default that does not parse, a required input
/// that is absent. An absent port with a default reads its default, as in BT.CPP. Export
/// and Groot2 show the declarations in the document's `TreeNodesModel`.
///
/// [`Registry::register_action_with_ports`]: crate::Registry::register_action_with_ports
/// [`Registry::register_action_fn_with_ports`]: crate::Registry::register_action_fn_with_ports
/// [`Registry::register_condition_with_ports`]: crate::Registry::register_condition_with_ports
///
/// ```
/// use bt_core::{Blackboard, Error, Port, PortMap, Registry, Status};
/// let mut registry = Registry::<Blackboard>::new();
/// registry.register_condition_with_ports(
///     "Near",
///     &[
///         Port::input::<f64>("radius").with_default(0.5).describe("how near, in metres"),
///         Port::input_any("target").required(),
///     ],
///     |bb: &Blackboard, ports: &PortMap| {
///         matches!(ports.get::<f64>(bb, "radius"), Ok(Some(r)) if r == 0.5)
///     },
/// );
/// let load = |xml: &str| registry.load_tree(&format!(
///     r#"<root BTCPP_format="4"><BehaviorTree ID="M">
///   {xml}</BehaviorTree></root>"#));
/// // A literal that is not a number, and a required input left out: typed errors at load.
/// let err = load(r#"<Near radius="far" target="{goal}"/>"#).err().unwrap();
/// assert!(matches!(err, Error::BadAttribute { line: 2, column: 3, .. }), "{err}");
/// let err = load(r#"<Near radius="1"/>"#).err().unwrap();
/// assert_eq!(err.to_string(), "node 'Near' at 2:3: attribute 'target' is missing (a required input)");
/// // An absent radius reads its default.
/// let mut tree = load(r#"<Near target="{goal}"/>"#)?;
/// assert_eq!(tree.tick(&mut Blackboard::new()), Status::Success);
/// # Ok::<(), Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Port {
    pub(crate) name: &'static str,
    pub(crate) direction: PortDirection,
    check: Option<Check>,
    type_name: &'static str,
    default: Option<String>,
    description: Option<String>,
    required: bool,
}

/// Whether a literal value parses as the port's type.
type Check = fn(&str) -> Result<(), String>;

fn parses_as<T: FromPort>(text: &str) -> Result<(), String> {
    T::from_port(text).map(|_| ())
}

/// BT.CPP's type name for a port of any type.
pub(crate) const ANY_TYPE: &str = "AnyTypeAllowed";

impl Port {
    fn new(name: &'static str, direction: PortDirection) -> Port {
        Port {
            name,
            direction,
            check: None,
            type_name: ANY_TYPE,
            default: None,
            description: None,
            required: false,
        }
    }
    /// An input whose literal values must parse as `T`.
    pub fn input<T: FromPort>(name: &'static str) -> Port {
        Port {
            check: Some(parses_as::<T>),
            type_name: T::type_name(),
            ..Port::new(name, PortDirection::Input)
        }
    }
    /// An input of any type (read as the node likes).
    pub fn input_any(name: &'static str) -> Port {
        Port::new(name, PortDirection::Input)
    }
    /// An output: the blackboard entry the node writes.
    pub fn output(name: &'static str) -> Port {
        Port::new(name, PortDirection::Output)
    }
    /// An input and output of any type.
    pub fn inout(name: &'static str) -> Port {
        Port::new(name, PortDirection::InOut)
    }
    /// The value an absent attribute takes (a literal, or a blackboard entry `{key}`),
    /// checked against the port's type when a tree that uses it loads.
    pub fn with_default(mut self, value: impl std::fmt::Display) -> Port {
        self.default = Some(value.to_string());
        self
    }
    /// What the port means (shown by Groot2).
    pub fn describe(mut self, description: impl Into<String>) -> Port {
        self.description = Some(description.into());
        self
    }
    /// The attribute must be given (or have a default): a tree that leaves it out is
    /// refused at load.
    pub fn required(mut self) -> Port {
        self.required = true;
        self
    }
    /// The port's name.
    pub fn name(&self) -> &'static str {
        self.name
    }
    /// Which way the port carries values.
    pub fn direction(&self) -> PortDirection {
        self.direction
    }
    /// The type's name as BT.CPP writes it (`AnyTypeAllowed` for an untyped port).
    pub fn type_name(&self) -> &'static str {
        self.type_name
    }
    /// The default value, if any.
    pub fn default_value(&self) -> Option<&str> {
        self.default.as_deref()
    }
    /// The description, if any.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }
    /// Whether a tree must give the attribute.
    pub fn is_required(&self) -> bool {
        self.required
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
