//! A fleet's calibration to its measurement history: every trajectory
//! group's factor, every measured wheelset's own about it, and the
//! hold-out check (each wheelset's last inspection predicted from its
//! earlier ones, calibrated and not), on the group trajectories of a
//! forecast of the fleet.
//!
//! Every inspection stands on its wheelset's group trajectory at its
//! distance since reprofiling: a reprofiling restores the design profile,
//! which is where the group trajectories start (a wheelset forecast from
//! a measured profile has its own trajectory now, but its history's
//! cycles began at the design profile as well).

use super::fit::{
    FactorFit, FrictionFit, FrictionSurrogate, GaugeCurves, GaugeNoise, GroupFit, Observation,
    fit_flange_mu_factor, fit_group, fit_wheelset_factor, predicted,
};
use crate::error::{Error, Result};
use crate::fleet::draws::normal;
use crate::fleet::forecast::{FleetForecast, Start};
use crate::fleet::inputs::{
    CALIBRATION_FORMAT, CalibrationFile, Fleet, GroupEntry, MeasurementHistory, NoiseEntry,
    WheelsetEntry, Z_80,
};

/// A trajectory group's calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupCalibration {
    /// Index of its trajectory in the forecast.
    pub trajectory: usize,
    /// The trajectory's id.
    pub id: String,
    /// Its factor, fitted to every inspection of its wheelsets.
    pub fit: FactorFit,
    /// The spread τ of its wheelsets' own factors about it, on the log scale [-].
    pub spread: f64,
    /// Its wheelsets with inspections.
    pub wheelsets: usize,
    /// Inspections beyond the trajectory's last step at the fitted factor
    /// (read along that step: the trajectory stopped before them).
    pub beyond: usize,
    /// Its factor on its route's flange friction, where the forecast ran
    /// the group at several ([`FrictionSurrogate`]); its factor k and the
    /// wheelsets' are then fitted on the surrogate at this factor.
    pub flange_mu: Option<FrictionFit>,
    /// The gauge curves its fits stand on: its trajectory's, or its
    /// surrogate's at its fitted flange friction.
    pub curves: GaugeCurves,
}

/// A wheelset's calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelsetCalibration {
    /// Index of the wheelset in the fleet.
    pub wheelset: usize,
    /// Index of its group in [`Calibration::groups`].
    pub group: usize,
    /// Its factor fitted to its own inspections alone.
    pub own: FactorFit,
    /// Its factor's posterior about its group's (what the forecast uses).
    pub fit: FactorFit,
}

/// One held-out inspection: a wheelset's last, predicted from its earlier ones.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldOut {
    /// Index of the inspection in the history.
    pub inspection: usize,
    /// Index of its group in [`Calibration::groups`].
    pub group: usize,
    /// The wheelset's factor from its earlier inspections and the others' [-].
    pub factor: f64,
    /// Sd, Sh, qR predicted at that factor [m].
    pub calibrated: [f64; 3],
    /// Sd, Sh, qR predicted at the law's own rates (factor 1) [m].
    pub uncalibrated: [f64; 3],
    /// The P10–P90 band of each gauge's prediction [m]: the factor drawn
    /// from its posterior, the gauge's noise added.
    pub band: [(f64, f64); 3],
}

/// A fleet's calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The gauges' noise assumed.
    pub noise: GaugeNoise,
    /// Every group with inspections, in the forecast's order.
    pub groups: Vec<GroupCalibration>,
    /// Every wheelset with inspections, in the fleet's order.
    pub wheelsets: Vec<WheelsetCalibration>,
    /// Every wheelset's last inspection, where it has earlier ones.
    pub held_out: Vec<HeldOut>,
}

/// The calibration of `fleet` to `history` on the group trajectories of
/// `forecast` (an unsharded forecast of `fleet`), under gauge noise `noise`.
pub fn calibrate(
    fleet: &Fleet,
    history: &MeasurementHistory,
    forecast: &FleetForecast,
    noise: &GaugeNoise,
) -> Result<Calibration> {
    // Each wheelset's inspections, the group trajectory it stands on, and
    // the group's flange-friction surrogate where the forecast ran one.
    let by_wheelset = observations(fleet, history);
    let group_of = group_trajectories(fleet, forecast)?;
    let surrogates = surrogates(fleet, forecast)?;
    let fits = Fits {
        forecast,
        by_wheelset: &by_wheelset,
        group_of: &group_of,
        surrogates: &surrogates,
        noise,
    };
    // Every group with inspections, fitted to all of them.
    let (groups, wheelsets) = fits.all(None)?;
    // The hold-out: the same fits without each wheelset's last inspection.
    let held_out = fits.hold_out(&groups)?;
    Ok(Calibration {
        noise: *noise,
        groups,
        wheelsets,
        held_out,
    })
}

/// Each wheelset's inspections (index into the history, observation) in date order.
fn observations(fleet: &Fleet, history: &MeasurementHistory) -> Vec<Vec<(usize, Observation)>> {
    let mut out = vec![Vec::new(); fleet.wheelsets.len()];
    for (i, insp) in history.inspections.iter().enumerate() {
        out[insp.wheelset].push((
            i,
            Observation {
                distance: insp.since_reprofiling,
                gauges: [insp.sd, insp.sh, insp.qr],
            },
        ));
    }
    for list in &mut out {
        list.sort_by_key(|(i, _)| (history.inspections[*i].date, *i));
    }
    out
}

/// Each wheelset's group trajectory (index into the forecast's).
fn group_trajectories(fleet: &Fleet, forecast: &FleetForecast) -> Result<Vec<usize>> {
    let mut out = vec![None; fleet.wheelsets.len()];
    for w in &forecast.wheelsets {
        out[w.wheelset] = Some(w.group_trajectory);
    }
    out.into_iter()
        .enumerate()
        .map(|(w, g)| {
            g.ok_or_else(|| {
                Error::Simulation(format!(
                    "wheelset `{}` has no group trajectory in the forecast (a calibration needs an unsharded forecast)",
                    fleet.wheelsets[w].id
                ))
            })
        })
        .collect()
}

/// Per forecast trajectory, the flange-friction surrogate of a group the
/// forecast ran at other factors on its route's flange friction
/// ([`Start::Shape`]): its own trajectory (at the factor the fleet's
/// calibration gave it, else 1) and those.
fn surrogates(fleet: &Fleet, forecast: &FleetForecast) -> Result<Vec<Option<FrictionSurrogate>>> {
    let mut points: Vec<Vec<(f64, GaugeCurves)>> = vec![Vec::new(); forecast.trajectories.len()];
    for t in &forecast.trajectories {
        if let Start::Shape { group, factor } = t.start {
            points[group].push((factor, GaugeCurves::of(&t.steps)));
        }
    }
    points
        .into_iter()
        .enumerate()
        .map(|(g, mut p)| {
            if p.is_empty() {
                return Ok(None);
            }
            let id = &forecast.trajectories[g].id;
            let own = fleet.flange_mu_factors.get(id).copied().unwrap_or(1.0);
            if !p.iter().any(|q| q.0 == own) {
                p.push((own, GaugeCurves::of(&forecast.trajectories[g].steps)));
            }
            FrictionSurrogate::new(p).map(Some)
        })
        .collect()
}

/// The observations a fit takes: each wheelset's, less its last where
/// `held_out` is set and it has earlier ones.
fn kept(list: &[(usize, Observation)], held_out: bool) -> &[(usize, Observation)] {
    match held_out && list.len() >= 2 {
        true => &list[..list.len() - 1],
        false => list,
    }
}

/// What the fits stand on: the forecast's trajectories, each wheelset's
/// inspections (index into the history, observation; date order) and
/// group trajectory, the groups' flange-friction surrogates, the noise.
struct Fits<'a> {
    forecast: &'a FleetForecast,
    by_wheelset: &'a [Vec<(usize, Observation)>],
    group_of: &'a [usize],
    surrogates: &'a [Option<FrictionSurrogate>],
    noise: &'a GaugeNoise,
}

impl Fits<'_> {
    /// The groups' and wheelsets' fits on the observations (their last
    /// ones held out where `held_out` names the groups of the full fit,
    /// whose order the held-out fit keeps).
    fn all(
        &self,
        held_out: Option<&[GroupCalibration]>,
    ) -> Result<(Vec<GroupCalibration>, Vec<WheelsetCalibration>)> {
        let Self {
            forecast,
            by_wheelset,
            group_of,
            surrogates,
            noise,
        } = *self;
        let holding = held_out.is_some();
        let trajectories: Vec<usize> = match held_out {
            Some(full) => full.iter().map(|g| g.trajectory).collect(),
            None => {
                let mut t: Vec<usize> = (0..by_wheelset.len())
                    .filter(|&w| !by_wheelset[w].is_empty())
                    .map(|w| group_of[w])
                    .collect();
                t.sort_unstable();
                t.dedup();
                t
            }
        };
        let mut groups = Vec::new();
        let mut wheelsets = Vec::new();
        for (gi, &t) in trajectories.iter().enumerate() {
            let members: Vec<usize> = (0..by_wheelset.len())
                .filter(|&w| group_of[w] == t && !kept(&by_wheelset[w], holding).is_empty())
                .collect();
            let lists: Vec<Vec<Observation>> = members
                .iter()
                .map(|&w| only(kept(&by_wheelset[w], holding)))
                .collect();
            // The group's flange friction first, where it has a surrogate; its
            // wear-rate factors on the curves there.
            let flange_mu = match &surrogates[t] {
                Some(s) => Some(fit_flange_mu_factor(s, &lists, noise)?),
                None => None,
            };
            let curves = match (&surrogates[t], &flange_mu) {
                (Some(s), Some(f)) => s.at(f.factor).0,
                _ => GaugeCurves::of(&forecast.trajectories[t].steps),
            };
            let GroupFit { fit, spread, own } = fit_group(&curves, &lists, noise)?;
            for ((&w, own), obs) in members.iter().zip(own).zip(&lists) {
                let posterior = match spread > 0.0 {
                    true => fit_wheelset_factor(&curves, obs, noise, fit.k, spread)?,
                    // No spread beyond the fits' own: every wheelset is its group.
                    false => fit,
                };
                wheelsets.push(WheelsetCalibration {
                    wheelset: w,
                    group: gi,
                    own,
                    fit: posterior,
                });
            }
            let end = curves.end();
            groups.push(GroupCalibration {
                trajectory: t,
                id: forecast.trajectories[t].id.clone(),
                beyond: lists
                    .iter()
                    .flatten()
                    .filter(|o| fit.k * o.distance > end)
                    .count(),
                fit,
                spread,
                wheelsets: members.len(),
                flange_mu,
                curves,
            });
        }
        wheelsets.sort_by_key(|w| w.wheelset);
        Ok((groups, wheelsets))
    }

    /// Each wheelset's last inspection predicted from the fits without it
    /// (the groups refitted without every wheelset's last, their flange
    /// friction too, its own factor from its earlier ones), at that factor
    /// and uncalibrated: at factor 1 on the group's trajectory.
    fn hold_out(&self, full: &[GroupCalibration]) -> Result<Vec<HeldOut>> {
        let (groups, wheelsets) = self.all(Some(full))?;
        // Each group's own trajectory's curves, once: the uncalibrated prediction.
        let uncalibrated: Vec<GaugeCurves> = full
            .iter()
            .map(|g| GaugeCurves::of(&self.forecast.trajectories[g.trajectory].steps))
            .collect();
        let mut out = Vec::new();
        for w in wheelsets {
            let list = &self.by_wheelset[w.wheelset];
            if list.len() < 2 {
                continue;
            }
            let (inspection, o) = list[list.len() - 1];
            let curves = &groups[w.group].curves;
            out.push(HeldOut {
                inspection,
                group: w.group,
                factor: w.fit.k,
                calibrated: predicted(curves, w.fit.k, o.distance),
                uncalibrated: predicted(&uncalibrated[w.group], 1.0, o.distance),
                band: predictive_band(curves, &w.fit, self.noise, o.distance, inspection),
            });
        }
        Ok(out)
    }
}

fn only(list: &[(usize, Observation)]) -> Vec<Observation> {
    list.iter().map(|(_, o)| *o).collect()
}

/// Draws of a held-out inspection's predictive band.
const BAND_DRAWS: u64 = 400;

/// The seed of the hold-out's bands.
const BAND_SEED: u64 = 24;

/// The P10–P90 of each gauge [m] of the measured wheel of `curves` at distance
/// `x`: the factor drawn log-normal about `fit`'s (its spread from its
/// 80 % interval), the gauge's noise added; the draws seeded by `id`.
fn predictive_band(
    curves: &GaugeCurves,
    fit: &FactorFit,
    noise: &GaugeNoise,
    x: f64,
    id: usize,
) -> [(f64, f64); 3] {
    let ln_sd = (fit.interval.1 / fit.interval.0).ln() / (2.0 * Z_80);
    let sigma = [noise.sd, noise.sh, noise.qr];
    let mut draws: [Vec<f64>; 3] = Default::default();
    for j in 0..BAND_DRAWS {
        let k = fit.k * (ln_sd * normal(BAND_SEED, 10, id as u64, j)).exp();
        let p = predicted(curves, k, x);
        for (g, d) in draws.iter_mut().enumerate() {
            d.push(p[g] + sigma[g] * normal(BAND_SEED, 11 + g as u64, id as u64, j));
        }
    }
    draws.map(|mut d| {
        d.sort_by(f64::total_cmp);
        let at = |q: f64| d[(q * (d.len() - 1) as f64).round() as usize];
        (at(0.1), at(0.9))
    })
}

impl Calibration {
    /// The held-out gauges inside their P10–P90 band, and how many there
    /// are (`None` without held-out inspections).
    pub fn hold_out_coverage(&self, history: &MeasurementHistory) -> Option<(usize, usize)> {
        if self.held_out.is_empty() {
            return None;
        }
        let inside = self
            .held_out
            .iter()
            .map(|h| {
                let i = &history.inspections[h.inspection];
                let m = [i.sd, i.sh, i.qr];
                (0..3)
                    .filter(|&g| h.band[g].0 <= m[g] && m[g] <= h.band[g].1)
                    .count()
            })
            .sum();
        Some((inside, 3 * self.held_out.len()))
    }

    /// The held-out inspections' root-mean-square error of Sd, Sh, qR
    /// [m], calibrated and at factor 1 (`None` without held-out ones).
    pub fn hold_out_rmse(&self, history: &MeasurementHistory) -> Option<([f64; 3], [f64; 3])> {
        if self.held_out.is_empty() {
            return None;
        }
        let n = self.held_out.len() as f64;
        let rmse = |pick: fn(&HeldOut) -> [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|g| {
                let s: f64 = self
                    .held_out
                    .iter()
                    .map(|h| {
                        let i = &history.inspections[h.inspection];
                        ([i.sd, i.sh, i.qr][g] - pick(h)[g]).powi(2)
                    })
                    .sum();
                (s / n).sqrt()
            })
        };
        Some((rmse(|h| h.calibrated), rmse(|h| h.uncalibrated)))
    }

    /// The calibration file of this calibration of `fleet` to the history `history`.
    pub fn file(&self, fleet: &Fleet, history: &MeasurementHistory) -> CalibrationFile {
        CalibrationFile {
            format: CALIBRATION_FORMAT.into(),
            fleet: fleet.name.clone(),
            measurements: history.file.clone(),
            noise: NoiseEntry {
                sd_mm: self.noise.sd * 1e3,
                sh_mm: self.noise.sh * 1e3,
                qr_mm: self.noise.qr * 1e3,
            },
            groups: self
                .groups
                .iter()
                .map(|g| GroupEntry {
                    trajectory: g.id.clone(),
                    factor: g.fit.k,
                    factor_p10: g.fit.interval.0,
                    factor_p90: g.fit.interval.1,
                    spread: g.spread,
                    inspections: g.fit.count,
                    wheelsets: g.wheelsets,
                    flange_mu_factor: g.flange_mu.as_ref().map(|f| f.factor),
                    flange_mu_factor_p10: g.flange_mu.as_ref().map(|f| f.interval.0),
                    flange_mu_factor_p90: g.flange_mu.as_ref().map(|f| f.interval.1),
                })
                .collect(),
            wheelsets: self
                .wheelsets
                .iter()
                .map(|w| WheelsetEntry {
                    id: fleet.wheelsets[w.wheelset].id.clone(),
                    factor: w.fit.k,
                    factor_p10: w.fit.interval.0,
                    factor_p90: w.fit.interval.1,
                    inspections: w.own.count,
                })
                .collect(),
        }
    }
}
