//! Scenarios: what a scenario file (`railwear compare`) or a fleet file's
//! route entry changes — vehicle types replaced by other vehicles, routes'
//! friction management and speeds.

use super::{InputFile, input_error, sha256_hex};
use crate::error::Result;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Friction management and speeds laid over a route's own (a scenario):
/// where set, it replaces the friction of every section (`flange_mu`) or
/// of every curve (`gauge_face_mu`, `top_of_rail_mu`), and multiplies
/// every section's speed (`speed_factor`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RouteScenario {
    /// Wheel flange friction on every section (on-board flange lubrication) [-].
    pub flange_mu: Option<f64>,
    /// High-rail gauge-face friction in every curve (wayside lubricators) [-].
    pub gauge_face_mu: Option<f64>,
    /// Top-of-rail friction in every curve (a friction modifier) [-].
    pub top_of_rail_mu: Option<f64>,
    /// Every section's speed times this [-] (0.1 to 2).
    pub speed_factor: Option<f64>,
}

/// What a scenario file changes in a fleet (`railwear compare`): vehicle
/// types replaced by other vehicles, and routes' friction and speeds.
/// Its keys are the fleet file's; a key the fleet lacks is an error.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Its name (in the comparison's rows).
    pub name: String,
    /// One line on what it stands for.
    #[serde(default)]
    pub description: String,
    /// Vehicle type name → built-in vehicle or vehicle file, replacing the fleet's.
    #[serde(default)]
    pub(super) vehicle_types: BTreeMap<String, String>,
    /// Route name → what changes on it.
    #[serde(default)]
    pub(super) routes: BTreeMap<String, RouteOverlay>,
    /// Where it was read from, and its hash.
    #[serde(skip)]
    pub(super) input: Option<InputFile>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RouteOverlay {
    #[serde(default)]
    pub(super) flange_mu: Option<f64>,
    #[serde(default)]
    pub(super) gauge_face_mu: Option<f64>,
    #[serde(default)]
    pub(super) top_of_rail_mu: Option<f64>,
    #[serde(default)]
    pub(super) speed_factor: Option<f64>,
}

impl Scenario {
    /// The scenario that changes nothing, named `name`.
    pub fn unchanged(name: &str) -> Self {
        Self {
            name: name.into(),
            ..Self::default()
        }
    }

    /// A scenario file's text (`file` names it in errors).
    pub fn from_toml(text: &str, file: &str) -> Result<Self> {
        let mut s: Scenario =
            toml::from_str(text).map_err(|e| crate::error::toml_error(text, file, &e))?;
        if s.name.trim().is_empty() || s.name.contains(['/', '@']) {
            return Err(input_error(
                file,
                0,
                "name",
                format!("`{}`: expected a name without `/` or `@`", s.name),
            ));
        }
        s.input = Some(InputFile {
            name: file.to_string(),
            sha256: sha256_hex(text.as_bytes()),
        });
        Ok(s)
    }

    /// Reads a scenario file.
    pub fn from_file(path: &Path) -> Result<Self> {
        Self::from_toml(&crate::error::read_text(path)?, &path.display().to_string())
    }
}

impl RouteScenario {
    pub(super) fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// Checks every value against its range, naming the field of route `name`.
    pub(super) fn check(&self, file: &str, name: &str) -> Result<()> {
        for (field, v, lo, hi) in [
            ("flange_mu", self.flange_mu, 0.01, 1.0),
            ("gauge_face_mu", self.gauge_face_mu, 0.01, 1.0),
            ("top_of_rail_mu", self.top_of_rail_mu, 0.01, 1.0),
            ("speed_factor", self.speed_factor, 0.1, 2.0),
        ] {
            if let Some(v) = v
                && !(lo..=hi).contains(&v)
            {
                return Err(input_error(
                    file,
                    0,
                    &format!("routes.{name}.{field}"),
                    format!("{v}; expected {lo} to {hi}"),
                ));
            }
        }
        Ok(())
    }
}
