//! The calibration file (TOML) `railwear calibrate` writes and the
//! forecast reads (`calibration = "…"` in the fleet file, or
//! `--calibration`): the wear-rate factor of each trajectory group and of
//! each measured wheelset, with their 80 % intervals (P10, P90), the
//! spread of the group's wheelsets about it, and what was fitted to what.
//! One definition serves the writer and the reader.
//!
//! Applied to a fleet, every wheelset gets a [`WearFactor`]: its own
//! entry's; else, where its group is calibrated, its group's with the
//! interval a wheelset of the group not yet measured has (the group's
//! uncertainty and the wheelsets' spread about it, added on the log
//! scale); else 1 (the law's own rates).

use super::{Fleet, InputFile, input_error, sha256_hex};
use crate::error::Result;
use serde::{Deserialize, Serialize};

/// The format's name, first in every file.
pub const CALIBRATION_FORMAT: &str = "railwear calibration 1";

/// The standard normal's 90 % quantile: an 80 % interval's half-width in
/// standard deviations.
pub const Z_80: f64 = 1.281_551_565_544_600_5;

/// A wheelset's factor on every wear rate, from a calibration: its
/// trajectory's distances are divided by it ([`crate::fleet::wear_loop::stretched`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearFactor {
    /// The factor's best value (its posterior's mode) [-].
    pub k: f64,
    /// Its 10th and 90th percentiles [-] (both `k` without a calibration).
    pub p10: f64,
    /// The 90th [-].
    pub p90: f64,
    /// The part of its uncertainty its group's wheelsets share: the
    /// standard deviation of the group's ln k [-] (0 without a calibration).
    pub shared: f64,
    /// Whether a calibration gave it (else the law's own rates).
    pub calibrated: bool,
}

impl WearFactor {
    /// The standard deviation of its ln k [-], from its 80 % interval.
    pub fn ln_sd(&self) -> f64 {
        (self.p90 / self.p10).ln() / (2.0 * Z_80)
    }
}

impl Default for WearFactor {
    /// The law's own rates, with no uncertainty stated.
    fn default() -> Self {
        Self {
            k: 1.0,
            p10: 1.0,
            p90: 1.0,
            shared: 0.0,
            calibrated: false,
        }
    }
}

/// The calibration file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationFile {
    /// [`CALIBRATION_FORMAT`].
    pub format: String,
    /// The fleet it was fitted on (its name).
    pub fleet: String,
    /// The measurement history it was fitted to (as its file was named).
    pub measurements: String,
    /// The gauges' measurement noise assumed: one standard deviation.
    pub noise: NoiseEntry,
    /// One per trajectory group with inspections.
    #[serde(default)]
    pub groups: Vec<GroupEntry>,
    /// One per wheelset with inspections.
    #[serde(default)]
    pub wheelsets: Vec<WheelsetEntry>,
}

/// The gauges' noise in the file [mm].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseEntry {
    /// Flange thickness Sd [mm].
    pub sd_mm: f64,
    /// Flange height Sh [mm].
    pub sh_mm: f64,
    /// Flange slope qR [mm].
    pub qr_mm: f64,
}

/// A trajectory group's factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupEntry {
    /// The group's trajectory id (`TYPE/ROUTE/axleP`).
    pub trajectory: String,
    /// The factor on every wear rate that fits its inspections best [-].
    pub factor: f64,
    /// The 80 % interval's lower end [-].
    pub factor_p10: f64,
    /// Its upper end [-].
    pub factor_p90: f64,
    /// The spread τ of its wheelsets' own factors about it, on the log scale [-].
    pub spread: f64,
    /// Inspections fitted.
    pub inspections: usize,
    /// Wheelsets they are of.
    pub wheelsets: usize,
    /// The factor on its route's flange friction that fits best, where the
    /// calibration fitted one (`railwear calibrate --flange-mu-factors`) [-]:
    /// the forecast runs the group's trajectories on that friction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flange_mu_factor: Option<f64>,
    /// Its 80 % interval's lower end [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flange_mu_factor_p10: Option<f64>,
    /// Its upper end [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flange_mu_factor_p90: Option<f64>,
}

/// A wheelset's own factor (its group's, updated by its own inspections).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsetEntry {
    /// The wheelset's id.
    pub id: String,
    /// Its factor's posterior mode [-].
    pub factor: f64,
    /// The 80 % interval's lower end [-].
    pub factor_p10: f64,
    /// Its upper end [-].
    pub factor_p90: f64,
    /// Its inspections fitted.
    pub inspections: usize,
}

impl CalibrationFile {
    /// The file as TOML text.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("a calibration serialises");
        format!(
            "# Written by `railwear calibrate`: wear-rate factors fitted to a fleet's\n\
             # measured gauges (docs/models/calibration.md). A forecast reads it with\n\
             # `calibration = \"FILE\"` in the fleet file or `--calibration FILE`.\n\n{body}"
        )
    }

    /// The file of TOML `text` (`file` names it in errors), every value checked.
    pub fn parse(text: &str, file: &str) -> Result<Self> {
        let c: Self = toml::from_str(text).map_err(|e| crate::error::toml_error(text, file, &e))?;
        if c.format != CALIBRATION_FORMAT {
            return Err(input_error(
                file,
                0,
                "format",
                format!("`{}`; expected `{CALIBRATION_FORMAT}`", c.format),
            ));
        }
        for (field, v) in [
            ("noise.sd_mm", c.noise.sd_mm),
            ("noise.sh_mm", c.noise.sh_mm),
            ("noise.qr_mm", c.noise.qr_mm),
        ] {
            if !(v > 0.0 && v <= 5.0) {
                return Err(input_error(
                    file,
                    0,
                    field,
                    format!("{v}; expected above 0 and at most 5 mm"),
                ));
            }
        }
        for g in &c.groups {
            let field = |f: &str| format!("groups `{}`.{f}", g.trajectory);
            check_factor(file, &field("factor"), g.factor_p10, g.factor, g.factor_p90)?;
            if !(0.0..=3.0).contains(&g.spread) {
                return Err(input_error(
                    file,
                    0,
                    &field("spread"),
                    format!("{}; expected 0 to 3 (on the log scale)", g.spread),
                ));
            }
            match (
                g.flange_mu_factor,
                g.flange_mu_factor_p10,
                g.flange_mu_factor_p90,
            ) {
                (None, None, None) => {}
                (Some(f), Some(p10), Some(p90)) => {
                    check_factor(file, &field("flange_mu_factor"), p10, f, p90)?
                }
                _ => {
                    return Err(input_error(
                        file,
                        0,
                        &field("flange_mu_factor"),
                        "expected flange_mu_factor with flange_mu_factor_p10 and flange_mu_factor_p90, or none of them".into(),
                    ));
                }
            }
        }
        for w in &c.wheelsets {
            let field = format!("wheelsets `{}`.factor", w.id);
            check_factor(file, &field, w.factor_p10, w.factor, w.factor_p90)?;
        }
        Ok(c)
    }
}

/// A factor and its interval: each above 0, at most 100, in order.
fn check_factor(file: &str, field: &str, p10: f64, k: f64, p90: f64) -> Result<()> {
    let ok = |v: f64| v > 0.0 && v <= 100.0;
    if !(ok(p10) && ok(k) && ok(p90) && p10 <= k && k <= p90) {
        return Err(input_error(
            file,
            0,
            field,
            format!(
                "{k} in {p10} … {p90}; expected factors above 0 and at most 100 with P10 ≤ factor ≤ P90"
            ),
        ));
    }
    Ok(())
}

impl Fleet {
    /// Every wheelset's wear factor from the calibration of TOML `text`
    /// (`file` names it in errors and in the exports' metadata), replacing
    /// any the fleet had. Refused where it names a group or wheelset the
    /// fleet does not have (a calibration of another fleet or list).
    pub fn apply_calibration(&mut self, text: &str, file: &str) -> Result<()> {
        let c = CalibrationFile::parse(text, file)?;
        let mut factors = vec![None; self.wheelsets.len()];
        let mut flange_mu_factors = std::collections::BTreeMap::new();
        let groups: Vec<String> = (0..self.wheelsets.len())
            .map(|w| self.group_id(w))
            .collect();
        for g in &c.groups {
            if !groups.contains(&g.trajectory) {
                return Err(input_error(
                    file,
                    0,
                    "groups.trajectory",
                    format!(
                        "`{}` is not a trajectory group of fleet `{}`; expected one of {} (rerun `railwear calibrate` on this fleet)",
                        g.trajectory,
                        self.name,
                        distinct(&groups).join(", ")
                    ),
                ));
            }
            if let Some(f) = g.flange_mu_factor {
                let w = groups.iter().position(|id| *id == g.trajectory);
                let route = self.wheelsets[w.expect("a group of the fleet")].route;
                self.check_flange_mu_factor(route, f)
                    .map_err(|m| input_error(file, 0, "groups.flange_mu_factor", m))?;
                flange_mu_factors.insert(g.trajectory.clone(), f);
            }
            // A wheelset of the group without inspections of its own.
            let shared = (g.factor_p90 / g.factor_p10).ln() / (2.0 * Z_80);
            let spread = shared.hypot(g.spread);
            let f = WearFactor {
                k: g.factor,
                p10: g.factor * (-Z_80 * spread).exp(),
                p90: g.factor * (Z_80 * spread).exp(),
                shared,
                calibrated: true,
            };
            for (w, id) in groups.iter().enumerate() {
                if *id == g.trajectory {
                    factors[w] = Some(f);
                }
            }
        }
        for e in &c.wheelsets {
            let w = self.wheelsets.iter().position(|w| w.id == e.id).ok_or_else(|| {
                input_error(
                    file,
                    0,
                    "wheelsets.id",
                    format!(
                        "`{}` is not in fleet `{}`'s wheelset list (rerun `railwear calibrate` on this list)",
                        e.id, self.name
                    ),
                )
            })?;
            factors[w] = Some(WearFactor {
                k: e.factor,
                p10: e.factor_p10,
                p90: e.factor_p90,
                shared: factors[w].map_or(0.0, |f| f.shared),
                calibrated: true,
            });
        }
        for (ws, f) in self.wheelsets.iter_mut().zip(factors) {
            ws.wear_factor = f.unwrap_or_default();
        }
        self.flange_mu_factors = flange_mu_factors;
        if let Some(old) = self.calibration.take() {
            self.inputs.retain(|i| i.name != old);
        }
        self.inputs.push(InputFile {
            name: file.to_string(),
            sha256: sha256_hex(text.as_bytes()),
        });
        self.calibration = Some(file.to_string());
        Ok(())
    }

    /// [`apply_calibration`](Self::apply_calibration) from the file at `path`.
    pub fn apply_calibration_file(&mut self, path: &std::path::Path) -> Result<()> {
        let text = crate::error::read_text(path)?;
        self.apply_calibration(&text, &path.display().to_string())
    }
}

/// `names` without repeats, in their order.
fn distinct(names: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for n in names {
        if !out.contains(n) {
            out.push(n.clone());
        }
    }
    out
}
