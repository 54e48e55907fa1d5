//! Settings: one validation idiom ([`Validate`]) and a reference of every setting (name,
//! unit, default, range, description) read back from the types themselves.
//!
//! A settings type writes each setting once, on its field: the description as its doc
//! comment, the default as `#[default(..)]` (smart-default), the unit and the range as
//! `#[schemars(..)]` attributes (`extend("unit" = "m")`, `range(min = .., max = ..)` for
//! inclusive bounds, `extend("exclusiveMinimum" = ..)` for exclusive ones). [`reference()`]
//! walks the type's JSON Schema and its serialized default, so the reference cannot drift
//! from the code; the type's [`Validate`] impl enforces the ranges (each crate tests that
//! every declared bound is).
//!
//! ```
//! use push_mechanics::settings::{reference, Validate};
//! use push_mechanics::ContactTolerance;
//! let rows = reference::<ContactTolerance>();
//! assert_eq!(rows[0].name, "along");
//! assert_eq!(rows[0].unit.as_deref(), Some("m"));
//! assert_eq!((rows[0].default.as_f64(), rows[0].range.as_str()), (Some(0.025), "≥ 0"));
//! let bad = ContactTolerance { along: -1.0, ..ContactTolerance::default() };
//! assert!(bad.validate().is_err());
//! //! ```

use schemars::JsonSchema;
use serde::Serialize;
use serde_json::{Map, Value};

/// The one validation idiom of every settings type: `validate` checks a value (finite,
/// in range, consistent), `validated` passes it on.
pub trait Validate {
    /// What a refused setting is reported as.
    type Error;

    /// Checks every setting: finite, within its range, consistent with the others.
    fn validate(&self) -> Result<(), Self::Error>;

    /// The value itself, once [`Validate::validate`] accepts it.
    fn validated(self) -> Result<Self, Self::Error>
    where
        Self: Sized,
    {
        self.validate()?;
        Ok(self)
    }
}

/// One setting of a settings type, as [`reference()`] reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// Its path in a settings file, dotted (`planner.reposition.standoff`).
    pub name: String,
    /// Its SI unit, if it has one (`m`, `rad`, `s`, `m/s`).
    pub unit: Option<String>,
    /// Its default, as a settings file writes it (JSON).
    pub default: Value,
    /// The values it takes: an interval (`(0, 10]`, `≥ 0`), the choices of an
    /// enumeration, `true or false`; `or null` where it may be left unset.
    pub range: String,
    /// The first paragraph of its doc comment.
    pub description: String,
    /// Its bounds, lower and upper.
    pub bounds: Bounds,
    /// A group of settings (a nested settings type): its rows follow under its name.
    pub group: bool,
    /// Whether it takes whole numbers (or arrays of them).
    pub integer: bool,
}

/// Every leaf setting of `T`, in field order, nested settings under their dotted paths.
pub fn reference<T: JsonSchema + Serialize + Default>() -> Vec<Setting> {
    let schema = schemars::schema_for!(T);
    let root = schema.as_value();
    let defs = root
        .get("$defs")
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    let default = serde_json::to_value(T::default()).unwrap_or(Value::Null);
    let mut rows = Vec::new();
    walk(root, &defs, &default, "", &mut rows);
    rows
}

/// A Markdown table of `rows`: setting, unit, default, range, description.
pub fn markdown_table(rows: &[Setting]) -> String {
    let mut out =
        String::from("| setting | unit | default | range | what it is |\n|---|---|---|---|---|\n");
    for r in rows {
        let cell = |s: &str| s.replace('|', "\\|").replace('\n', " ");
        let default = match r.group {
            true => String::new(),
            false => format!("`{}`", cell(&r.default.to_string())),
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            r.name,
            r.unit.as_deref().unwrap_or(""),
            default,
            cell(&r.range),
            cell(&r.description),
        ));
    }
    out
}

/// The schema `s` refers to (through `$ref`), and whether `null` is allowed besides.
fn resolve<'a>(s: &'a Value, defs: &'a Map<String, Value>) -> (&'a Value, bool) {
    if let Some(name) = s
        .get("$ref")
        .and_then(Value::as_str)
        .and_then(|r| r.strip_prefix("#/$defs/"))
    {
        if let Some(d) = defs.get(name) {
            return (resolve(d, defs).0, false);
        }
    }
    if let Some(any) = s.get("anyOf").and_then(Value::as_array) {
        let is_null = |v: &Value| v.get("type").and_then(Value::as_str) == Some("null");
        if let (2, Some(inner)) = (any.len(), any.iter().find(|v| !is_null(v))) {
            if any.iter().any(is_null) {
                return (resolve(inner, defs).0, true);
            }
        }
    }
    (s, false)
}

fn walk(
    s: &Value,
    defs: &Map<String, Value>,
    default: &Value,
    path: &str,
    rows: &mut Vec<Setting>,
) {
    let (target, nullable) = resolve(s, defs);
    let props = target.get("properties").and_then(Value::as_object);
    if !path.is_empty() {
        let mut r = row(s, target, defs, default, path, nullable);
        if props.is_some() && !nullable {
            // A group of settings: its description heads the rows below it.
            r.default = Value::Null;
            r.range = String::new();
            r.group = true;
        }
        rows.push(r);
    }
    for (name, p) in props.into_iter().flatten() {
        let path = if path.is_empty() {
            name.clone()
        } else {
            format!("{path}.{name}")
        };
        let d = default.get(name).unwrap_or(&Value::Null);
        walk(p, defs, d, &path, rows);
    }
}

/// The first paragraph of a doc comment, on one line, its rustdoc links as plain code.
fn first_paragraph(doc: &str) -> String {
    let para = doc.split("\n\n").next().unwrap_or("").replace('\n', " ");
    let mut out = String::with_capacity(para.len());
    let mut rest = para.as_str();
    // `[`x`](path)` and `[`x`]` become `x`.
    while let Some(i) = rest.find("[`") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        match after.find("`]") {
            Some(j) => {
                out.push_str(&after[..j + 1]);
                rest = &after[j + 2..];
                if rest.starts_with('(') {
                    if let Some(k) = rest.find(')') {
                        rest = &rest[k + 1..];
                    }
                }
            }
            None => {
                out.push('[');
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

fn row(
    s: &Value,
    target: &Value,
    defs: &Map<String, Value>,
    default: &Value,
    path: &str,
    nullable: bool,
) -> Setting {
    let bounds = merge(bounds(s), bounds(target));
    let description = s
        .get("description")
        .or_else(|| target.get("description"))
        .and_then(Value::as_str)
        .map(first_paragraph)
        .unwrap_or_default();
    let unit = s
        .get("unit")
        .or_else(|| target.get("unit"))
        .and_then(Value::as_str)
        .map(str::to_string);
    let nullable = nullable || types(target).contains(&"null");
    Setting {
        name: path.to_string(),
        unit,
        default: default.clone(),
        range: range_text(target, defs, bounds, nullable),
        description,
        bounds,
        group: false,
        integer: is_integer(target),
    }
}

fn is_integer(s: &Value) -> bool {
    types(s).contains(&"integer")
        || s.get("items")
            .is_some_and(|i| types(i).contains(&"integer"))
}

/// A setting's lower and upper bound, each with whether it is inclusive (`None`:
/// unbounded on that side).
pub type Bounds = (Option<(f64, bool)>, Option<(f64, bool)>);

/// The bounds a schema declares, on itself or on an array's items (each side from the
/// first that has it).
fn bounds(s: &Value) -> Bounds {
    let num = |k: &str| s.get(k).and_then(Value::as_f64);
    let lo = num("exclusiveMinimum")
        .map(|v| (v, false))
        .or(num("minimum").map(|v| (v, true)));
    let hi = num("exclusiveMaximum")
        .map(|v| (v, false))
        .or(num("maximum").map(|v| (v, true)));
    merge((lo, hi), s.get("items").map(bounds).unwrap_or_default())
}

fn merge(a: Bounds, b: Bounds) -> Bounds {
    (a.0.or(b.0), a.1.or(b.1))
}

fn types(s: &Value) -> Vec<&str> {
    match s.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(ts)) => ts.iter().filter_map(Value::as_str).collect(),
        _ => Vec::new(),
    }
}

fn range_text(s: &Value, defs: &Map<String, Value>, b: Bounds, nullable: bool) -> String {
    let choices: Vec<String> = match (s.get("enum"), s.get("oneOf")) {
        (Some(Value::Array(e)), _) => e.iter().map(Value::to_string).collect(),
        (_, Some(Value::Array(o))) => o
            .iter()
            .filter_map(|v| {
                let v = resolve(v, defs).0;
                v.get("const")
                    .map(Value::to_string)
                    .or_else(|| v.get("enum").map(Value::to_string))
                    .or_else(|| {
                        // An object variant (a tagged enum's): its tag first, then each
                        // field with its range and unit.
                        let props = v.get("properties")?.as_object()?;
                        let (tags, fields): (Vec<_>, Vec<_>) =
                            props.iter().partition(|(_, p)| p.get("const").is_some());
                        let parts: Vec<String> = tags
                            .iter()
                            .map(|(k, p)| format!("\"{k}\": {}", p["const"]))
                            .chain(fields.iter().map(|(k, p)| {
                                let p = resolve(p, defs).0;
                                let unit = p.get("unit").and_then(Value::as_str);
                                let mut range = range_text(p, defs, bounds(p), false);
                                if range.is_empty() {
                                    range = "…".into();
                                }
                                match unit {
                                    Some(u) => format!("\"{k}\": {range} {u}"),
                                    None => format!("\"{k}\": {range}"),
                                }
                            }))
                            .collect();
                        Some(format!("{{{}}}", parts.join(", ")))
                    })
            })
            .collect(),
        _ => Vec::new(),
    };
    let integer = is_integer(s);
    let fmt = |v: f64| {
        if v.abs() >= 1e6 {
            format!("{v:e}")
        } else if integer || v.fract() == 0.0 {
            format!("{}", v as i64)
        } else {
            format!("{v}")
        }
    };
    let mut text = if !choices.is_empty() {
        choices.join(", ")
    } else if types(s).contains(&"boolean") {
        "true or false".to_string()
    } else {
        match b {
            (Some((lo, li)), Some((hi, hi_in))) => format!(
                "{}{}, {}{}",
                if li { '[' } else { '(' },
                fmt(lo),
                fmt(hi),
                if hi_in { ']' } else { ')' }
            ),
            (Some((lo, true)), None) => format!("≥ {}", fmt(lo)),
            (Some((lo, false)), None) => format!("> {}", fmt(lo)),
            (None, Some((hi, true))) => format!("≤ {}", fmt(hi)),
            (None, Some((hi, false))) => format!("< {}", fmt(hi)),
            (None, None) => String::new(),
        }
    };
    if let (Some(n), Some(x)) = (s.get("minItems"), s.get("maxItems")) {
        if n == x {
            text = format!("{n} numbers, each {text}");
        }
    }
    if nullable {
        text = if text.is_empty() {
            "null or a value".into()
        } else {
            format!("{text}, or null")
        };
    }
    text
}
