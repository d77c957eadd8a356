//! Wheel limits and the reprofiling projection: EN 15313's in-service
//! limits of flange thickness Sd (by wheel diameter), flange height Sh and
//! flange slope qR, overridable from a TOML file; the crossing of a limit
//! interpolated between wear-loop steps; the reprofiling cut that restores
//! the design profile inside a worn one; and the reprofilings left before
//! the scrap diameter.

use crate::error::{Error, Result};
use crate::profile::Profile;
use crate::profile::measure::DATUM_FROM_FLANGE_BACK;
use serde::Deserialize;
use std::path::Path;

/// Wheel limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Least flange thickness by wheel diameter: (smallest diameter [m], Sd [m]),
    /// largest diameter first; a wheel uses the first row its diameter reaches.
    pub sd_min: Vec<(f64, f64)>,
    /// Largest flange thickness [m].
    pub sd_max: f64,
    /// Largest flange height [m].
    pub sh_max: f64,
    /// Least flange slope qR [m].
    pub qr_min: f64,
    /// Wear allowance of the diameter: the scrap diameter is the new one less this [m].
    pub diameter_allowance: f64,
    /// Reprofile, too, when the wheelset's linear critical speed (its worn
    /// wheels' conicity at 3 mm, `crate::stability`) falls below the
    /// route's line speed times this factor [-]; `None`: no such limit.
    pub critical_speed_factor: Option<f64>,
}

impl Default for Limits {
    /// EN 15313: Sd ≥ 22 mm above 840 mm wheel diameter, 25 mm for
    /// 760–840 mm, 27.5 mm for 330–760 mm; Sd ≤ 33 mm; Sh ≤ 36 mm;
    /// qR ≥ 6.5 mm. Diameter allowance 80 mm, a UIC freight wheel's
    /// 920 → 840 mm (assumed for every wheel).
    fn default() -> Self {
        Self {
            sd_min: vec![(0.840, 0.022), (0.760, 0.025), (0.330, 0.0275)],
            sd_max: 0.033,
            sh_max: 0.036,
            qr_min: 0.0065,
            diameter_allowance: 0.080,
            critical_speed_factor: None,
        }
    }
}

/// The flange-thickness classes of the design profile a reprofiling may
/// cut (economic reprofiling, [`economic_cut`]), from the limits file:
/// none by default, every reprofiling then restoring the design profile.
#[derive(Debug, Clone, PartialEq)]
pub struct FlangeClasses {
    /// Their flange thickness Sd [m], thickest first (each below the design's).
    pub sd: Vec<f64>,
    /// How far above the Sd minimum at the diameter after its cut a
    /// class's Sd must stay [m].
    pub margin: f64,
}

impl Default for FlangeClasses {
    /// None, with a margin of 1 mm for when some are given.
    fn default() -> Self {
        Self {
            sd: Vec::new(),
            margin: DEFAULT_CLASS_MARGIN,
        }
    }
}

/// The margin of a class's Sd above its limit, unless the file gives one [m].
pub const DEFAULT_CLASS_MARGIN: f64 = 0.001;

impl FlangeClasses {
    /// The classes of a limits file (`flange_classes_mm = [31.5, 30.5, …]`,
    /// `flange_class_margin_mm`); none where it gives none.
    pub fn from_toml(text: &str, file: &str) -> Result<Self> {
        let bad = |field: &str, message: String| input_error(file, field, message);
        let f = LimitsFile::parse(text, file)?;
        let margin = match f.flange_class_margin_mm {
            None => DEFAULT_CLASS_MARGIN,
            Some(v) if v.is_finite() && (0.0..=10.0).contains(&v) => v * 1e-3,
            Some(v) => {
                return Err(bad(
                    "flange_class_margin_mm",
                    format!("{v}; expected 0 to 10 mm"),
                ));
            }
        };
        let mut sd = Vec::new();
        for (i, &v) in f.flange_classes_mm.iter().flatten().enumerate() {
            if !(v.is_finite() && (15.0..=40.0).contains(&v)) {
                return Err(bad(
                    &format!("flange_classes_mm[{i}]"),
                    format!("{v}; expected a flange thickness of 15 to 40 mm"),
                ));
            }
            if sd.iter().any(|&s: &f64| (s - v * 1e-3).abs() < 1e-9) {
                return Err(bad(
                    &format!("flange_classes_mm[{i}]"),
                    format!("{v} mm twice; expected each class once"),
                ));
            }
            sd.push(v * 1e-3);
        }
        sd.sort_by(|a, b| b.total_cmp(a));
        Ok(Self { sd, margin })
    }
}

/// Rail limits: the wear at which a section's rails are renewed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailLimits {
    /// Side wear at the gauge point, 14 mm below the top of the new rail [m].
    pub side_wear: f64,
    /// Head loss (vertical wear) at the crown of the new rail [m].
    pub head_loss: f64,
}

impl Default for RailLimits {
    /// 10 mm of side wear and 9 mm of head loss (assumed: an operator's
    /// limits for a 60 kg/m rail; give yours in the limits file).
    fn default() -> Self {
        Self {
            side_wear: 0.010,
            head_loss: 0.009,
        }
    }
}

impl RailLimits {
    /// The rail limits of a limits file (`rail_side_wear_mm`,
    /// `rail_head_loss_mm`); what it leaves out keeps the default.
    pub fn from_toml(text: &str, file: &str) -> Result<Self> {
        let f = LimitsFile::parse(text, file)?;
        let d = Self::default();
        let mm = |field: &str, v: Option<f64>, default: f64| match v {
            None => Ok(default),
            Some(v) if v.is_finite() && (0.5..=30.0).contains(&v) => Ok(v * 1e-3),
            Some(v) => Err(input_error(
                file,
                field,
                format!("{v}; expected 0.5 to 30 mm"),
            )),
        };
        Ok(Self {
            side_wear: mm("rail_side_wear_mm", f.rail_side_wear_mm, d.side_wear)?,
            head_loss: mm("rail_head_loss_mm", f.rail_head_loss_mm, d.head_loss)?,
        })
    }

    /// [`Self::from_toml`] of the file at `path`.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::from_toml(&text, &path.display().to_string())
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitsFile {
    #[serde(default)]
    sd_min: Option<Vec<SdRow>>,
    #[serde(default)]
    sd_max_mm: Option<f64>,
    #[serde(default)]
    sh_max_mm: Option<f64>,
    #[serde(default)]
    qr_min_mm: Option<f64>,
    #[serde(default)]
    diameter_allowance_mm: Option<f64>,
    #[serde(default)]
    critical_speed_factor: Option<f64>,
    #[serde(default)]
    flange_classes_mm: Option<Vec<f64>>,
    #[serde(default)]
    flange_class_margin_mm: Option<f64>,
    #[serde(default)]
    rail_side_wear_mm: Option<f64>,
    #[serde(default)]
    rail_head_loss_mm: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SdRow {
    diameter_from_mm: f64,
    sd_mm: f64,
}

/// An error of limits file `file` in `field`.
fn input_error(file: &str, field: &str, message: String) -> Error {
    Error::Input {
        file: file.to_string(),
        line: 0,
        field: field.to_string(),
        message,
    }
}

impl LimitsFile {
    /// The file's TOML, read.
    fn parse(text: &str, file: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| input_error(file, "toml", e.message().to_string()))
    }
}

/// Which limit a wheel reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Limit {
    /// Flange too thin.
    SdMin,
    /// Flange too thick.
    SdMax,
    /// Flange too high (tread worn hollow).
    ShMax,
    /// Flange face too steep.
    QrMin,
    /// Linear critical speed below the line speed times the factor (worn treads hunt).
    CriticalSpeed,
}

impl Limits {
    /// Reads overrides from a TOML file (`sd_min = [{ diameter_from_mm, sd_mm }, …]`,
    /// `sd_max_mm`, `sh_max_mm`, `qr_min_mm`, `diameter_allowance_mm`,
    /// `critical_speed_factor`; the flange classes are [`FlangeClasses`]);
    /// what the file leaves out keeps the default.
    pub fn from_toml(text: &str, file: &str) -> Result<Self> {
        let bad = |field: &str, message: String| input_error(file, field, message);
        let f = LimitsFile::parse(text, file)?;
        let mm = |field: &str, v: Option<f64>, default: f64, lo: f64, hi: f64| -> Result<f64> {
            match v {
                None => Ok(default),
                Some(v) if v.is_finite() && v >= lo && v <= hi => Ok(v * 1e-3),
                Some(v) => Err(bad(field, format!("{v}; expected {lo} to {hi} mm"))),
            }
        };
        let d = Self::default();
        let mut sd_min = match f.sd_min {
            None => d.sd_min.clone(),
            Some(rows) if rows.is_empty() => {
                return Err(bad(
                    "sd_min",
                    "an empty table; give at least one row".into(),
                ));
            }
            Some(rows) => rows
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    Ok((
                        mm(
                            &format!("sd_min[{i}].diameter_from_mm"),
                            Some(r.diameter_from_mm),
                            0.0,
                            0.0,
                            2000.0,
                        )?,
                        mm(
                            &format!("sd_min[{i}].sd_mm"),
                            Some(r.sd_mm),
                            0.0,
                            10.0,
                            40.0,
                        )?,
                    ))
                })
                .collect::<Result<Vec<_>>>()?,
        };
        sd_min.sort_by(|a, b| b.0.total_cmp(&a.0));
        Ok(Self {
            sd_min,
            sd_max: mm("sd_max_mm", f.sd_max_mm, d.sd_max, 20.0, 40.0)?,
            sh_max: mm("sh_max_mm", f.sh_max_mm, d.sh_max, 20.0, 50.0)?,
            qr_min: mm("qr_min_mm", f.qr_min_mm, d.qr_min, 1.0, 15.0)?,
            diameter_allowance: mm(
                "diameter_allowance_mm",
                f.diameter_allowance_mm,
                d.diameter_allowance,
                1.0,
                300.0,
            )?,
            critical_speed_factor: match f.critical_speed_factor {
                None => None,
                Some(v) if (0.5..=3.0).contains(&v) => Some(v),
                Some(v) => {
                    return Err(bad(
                        "critical_speed_factor",
                        format!("{v}; expected 0.5 to 3 (the line speed's multiple)"),
                    ));
                }
            },
        })
    }

    /// Reads overrides from a file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Least flange thickness for wheel diameter `d` [m].
    pub fn sd_min_at(&self, d: f64) -> f64 {
        self.sd_min
            .iter()
            .find(|(from, _)| d >= *from)
            .or(self.sd_min.last())
            .map_or(0.022, |r| r.1)
    }

    /// How far each limit still is, positive while it holds: for Sd (min
    /// and max), Sh and qR at diameter `d` [m], and the linear critical
    /// speed `critical` above the line speed `line` times the factor [m/s]
    /// (infinite where the limit is off, the speed unknown or infinite: stable).
    pub fn margins(
        &self,
        sd: f64,
        sh: f64,
        qr: f64,
        d: f64,
        critical: Option<f64>,
        line: f64,
    ) -> [(Limit, f64); 5] {
        let speed = match (self.critical_speed_factor, critical) {
            (Some(f), Some(v)) => v - f * line,
            _ => f64::INFINITY,
        };
        [
            (Limit::SdMin, sd - self.sd_min_at(d)),
            (Limit::SdMax, self.sd_max - sd),
            (Limit::ShMax, self.sh_max - sh),
            (Limit::QrMin, qr - self.qr_min),
            (Limit::CriticalSpeed, speed),
        ]
    }
}

impl Limit {
    /// How a report names it, with the limit's value.
    pub fn describe(self, limits: &Limits, d: f64) -> String {
        match self {
            Limit::SdMin => format!("Sd < {:.1} mm", limits.sd_min_at(d) * 1e3),
            Limit::SdMax => format!("Sd > {:.1} mm", limits.sd_max * 1e3),
            Limit::ShMax => format!("Sh > {:.1} mm", limits.sh_max * 1e3),
            Limit::QrMin => format!("qR < {:.1} mm", limits.qr_min * 1e3),
            Limit::CriticalSpeed => format!(
                "linear critical speed < {:.2} × line speed",
                limits.critical_speed_factor.unwrap_or(1.0)
            ),
        }
    }
}

/// Spacing of the comparison of design and worn profile [m].
const CUT_STEP: f64 = 0.05e-3;
/// The flange back face is turned, not cut radially: the comparison starts this far inside it [m].
const BACK_FACE: f64 = 1.0e-3;

/// The smallest radial cut [m] that puts the design profile, its flange
/// back where it was, inside the worn one: the largest excess of the
/// design height over the worn height over the tread and flange (from
/// 1 mm inside the flange back to the end both profiles share).
pub fn reprofiling_cut(design: &Profile, worn: &Profile) -> f64 {
    let lo = (-DATUM_FROM_FLANGE_BACK + BACK_FACE)
        .max(design.points()[0].0)
        .max(worn.points()[0].0);
    let hi = design.points()[design.points().len() - 1]
        .0
        .min(worn.points()[worn.points().len() - 1].0);
    let n = ((hi - lo) / CUT_STEP).floor() as usize;
    (0..=n)
        .filter_map(|i| {
            let y = lo + i as f64 * CUT_STEP;
            Some(design.z_at(y)? - worn.z_at(y)?)
        })
        .fold(0.0, f64::max)
}

/// A reprofiling's choice of profile: the design's, or one of its
/// flange-thickness classes ([`crate::profile::flange_class`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassCut {
    /// Index of the class cut, `None` for the design profile.
    pub class: Option<usize>,
    /// The flange thickness Sd of the profile cut [m].
    pub sd: f64,
    /// Its radial cut [m].
    pub cut: f64,
}

/// A profile a reprofiling may cut: its flange thickness, the cut it needs
/// on the worn wheel, and the diameter its cycles take per distance run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Its flange thickness Sd [m].
    pub sd: f64,
    /// The radial cut it needs on the worn wheel [m].
    pub cut: f64,
    /// The wheel diameter one of its cycles takes per metre run [-]: a
    /// cycle run from it to the first limit, and cut back to it; `None`
    /// where not known (its trajectory not run).
    pub rate: Option<f64>,
}

/// Two rates closer than this share are the same rate [-].
const SAME_RATE: f64 = 1e-3;

/// Whether candidate `c`, cut on a wheel of diameter `before` [m], keeps
/// its Sd inside `limits` at the diameter after the cut, at least `margin`
/// [m] above the Sd minimum (to a nanometre) and at most the Sd maximum.
pub fn allowed(c: &Candidate, limits: &Limits, before: f64, margin: f64) -> bool {
    let after = before - 2.0 * c.cut;
    c.sd >= limits.sd_min_at(after) + margin - 1e-9 && c.sd <= limits.sd_max
}

/// The profile a lathe cuts on a worn wheel of diameter `before` [m],
/// economically: of the `design` (always a candidate: today's full cut)
/// and its flange-thickness `classes` that are [`allowed`], the one whose
/// cycles take the least diameter per distance run (rates equal within
/// [`SAME_RATE`]: the thicker flange; a candidate of unknown rate is
/// passed over). Judged by the cut alone the thinnest class allowed always
/// wins, but its cycles are short (its flange starts near the limit) and
/// every cut also takes the tread's wear: on the test fleet's R 300 m
/// wagons (classes e31.5, e31.0, e30.5 above an Sd minimum of 30 mm) the
/// least cut used 114.9 mm of diameter over two years against 109.9 mm
/// with full-profile cuts (docs/models/wear.md).
pub fn economic_cut(
    design: Candidate,
    classes: &[Candidate],
    limits: &Limits,
    before: f64,
    margin: f64,
) -> ClassCut {
    let mut best = (None, design);
    for (i, c) in classes.iter().enumerate() {
        let (Some(rate), Some(best_rate)) = (c.rate, best.1.rate.or(Some(f64::INFINITY))) else {
            continue;
        };
        let better = rate < best_rate * (1.0 - SAME_RATE)
            || (rate <= best_rate * (1.0 + SAME_RATE) && c.sd > best.1.sd);
        if better && allowed(c, limits, before, margin) {
            best = (Some(i), *c);
        }
    }
    ClassCut {
        class: best.0,
        sd: best.1.sd,
        cut: best.1.cut,
    }
}

/// Reprofilings a wheel of new diameter `d_new` [m] still allows when each
/// takes `cut` [m] off the radius: while the diameter after the next one
/// stays at or above the scrap diameter `d_new − allowance`.
pub fn reprofilings_left(cut: f64, allowance: f64) -> u32 {
    if cut <= 0.0 {
        return u32::MAX;
    }
    (allowance / (2.0 * cut) + 1e-9).floor() as u32
}

/// Where along `x` the linear interpolation of `f` crosses zero between
/// `(x0, f0)` (f0 > 0) and `(x1, f1)` (f1 ≤ 0); at `x1` where `f0` is
/// infinite (a margin unknown or unbounded there).
pub fn crossing(x0: f64, f0: f64, x1: f64, f1: f64) -> f64 {
    if f0.is_infinite() {
        return x1;
    }
    if f0 <= 0.0 || f0 == f1 {
        return x0;
    }
    x0 + (x1 - x0) * f0 / (f0 - f1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::ProfileKind;
    use crate::profile::s1002::s1002;

    /// A profile worn by a uniform 1.5 mm radially (and sampled on other
    /// points than the design) takes a 1.5 mm cut, within 0.05 mm; the
    /// design itself none.
    #[test]
    fn cut_of_uniform_wear() {
        let design = s1002();
        let pts: Vec<(f64, f64)> = (0..=1298)
            .map(|i| {
                let y = -0.0699 + i as f64 * 1e-4;
                (y, design.z_at(y).unwrap() - 1.5e-3)
            })
            .collect();
        let worn = Profile::new("uniform", ProfileKind::Wheel, &pts).unwrap();
        let cut = reprofiling_cut(&design, &worn);
        assert!((cut - 1.5e-3).abs() < 0.05e-3, "cut {} mm", cut * 1e3);
        assert!(reprofiling_cut(&design, &design) < 1e-9);
        // 80 mm of diameter allow 26 cuts of 1.5 mm on the radius.
        assert_eq!(reprofilings_left(cut, 0.080), 26);
    }

    /// A flange thinned by 2 mm on its 70° flank needs the design lowered
    /// until its flank clears the worn one: 2 mm · tan 70° ≈ 5.5 mm.
    #[test]
    fn cut_of_a_thin_flange() {
        let design = s1002();
        let worn = crate::profile::measure::thinned_s1002(0.002);
        let cut = reprofiling_cut(&design, &worn);
        let expect = 0.002 * 70f64.to_radians().tan();
        assert!(
            (cut - expect).abs() < 0.3e-3,
            "cut {} mm vs {} mm",
            cut * 1e3,
            expect * 1e3
        );
    }

    /// The S1002's classes e31.5 … e28.5, thickest first.
    fn s1002_classes() -> Vec<(f64, Profile)> {
        [31.5, 30.5, 29.5, 28.5]
            .iter()
            .map(|e| {
                let sd = e * 1e-3;
                (
                    sd,
                    crate::profile::flange_class::flange_class(&s1002(), sd).unwrap(),
                )
            })
            .collect()
    }

    /// A flange worn 2 mm thinner on its flank needs 5.5 mm off the radius
    /// for the design (2 mm · tan 70°), (2 − 1) mm · tan 70° = 2.7 mm for
    /// e31.5, and under 0.5 mm for the class of its own thickness, e30.5,
    /// and the thinner ones.
    #[test]
    fn a_thin_flange_needs_less_cut_for_its_class() {
        let worn = crate::profile::measure::thinned_s1002(0.002);
        let full = reprofiling_cut(&s1002(), &worn);
        let cuts: Vec<f64> = s1002_classes()
            .iter()
            .map(|(_, p)| reprofiling_cut(p, &worn))
            .collect();
        println!("full cut {:.2} mm; class cuts {cuts:?} m", full * 1e3);
        let tan70 = 70f64.to_radians().tan();
        assert!((full - 0.002 * tan70).abs() < 0.3e-3);
        assert!((cuts[0] - 0.001 * tan70).abs() < 0.3e-3, "{cuts:?}");
        assert!(cuts[1..].iter().all(|&c| c < 0.5e-3), "{cuts:?}");
    }

    /// The choice: the least diameter per distance among the allowed
    /// (e30.5 here); with an Sd minimum of 30.2 mm and a 1 mm margin only
    /// e31.5 is allowed, whose rate is worse than the design's: the design;
    /// equal rates keep the thicker flange; an unknown rate is passed over.
    #[test]
    fn the_least_diameter_per_distance_is_cut() {
        let design = Candidate {
            sd: 0.0325,
            cut: 5.35e-3,
            rate: Some(1.0e-6),
        };
        let class = |sd: f64, cut: f64, rate: Option<f64>| Candidate { sd, cut, rate };
        let classes = [
            class(0.0315, 2.7e-3, Some(1.2e-6)),
            class(0.0305, 0.3e-3, Some(0.8e-6)),
            class(0.0295, 0.2e-3, Some(0.9e-6)),
            class(0.0285, 0.1e-3, None),
        ];
        let l = Limits::default();
        let c = economic_cut(design, &classes, &l, 0.92, 0.001);
        assert_eq!((c.class, c.sd, c.cut), (Some(1), 0.0305, 0.3e-3));
        let strict = Limits {
            sd_min: vec![(0.0, 0.0302)],
            ..Limits::default()
        };
        assert!(allowed(&classes[0], &strict, 0.92, 0.001));
        assert!(!allowed(&classes[1], &strict, 0.92, 0.001));
        let c = economic_cut(design, &classes, &strict, 0.92, 0.001);
        assert_eq!((c.class, c.cut), (None, design.cut));
        let same = [class(0.0305, 0.3e-3, Some(1.0e-6))];
        assert_eq!(economic_cut(design, &same, &l, 0.92, 0.001).class, None);
        let unknown = [class(0.0305, 0.3e-3, None)];
        assert_eq!(economic_cut(design, &unknown, &l, 0.92, 0.001).class, None);
        assert_eq!(economic_cut(design, &[], &l, 0.92, 0.001).class, None);
    }

    /// Tread wear alone (a uniform 1.5 mm): every class needs the design's
    /// cut (0.05 mm, the comparison's spacing).
    #[test]
    fn tread_wear_takes_every_class_the_designs_cut() {
        let design = s1002();
        let pts: Vec<(f64, f64)> = design
            .points()
            .iter()
            .map(|&(y, z)| (y, z - 1.5e-3))
            .collect();
        let worn = Profile::new("uniform", ProfileKind::Wheel, &pts).unwrap();
        let full = reprofiling_cut(&design, &worn);
        for (_, p) in s1002_classes() {
            assert!((reprofiling_cut(&p, &worn) - full).abs() < CUT_STEP);
        }
    }

    /// EN 15313 Sd limits by diameter, and an override file naming its field on error.
    #[test]
    fn limits_by_diameter_and_overrides() {
        let l = Limits::default();
        assert_eq!(l.sd_min_at(0.92), 0.022);
        assert_eq!(l.sd_min_at(0.80), 0.025);
        assert_eq!(l.sd_min_at(0.70), 0.0275);
        let o = Limits::from_toml(
            "qr_min_mm = 7\n[[sd_min]]\ndiameter_from_mm = 0\nsd_mm = 31",
            "l.toml",
        )
        .unwrap();
        assert_eq!(o.sd_min_at(0.92), 0.031);
        assert!((o.qr_min - 0.007).abs() < 1e-12 && o.sh_max == l.sh_max);
        let e = Limits::from_toml("sh_max_mm = -3", "l.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("l.toml") && e.contains("sh_max_mm"), "{e}");
        assert!((crossing(0.0, 2.0, 10.0, -2.0) - 5.0).abs() < 1e-12);
    }
}
