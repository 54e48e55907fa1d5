//! Durations in settings files, as a person writes them: seconds as a number (`0.5`), a
//! string with a unit (`"200 ms"`, `"1.5 s"`, `"2 min"`; also `ns`, `us`, `µs`, `h`), or
//! serde's own `{secs, nanos}`. Written back as seconds. Use with
//! `#[serde(with = "push_mechanics::seconds")]` (or `seconds::option` on an
//! `Option<Duration>`). A duration below 10⁶ s reads back to the nanosecond.
//!
//! ```
//! use std::time::Duration;
//! #[derive(serde::Deserialize)]
//! struct Settings {
//!     #[serde(with = "push_mechanics::seconds")]
//!     period: Duration,
//! }
//! for text in [r#"{"period": 0.2}"#, r#"{"period": "200 ms"}"#,
//!              r#"{"period": {"secs": 0, "nanos": 200000000}}"#] {
//!     let s: Settings = serde_json::from_str(text).unwrap();
//!     assert_eq!(s.period, Duration::from_millis(200));
//! }
//! assert!(serde_json::from_str::<Settings>(r#"{"period": -1}"#).is_err());
//! ```

use serde::{de::Error as _, Deserialize, Deserializer, Serializer};
use std::time::Duration;

/// Longest duration a settings file may give: 10⁹ s (about 32 years).
pub const MAX_SECONDS: f64 = 1e9;

#[derive(Deserialize)]
#[serde(untagged)]
enum Written {
    Seconds(f64),
    Text(String),
    Parts { secs: u64, nanos: u32 },
}

/// Writes `d` as seconds.
pub fn serialize<S: Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

/// Reads a duration written in any of the module's forms.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Duration, D::Error> {
    match Written::deserialize(d)? {
        Written::Seconds(s) => from_seconds(s).map_err(D::Error::custom),
        Written::Text(t) => parse(&t).map_err(D::Error::custom),
        Written::Parts { secs, nanos } => {
            if nanos >= 1_000_000_000 || secs as f64 > MAX_SECONDS {
                return Err(D::Error::custom(format!(
                    "duration {{secs: {secs}, nanos: {nanos}}}: nanos must be below 10⁹ and the whole at most {MAX_SECONDS} s"
                )));
            }
            Ok(Duration::new(secs, nanos))
        }
    }
}

fn from_seconds(s: f64) -> Result<Duration, String> {
    if !(s.is_finite() && (0.0..=MAX_SECONDS).contains(&s)) {
        return Err(format!(
            "duration {s} s: must be a finite number of seconds in [0, {MAX_SECONDS}]"
        ));
    }
    // Rounded to the nanosecond, so that 0.1 reads as exactly 100 ms.
    let nanos = (s * 1e9).round();
    Ok(Duration::new(
        (nanos / 1e9).floor() as u64,
        (nanos % 1e9) as u32,
    ))
}

/// Parses `"<number> <unit>"` (the space optional).
fn parse(text: &str) -> Result<Duration, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
        .unwrap_or(t.len());
    let (number, unit) = (t[..split].trim(), t[split..].trim());
    let value: f64 = number
        .parse()
        .map_err(|_| format!("duration \"{text}\": not a number followed by a unit"))?;
    let scale = match unit {
        "ns" => 1e-9,
        "us" | "µs" => 1e-6,
        "ms" => 1e-3,
        "s" | "" => 1.0,
        "min" => 60.0,
        "h" => 3600.0,
        other => {
            return Err(format!(
                "duration \"{text}\": unknown unit \"{other}\" (ns, us, ms, s, min, h)"
            ))
        }
    };
    from_seconds(value * scale).map_err(|e| format!("duration \"{text}\": {e}"))
}

/// The same forms for an `Option<Duration>` (`null` or absent: `None`).
pub mod option {
    use super::*;

    /// Writes `d` as seconds, or `null`.
    pub fn serialize<S: Serializer>(d: &Option<Duration>, s: S) -> Result<S::Ok, S::Error> {
        match d {
            Some(d) => s.serialize_some(&d.as_secs_f64()),
            None => s.serialize_none(),
        }
    }

    /// Reads `null` or a duration in any of the module's forms.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Duration>, D::Error> {
        #[derive(Deserialize)]
        struct Wrapped(#[serde(with = "super")] Duration);
        Ok(Option::<Wrapped>::deserialize(d)?.map(|w| w.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[derive(serde::Serialize, Deserialize, Debug, PartialEq)]
    struct S {
        #[serde(with = "super")]
        d: Duration,
        #[serde(with = "super::option", default)]
        o: Option<Duration>,
    }

    fn read(text: &str) -> Result<S, serde_json::Error> {
        serde_json::from_str(text)
    }

    #[test]
    fn every_form_reads_and_bad_ones_are_refused() {
        let ms = |m| Duration::from_millis(m);
        for (text, d) in [
            ("0.1", ms(100)),
            ("2", ms(2000)),
            ("\"200 ms\"", ms(200)),
            ("\"1.5s\"", ms(1500)),
            ("\"2 min\"", ms(120_000)),
            ("\"500us\"", Duration::from_micros(500)),
            ("\"3\"", ms(3000)),
            ("{\"secs\": 1, \"nanos\": 5}", Duration::new(1, 5)),
        ] {
            assert_eq!(read(&format!("{{\"d\": {text}}}")).unwrap().d, d, "{text}");
        }
        for bad in [
            "-1",
            "1e300",
            "\"-2 s\"",
            "\"fast\"",
            "\"2 weeks\"",
            "\"NaN s\"",
            "{\"secs\": 1, \"nanos\": 1000000000}",
            "true",
        ] {
            assert!(read(&format!("{{\"d\": {bad}}}")).is_err(), "{bad}");
        }
        let s = read("{\"d\": 1, \"o\": \"250 ms\"}").unwrap();
        assert_eq!(s.o, Some(ms(250)));
        assert_eq!(read("{\"d\": 1, \"o\": null}").unwrap().o, None);
        assert_eq!(read("{\"d\": 1}").unwrap().o, None);
    }

    proptest! {
        /// Written as seconds, read back to the same nanosecond (below 10⁶ s, where an
        /// f64 of seconds still holds every nanosecond).
        #[test]
        fn seconds_round_trip(nanos in 0u64..1_000_000_000_000_000) {
            let s = S { d: Duration::from_nanos(nanos), o: Some(Duration::from_nanos(nanos / 3)) };
            let back = read(&serde_json::to_string(&s).unwrap()).unwrap();
            prop_assert_eq!(back, s);
        }
    }
}
