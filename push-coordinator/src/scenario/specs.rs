//! A scenario file's model mismatch and occupancy grid.

use crate::Error;
use push_mechanics::Validate;
use push_mechanics::{ModelMismatch, MAX_SETTINGS_BYTES};
use serde::{Deserialize, Serialize};

/// A model mismatch in a scenario file: a profile's name, or its fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MismatchSpec {
    /// `"ideal"` or `"paper"`.
    Named(String),
    /// The fields of a `ModelMismatch`.
    Profile(ModelMismatch),
}

impl Default for MismatchSpec {
    fn default() -> Self {
        MismatchSpec::Named("ideal".into())
    }
}

impl MismatchSpec {
    /// From a command line: a profile's name, or a JSON file of its fields.
    pub fn from_arg(arg: &str) -> Result<Self, Error> {
        if ModelMismatch::named(arg).is_some() {
            return Ok(MismatchSpec::Named(arg.into()));
        }
        let text = push_mechanics::read_user_text(arg.as_ref(), MAX_SETTINGS_BYTES, None).map_err(
            |e| {
                Error::Config(format!(
                    "mismatch '{arg}': not ideal, paper or a readable file ({e})"
                ))
            },
        )?;
        let m: ModelMismatch = serde_json::from_str(&text)
            .map_err(|e| Error::Config(format!("mismatch file {arg}: {e}")))?;
        let spec = MismatchSpec::Profile(m);
        spec.resolve()?;
        Ok(spec)
    }

    /// The profile with its departure from ideal scaled by `level` (see
    /// `ModelMismatch::scaled`).
    pub fn scaled(&self, level: f64) -> Result<Self, Error> {
        Ok(MismatchSpec::Profile(self.resolve()?.scaled(level)?))
    }

    /// The profile, checked.
    pub fn resolve(&self) -> Result<ModelMismatch, Error> {
        match self {
            MismatchSpec::Named(name) => ModelMismatch::named(name).ok_or_else(|| {
                Error::Config(format!("unknown mismatch profile '{name}' (ideal, paper)"))
            }),
            MismatchSpec::Profile(m) => Ok(m.validated()?),
        }
    }
}

/// An occupancy grid in a scenario file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Rows, top first; `#` is occupied.
    pub rows: Vec<String>,
    /// Metres per cell.
    pub resolution: f64,
    /// World position of the bottom-left cell's corner.
    pub origin: [f64; 2],
}
