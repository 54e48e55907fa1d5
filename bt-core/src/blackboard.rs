//! A string-keyed, typed blackboard with BehaviorTree.CPP 4's scopes, for trees loaded
//! from XML: ports (`{key}`), SubTree remapping and `_autoremap`, scripts.

use std::any::Any;
use std::collections::HashMap;
use std::fmt;

/// A blackboard value that scripts can read and write; any other `Send` type can be
/// stored too (see [`Blackboard::set`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `true` / `false`.
    Bool(bool),
    /// An integer (script literals without a fraction).
    Int(i64),
    /// A real number (every script arithmetic result, as in BT.CPP).
    Double(f64),
    /// Text (script literals in single quotes, literal ports, `..` concatenation).
    Str(String),
}

impl Value {
    /// The value as a number, if it is one (booleans are 0 and 1).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Bool(b) => Some(f64::from(u8::from(*b))),
            Value::Int(i) => Some(*i as f64),
            Value::Double(d) => Some(*d),
            Value::Str(_) => None,
        }
    }

    /// The value as text, the way BT.CPP prints it into a string port.
    pub fn to_text(&self) -> String {
        match self {
            Value::Bool(b) => u8::from(*b).to_string(),
            Value::Int(i) => i.to_string(),
            Value::Double(d) if d.is_finite() => format!("{d:.6}"),
            Value::Double(d) => d.to_string(),
            Value::Str(s) => s.clone(),
        }
    }

    fn kind(&self) -> &'static str {
        match self {
            Value::Bool(_) => "bool",
            Value::Int(_) => "int",
            Value::Double(_) => "double",
            Value::Str(_) => "string",
        }
    }

    /// `self` converted to the type of `like` (an entry keeps the type it was created
    /// with, as in BT.CPP).
    fn cast_like(self, like: &Value) -> Result<Value, String> {
        let fail = |v: &Value| {
            format!(
                "cannot store {} {} in a {} entry",
                v.kind(),
                v.to_text(),
                like.kind()
            )
        };
        Ok(match (like, &self) {
            (Value::Str(_), Value::Str(_)) => self,
            // BT.CPP converts text to numbers, never numbers to text.
            (Value::Str(_), _) => return Err(fail(&self)),
            (_, Value::Str(s)) => match like {
                Value::Int(_) => Value::Int(s.trim().parse().map_err(|_| fail(&self))?),
                Value::Double(_) => Value::Double(s.trim().parse().map_err(|_| fail(&self))?),
                _ => return Err(fail(&self)),
            },
            (Value::Int(_), v) => {
                let x = v.as_f64().unwrap_or(f64::NAN);
                if x.fract() != 0.0 || !x.is_finite() || x.abs() > 9.0e15 {
                    return Err(fail(&self));
                }
                Value::Int(x as i64)
            }
            (Value::Double(_), v) => Value::Double(v.as_f64().unwrap_or(f64::NAN)),
            (Value::Bool(_), v) => Value::Bool(v.as_f64().unwrap_or(0.0) != 0.0),
        })
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_text())
    }
}

enum Entry {
    Value(Value),
    Other(Box<dyn Any + Send>),
}

/// A SubTree instance's blackboard, as the loaded XML lays it out.
#[cfg(feature = "xml")]
#[derive(Debug, Default)]
pub(crate) struct ScopeSpec {
    pub(crate) parent: Option<usize>,
    /// SubTree port remapping: this scope's key -> the parent's key.
    pub(crate) remap: HashMap<String, String>,
    /// SubTree ports given literally: entries the scope starts with (as text).
    pub(crate) literals: HashMap<String, String>,
    pub(crate) autoremap: bool,
}

/// The scopes of one loaded tree (shared by its nodes): scope 0 is the root tree's.
#[cfg(feature = "xml")]
#[derive(Debug, Default)]
pub(crate) struct Layout {
    pub(crate) scopes: Vec<ScopeSpec>,
}

#[cfg(feature = "xml")]
impl Layout {
    /// Where `key` lives seen from `scope`: the scope and key that hold it (or would
    /// hold it, when `create`), following remapping, autoremap and `@`.
    fn resolve<'a>(
        &'a self,
        bb: &Blackboard,
        mut scope: usize,
        key: &'a str,
        create: bool,
    ) -> Option<(usize, &'a str)> {
        if let Some(root_key) = key.strip_prefix('@') {
            return Some((0, root_key));
        }
        let mut key = key;
        // Bounded by the depth of the scope tree.
        for _ in 0..=self.scopes.len() {
            let spec = self.scopes.get(scope)?;
            if bb.local(scope, key).is_some() || spec.literals.contains_key(key) {
                return Some((scope, key));
            }
            match (spec.parent, spec.remap.get(key)) {
                (Some(p), Some(parent_key)) => {
                    key = parent_key;
                    scope = p;
                }
                (Some(p), None) if spec.autoremap => scope = p,
                _ => return create.then_some((scope, key)),
            }
        }
        None
    }

    pub(crate) fn value(&self, bb: &Blackboard, scope: usize, key: &str) -> Option<Value> {
        let (s, k) = self.resolve(bb, scope, key, false)?;
        match bb.local(s, k) {
            Some(Entry::Value(v)) => Some(v.clone()),
            Some(Entry::Other(_)) => None,
            None => self.scopes[s]
                .literals
                .get(k)
                .map(|t| Value::Str(t.clone())),
        }
    }

    pub(crate) fn get<'b, T: Any>(
        &self,
        bb: &'b Blackboard,
        scope: usize,
        key: &str,
    ) -> Option<&'b T> {
        let (s, k) = self.resolve(bb, scope, key, false)?;
        match bb.local(s, k)? {
            Entry::Other(v) => v.downcast_ref(),
            Entry::Value(_) => None,
        }
    }

    pub(crate) fn set_value(
        &self,
        bb: &mut Blackboard,
        scope: usize,
        key: &str,
        value: Value,
    ) -> Result<(), String> {
        let (s, k) = self
            .resolve(bb, scope, key, true)
            .ok_or_else(|| format!("no blackboard scope for '{key}'"))?;
        let old = match bb.local(s, k) {
            Some(Entry::Value(old)) => Some(old.clone()),
            Some(Entry::Other(_)) => None,
            None => self.scopes[s]
                .literals
                .get(k)
                .map(|t| Value::Str(t.clone())),
        };
        let value = match old {
            Some(old) => value.cast_like(&old)?,
            None => value,
        };
        bb.insert(s, k.to_string(), Entry::Value(value));
        Ok(())
    }

    pub(crate) fn set<T: Any + Send>(
        &self,
        bb: &mut Blackboard,
        scope: usize,
        key: &str,
        value: T,
    ) {
        if let Some((s, k)) = self.resolve(bb, scope, key, true) {
            bb.insert(s, k.to_string(), Entry::Other(Box::new(value)));
        }
    }

    pub(crate) fn remove(&self, bb: &mut Blackboard, scope: usize, key: &str) -> bool {
        match self.resolve(bb, scope, key, false) {
            Some((s, k)) => bb.scopes.get_mut(s).is_some_and(|m| m.remove(k).is_some()),
            None => false,
        }
    }
}

/// A string-keyed, typed blackboard, scoped as BehaviorTree.CPP 4's: the root tree has
/// one scope, each SubTree instance of a loaded XML tree its own, whose keys reach the
/// parent's only through the SubTree's remapping (`port="{parent_key}"`) or
/// `_autoremap="true"`; a key starting with `@` is the root's from anywhere. The methods
/// here read and write the root scope; nodes reach theirs through their ports.
///
/// Rust-built trees keep their compile-time-typed context; an XML tree that uses ports
/// or scripts runs over a context that embeds a `Blackboard` (see [`HasBlackboard`]).
///
/// ```
/// use bt_core::{Blackboard, Value};
/// let mut bb = Blackboard::new();
/// bb.set_value("goal_x", Value::Double(1.5)).unwrap();
/// bb.set("path", vec![(0.0, 0.0), (1.5, 0.0)]);
/// assert_eq!(bb.value("goal_x"), Some(Value::Double(1.5)));
/// assert_eq!(bb.get::<Vec<(f64, f64)>>("path").map(|p| p.len()), Some(2));
/// // An entry keeps its type: text that is no number cannot go into it.
/// assert!(bb.set_value("goal_x", Value::Str("far".into())).is_err());
/// ```
#[derive(Default)]
pub struct Blackboard {
    scopes: Vec<HashMap<String, Entry>>,
    last_error: Option<String>,
}

impl fmt::Debug for Blackboard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut m = f.debug_map();
        for (i, s) in self.scopes.iter().enumerate() {
            for (k, e) in s {
                match e {
                    Entry::Value(v) => m.entry(&format!("{i}:{k}"), v),
                    Entry::Other(_) => m.entry(&format!("{i}:{k}"), &"<opaque>"),
                };
            }
        }
        m.finish()
    }
}

/// A context that embeds a [`Blackboard`]: what XML trees with ports and scripts need.
pub trait HasBlackboard {
    /// The blackboard, to read.
    fn blackboard(&self) -> &Blackboard;
    /// The blackboard, to write.
    fn blackboard_mut(&mut self) -> &mut Blackboard;
}

impl HasBlackboard for Blackboard {
    fn blackboard(&self) -> &Blackboard {
        self
    }
    fn blackboard_mut(&mut self) -> &mut Blackboard {
        self
    }
}

impl Blackboard {
    /// An empty blackboard.
    pub fn new() -> Self {
        Self::default()
    }

    fn local(&self, scope: usize, key: &str) -> Option<&Entry> {
        self.scopes.get(scope)?.get(key)
    }

    fn insert(&mut self, scope: usize, key: String, entry: Entry) {
        if self.scopes.len() <= scope {
            self.scopes.resize_with(scope + 1, HashMap::new);
        }
        self.scopes[scope].insert(key, entry);
    }

    fn root(key: &str) -> &str {
        key.strip_prefix('@').unwrap_or(key)
    }

    /// A script-able value of the root scope, if `key` holds one.
    pub fn value(&self, key: &str) -> Option<Value> {
        match self.local(0, Self::root(key))? {
            Entry::Value(v) => Some(v.clone()),
            Entry::Other(_) => None,
        }
    }

    /// A value of type `T` of the root scope (one stored with [`Blackboard::set`]).
    pub fn get<T: Any>(&self, key: &str) -> Option<&T> {
        match self.local(0, Self::root(key))? {
            Entry::Other(v) => v.downcast_ref(),
            Entry::Value(_) => None,
        }
    }

    /// `true` if the root scope has `key`.
    pub fn contains(&self, key: &str) -> bool {
        self.local(0, Self::root(key)).is_some()
    }

    /// Stores a value of any `Send` type in the root scope (scripts cannot read it).
    pub fn set<T: Any + Send>(&mut self, key: &str, value: T) {
        self.insert(
            0,
            Self::root(key).to_string(),
            Entry::Other(Box::new(value)),
        );
    }

    /// Stores a script-able value in the root scope. An existing entry keeps its type:
    /// the value is converted to it, or refused (`"3"` fits an int entry, `"a"` not).
    pub fn set_value(&mut self, key: &str, value: Value) -> Result<(), String> {
        match self.local(0, Self::root(key)) {
            Some(Entry::Value(old)) => {
                let v = value.cast_like(&old.clone())?;
                self.insert(0, Self::root(key).to_string(), Entry::Value(v));
            }
            _ => self.insert(0, Self::root(key).to_string(), Entry::Value(value)),
        }
        Ok(())
    }

    /// Removes a root entry (BT.CPP's `UnsetBlackboard`); `false` if there was none.
    pub fn remove(&mut self, key: &str) -> bool {
        self.scopes
            .get_mut(0)
            .is_some_and(|m| m.remove(Self::root(key)).is_some())
    }

    /// The last error of a script or a port (a node that failed because of it): BT.CPP
    /// throws there, here the node fails and the reason is kept.
    pub fn last_error(&self) -> Option<&str> {
        self.last_error.as_deref()
    }

    #[cfg(feature = "xml")]
    pub(crate) fn record_error(&mut self, error: String) {
        self.last_error = Some(error);
    }

    /// The keys of the root scope, sorted.
    pub fn keys(&self) -> Vec<String> {
        let mut keys: Vec<_> = self
            .scopes
            .first()
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default();
        keys.sort();
        keys
    }
}
