//! Scenarios compared: one fleet under several [`Scenario`]s (friction
//! management, speeds, vehicle changes), run as **one** forecast — the
//! scenarios' fleets joined into one, their vehicle types, routes and
//! wheelsets renamed `NAME@SCENARIO`, so that every scenario's
//! trajectories share the lockstep batches — and, per scenario, vehicle
//! type and route, the reprofiling interval, the shop visits per year and
//! the rail life, with their change against the first scenario.

use super::forecast::{EventKind, FleetForecast, ForecastParameters, Progress, forecast};
use super::inputs::Fleet;
use crate::backend::Backend;
use crate::error::{Error, Result};

/// One row of a comparison: a vehicle type on a route under a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioRow {
    /// The scenario's name.
    pub scenario: String,
    /// The vehicle type (the fleet's name).
    pub vehicle_type: String,
    /// The route (the fleet's name).
    pub route: String,
    /// Wheelsets of that type on that route [-].
    pub wheelsets: usize,
    /// Mean distance from a new (or reprofiled) wheel to its first limit,
    /// over the wheelsets' group trajectories [m]; `None` where none reaches one.
    pub interval: Option<f64>,
    /// Reprofilings per year over the horizon, all those wheelsets [1/year].
    pub reprofilings_per_year: f64,
    /// Replacements per year over the horizon [1/year].
    pub replacements_per_year: f64,
    /// Years until the route's first rail section reaches the side-wear
    /// limit under the scenario's traffic; `None` where no rail wears to it.
    pub rail_life: Option<f64>,
    /// That section.
    pub rail_section: Option<String>,
}

/// A comparison: every scenario's rows, the first scenario's first.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Per scenario, vehicle type and route (in the fleet's order).
    pub rows: Vec<ScenarioRow>,
    /// The joined fleet (every scenario's vehicle types, routes, wheelsets and inputs).
    pub fleet: Fleet,
    /// The joined forecast (all scenarios' trajectories).
    pub forecast: FleetForecast,
}

impl Comparison {
    /// The first scenario's row for the same vehicle type and route as `row`.
    pub fn base_of(&self, row: &ScenarioRow) -> Option<&ScenarioRow> {
        let first = &self.rows.first()?.scenario;
        self.rows.iter().find(|r| {
            &r.scenario == first && r.vehicle_type == row.vehicle_type && r.route == row.route
        })
    }
}

/// The relative change of `v` against `base` [%], where both are known and the base is not zero.
pub fn change(v: Option<f64>, base: Option<f64>) -> Option<f64> {
    let (v, b) = (v?, base?);
    (b != 0.0 && v.is_finite() && b.is_finite()).then(|| (v / b - 1.0) * 100.0)
}

/// The scenarios' fleets (name, fleet) joined into one.
pub fn join(fleets: &[(String, Fleet)]) -> Result<Fleet> {
    let (_, first) = fleets
        .first()
        .ok_or_else(|| Error::Simulation("a comparison needs at least one scenario".into()))?;
    let mut out = first.clone();
    out.name = format!("{} under {} scenarios", first.name, fleets.len());
    out.vehicle_types.clear();
    out.routes.clear();
    out.wheelsets.clear();
    out.inputs.clear();
    for (k, (s, f)) in fleets.iter().enumerate() {
        if fleets[..k].iter().any(|(o, _)| o == s) {
            return Err(Error::Simulation(format!("scenario `{s}` given twice")));
        }
        if f.start_date != first.start_date
            || f.horizon_years != first.horizon_years
            || f.limits != first.limits
            || f.law != first.law
            || f.wheelsets.len() != first.wheelsets.len()
        {
            return Err(Error::Simulation(format!(
                "scenario `{s}`: not the same fleet (start, horizon, limits, wear law and wheelsets must be the first scenario's)"
            )));
        }
        let (t0, r0) = (out.vehicle_types.len(), out.routes.len());
        for t in &f.vehicle_types {
            let mut t = t.clone();
            t.name = format!("{}@{s}", t.name);
            out.vehicle_types.push(t);
        }
        for r in &f.routes {
            let mut r = r.clone();
            r.name = format!("{}@{s}", r.name);
            out.routes.push(r);
        }
        for w in &f.wheelsets {
            let mut w = w.clone();
            w.id = format!("{}@{s}", w.id);
            w.vehicle_id = format!("{}@{s}", w.vehicle_id);
            w.vehicle_type += t0;
            w.route += r0;
            out.wheelsets.push(w);
        }
        for i in &f.inputs {
            if !out.inputs.contains(i) {
                out.inputs.push(i.clone());
            }
        }
    }
    Ok(out)
}

/// Runs `fleets` (scenario name, the fleet under it; the first is the
/// base) as one forecast on `backend` and compares them.
pub fn compare(
    fleets: &[(String, Fleet)],
    params: &ForecastParameters,
    backend: &dyn Backend,
    on_progress: impl FnMut(&Progress),
) -> Result<Comparison> {
    let joined = join(fleets)?;
    let f = forecast(&joined, params, backend, on_progress)?;
    let mut rows = Vec::new();
    let (mut t0, mut r0) = (0, 0);
    for (s, fleet) in fleets {
        for (t, vt) in fleet.vehicle_types.iter().enumerate() {
            for (r, route) in fleet.routes.iter().enumerate() {
                let on: Vec<&super::forecast::WheelsetForecast> = f
                    .wheelsets
                    .iter()
                    .filter(|w| {
                        let ws = &joined.wheelsets[w.wheelset];
                        ws.vehicle_type == t0 + t && ws.route == r0 + r
                    })
                    .collect();
                if on.is_empty() {
                    continue;
                }
                let intervals: Vec<f64> = on
                    .iter()
                    .filter_map(|w| f.trajectories[w.group_trajectory].forecast.as_ref())
                    .map(|c| c.distance)
                    .collect();
                let per_year = |kind: EventKind| {
                    on.iter()
                        .flat_map(|w| &w.events)
                        .filter(|e| e.kind == kind)
                        .count() as f64
                        / fleet.horizon_years
                };
                let rail = f
                    .rails
                    .iter()
                    .filter(|x| x.route == r0 + r && x.wear.years_to_limit.is_finite())
                    .min_by(|a, b| a.wear.years_to_limit.total_cmp(&b.wear.years_to_limit));
                rows.push(ScenarioRow {
                    scenario: s.clone(),
                    vehicle_type: vt.name.clone(),
                    route: route.name.clone(),
                    wheelsets: on.len(),
                    interval: (!intervals.is_empty())
                        .then(|| intervals.iter().sum::<f64>() / intervals.len() as f64),
                    reprofilings_per_year: per_year(EventKind::Reprofile),
                    replacements_per_year: per_year(EventKind::Replace),
                    rail_life: rail.map(|x| x.wear.years_to_limit),
                    rail_section: rail.map(|x| x.wear.section.clone()),
                });
            }
        }
        t0 += fleet.vehicle_types.len();
        r0 += fleet.routes.len();
    }
    Ok(Comparison {
        rows,
        fleet: joined,
        forecast: f,
    })
}
