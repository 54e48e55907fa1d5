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
}

impl Ports<'_> {
    /// The port's value, `None` if the attribute is absent.
    pub fn get<T: FromPort>(&self, port: &str) -> Result<Option<T>, Error> {
        match self.values.iter().find(|(k, _)| *k == port) {
            None => Ok(None),
            Some((_, text)) => T::from_port(text)
                .map(Some)
                .map_err(|problem| self.error(port, &problem)),
        }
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
