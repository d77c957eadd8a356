//! The fleet forecast: every wheelset of a [`Fleet`], when it must go to
//! the wheel lathe and why, the maintenance plan over the horizon, and the
//! rail wear of every curve under the fleet's traffic.
//!
//! - **Trajectories, shared where the physics is shared.** Wheelsets of one
//!   vehicle type and axle position on one route share one wear trajectory
//!   from the design profile (vehicles run their routes both ways, so axle
//!   position p shares with its mirror n + 1 − p); each wheelset sits on it
//!   at its distance since reprofiling. A wheelset with a measured profile
//!   gets its own trajectory from that profile (both wheels), then joins
//!   its group's trajectory after its reprofiling. A wheelset with measured
//!   Sd, Sh, qR only sits at the nearest point of its group's trajectory:
//!   the point of the trajectory's piecewise-linear path in (Sd, Sh, qR),
//!   millimetre for millimetre, closest to the measurement, on the wheel
//!   closer to it.
//! - **Lockstep.** All trajectories advance together, one backend batch per
//!   wear step holding every unfinished trajectory's passes
//!   ([`wear_loop::advance`]); each keeps its own step and stops at its
//!   own limit (the loosest Sd minimum any of its wheelsets meets), or once
//!   every wheelset on it is covered to the horizon.
//! - **Projection** per wheelset: the limit crossed first from its position
//!   (EN 15313's Sd minimum at its own diameter), the date from its annual
//!   distance, the cut and the diameter after it; then again on its
//!   group's trajectory from the design profile, cycle after cycle, until
//!   the horizon; a cut that would take the wheel below the scrap diameter
//!   is a replacement (a new wheelset, the design diameter). The diameter
//!   follows the trajectory's tread wear and the cuts. Each cycle's wear is
//!   that of the trajectory's nominal diameter (the small effect of the
//!   diameter on wear is not modelled).
//! - **Rails.** For every section of every route: the wear per MGT of the
//!   fleet's traffic there, each trajectory's mean over its run weighted by
//!   its vehicle type's share of the fleet's gross tonne-km on the route,
//!   and the MGT and date to the rail side-wear limit at the route's
//!   annual tonnage. Wheelsets on their own measured trajectories are left
//!   out of the rails (their group's trajectory stands for them).

use super::checkpoint::{Checkpoint, StateDir};
use super::inputs::{Fleet, Measured};
use super::limits::Limit;
use super::shard::{Shard, assign};
use super::wear_loop::{
    Forecast, LoopParameters, RailWear, StepRecord, Trajectory, WearLoop, advance, first_crossing,
};
use crate::backend::Backend;
use crate::contact::geometry::Track;
use crate::error::{Error, Result};
use crate::profile::rail::RailHead;
use crate::wear::distribute::ProfileWear;
use chrono::NaiveDate;

/// Spacing of the exported profile points [m] (every other node of the 0.25 mm wear grid).
pub const PROFILE_EXPORT_STEP: f64 = 0.5e-3;
/// Most events projected for one wheelset (a guard; the horizon ends it long before).
const MAX_EVENTS: usize = 1000;
/// How far beyond the horizon the projection looks for the scrap date [years].
const SCRAP_SEARCH_YEARS: f64 = 100.0;
/// Days per year for dates.
const DAYS_PER_YEAR: f64 = 365.25;

/// How the forecast runs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ForecastParameters {
    /// The wear loop of every trajectory (its law, limits, flange friction
    /// and axle position are set by the fleet).
    pub loop_params: LoopParameters,
    /// Run only this shard's trajectories and wheelsets ([`super::shard`]);
    /// the rails are then left as [`FleetForecast::rail_shares`] for the merge.
    pub shard: Option<Shard>,
    /// Checkpoint every trajectory after each wear step ([`super::checkpoint`]),
    /// and continue a killed run's checkpoints.
    pub checkpoint: Option<Checkpoint>,
}

/// Where a trajectory starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// The design profile.
    Design,
    /// A wheelset's measured profiles.
    Measured {
        /// Index of the wheelset in the fleet.
        wheelset: usize,
        /// The profile file (or `LEFT + RIGHT` where the wheels have one each).
        file: String,
    },
}

/// A wheelset's two profiles (left, right) as points (y, z) [m].
pub type ProfilePair = [Vec<(f64, f64)>; 2];

/// One wear trajectory of the forecast.
#[derive(Debug, Clone)]
pub struct TrajectoryOutcome {
    /// Its id: `TYPE/ROUTE/axleP` (P the lower of the mirrored positions),
    /// with `/WHEELSET` for a measured start.
    pub id: String,
    /// Index of its vehicle type in the fleet.
    pub vehicle_type: usize,
    /// Index of its route in the fleet.
    pub route: usize,
    /// Its axle position (the lower of the mirrored pair) [-].
    pub axle_position: usize,
    /// Where it starts.
    pub start: Start,
    /// Every step, the start first.
    pub steps: Vec<StepRecord>,
    /// Each step's profiles (left, right), points (y, z) [m] every [`PROFILE_EXPORT_STEP`].
    pub profiles: Vec<ProfilePair>,
    /// The first limit crossed (at the trajectory's own diameter).
    pub forecast: Option<Forecast>,
    /// Passes run.
    pub passes: usize,
    /// Derailment notes of passes (they still count).
    pub warnings: Vec<String>,
    /// What stopped it before a limit or its distance, if something did
    /// (a derailed or diverged pass, wheels out of contact): its steps
    /// stand, and its wheelsets have no event beyond them.
    pub stopped: Option<String>,
}

impl TrajectoryOutcome {
    /// The trajectory's wheel diameter (the smaller wheel) at distance `x` [m].
    pub fn diameter_at(&self, x: f64) -> f64 {
        let d = |r: &StepRecord| r.wheels[0].diameter.min(r.wheels[1].diameter);
        interpolate(&self.steps, x, d)
    }

    /// The distance it ran [m].
    pub fn distance(&self) -> f64 {
        self.steps.last().map_or(0.0, |s| s.distance)
    }
}

fn interpolate(steps: &[StepRecord], x: f64, f: impl Fn(&StepRecord) -> f64) -> f64 {
    let k = steps.partition_point(|s| s.distance <= x);
    if k == 0 {
        return f(&steps[0]);
    }
    if k == steps.len() {
        return f(&steps[k - 1]);
    }
    let (a, b) = (&steps[k - 1], &steps[k]);
    let t = (x - a.distance) / (b.distance - a.distance);
    f(a) + t * (f(b) - f(a))
}

/// What happens to a wheelset at an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// Reprofiled on the wheel lathe.
    Reprofile,
    /// Replaced: the cut would take it below the scrap diameter.
    Replace,
}

impl EventKind {
    /// How the plan names it.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Reprofile => "reprofile",
            EventKind::Replace => "replace",
        }
    }
}

/// One maintenance event of a wheelset.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// The date.
    pub date: NaiveDate,
    /// Years from the start of the forecast.
    pub years: f64,
    /// Distance from the start of the forecast [m].
    pub distance_from_start: f64,
    /// Distance since the last reprofiling (or since new) when it falls due [m].
    pub distance_in_cycle: f64,
    /// Reprofile or replace.
    pub kind: EventKind,
    /// The limit that triggers it.
    pub limit: Limit,
    /// The limit in words at the wheel's diameter then ("Sd < 22.0 mm").
    pub criterion: String,
    /// The wheel that reaches it (0 left, 1 right).
    pub side: usize,
    /// Radial cut that restores the design profile [m] (what a reprofiling takes).
    pub cut: f64,
    /// Wheel diameter when it falls due [m].
    pub diameter_before: f64,
    /// Wheel diameter after it [m] (a replacement: the new wheel's).
    pub diameter_after: f64,
    /// EN 15313's Sd minimum at the diameter before [m].
    pub sd_limit: f64,
}

/// The forecast of one wheelset.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelsetForecast {
    /// Index of the wheelset in the fleet.
    pub wheelset: usize,
    /// Index of the trajectory it is on now.
    pub trajectory: usize,
    /// Its group's trajectory (after a reprofiling).
    pub group_trajectory: usize,
    /// Its position on its trajectory now [m].
    pub position: f64,
    /// Events within the horizon, in order.
    pub events: Vec<Event>,
    /// The next reprofiling or replacement, within the horizon or beyond
    /// it where the trajectory reaches it.
    pub next: Option<Event>,
    /// Reprofilings the diameter allows after the next event at its cut depth.
    pub reprofilings_left: Option<u32>,
    /// When it is scrapped (replaced), where the projection reaches it.
    pub scrap_date: Option<NaiveDate>,
    /// Its position is already beyond a limit: due now.
    pub overdue: bool,
}

/// Rail wear of one route section under the fleet's traffic.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteRail {
    /// Index of the route in the fleet.
    pub route: usize,
    /// The section's wear (per MGT of the fleet's traffic mix).
    pub wear: RailWear,
    /// The date the side-wear limit is reached, at the route's tonnage.
    pub limit_date: Option<NaiveDate>,
    /// Left and right rail: the worn area per MGT of the fleet's traffic
    /// on each rail's wear grid [m² per MGT] (the worn rail's shape).
    pub worn: [ProfileWear; 2],
}

/// One group trajectory's share of a route section's rail wear under the
/// fleet's traffic: summed over a route's group trajectories in the
/// fleet's order, the shares give the section's rail wear.
#[derive(Debug, Clone, PartialEq)]
pub struct RailShare {
    /// The group trajectory's id.
    pub trajectory_id: String,
    /// Index of the route in the fleet.
    pub route: usize,
    /// Index of the section in the route.
    pub section: usize,
    /// Left and right rail: worn area per MGT of the fleet's traffic on
    /// the rail's wear grid [m² per MGT], weighted by the trajectory's share of the traffic.
    pub wear: [ProfileWear; 2],
}

/// The outcome of a forecast.
#[derive(Debug, Clone)]
pub struct FleetForecast {
    /// The trajectories (a shard's only, under [`ForecastParameters::shard`]).
    pub trajectories: Vec<TrajectoryOutcome>,
    /// One per wheelset of the fleet, in its order (a shard's only).
    pub wheelsets: Vec<WheelsetForecast>,
    /// Every section of every route (none for a shard: its
    /// [`rail_shares`](Self::rail_shares) go to the merge).
    pub rails: Vec<RouteRail>,
    /// The group trajectories' shares of the rails' wear, route by route in the fleet's order.
    pub rail_shares: Vec<RailShare>,
    /// Lockstep steps taken (backend batches).
    pub lockstep_steps: usize,
    /// Trajectories and wear steps taken from checkpoints (a resumed run).
    pub restored: (usize, usize),
    /// Passes run, all trajectories.
    pub passes: usize,
}

/// How far the lockstep run is, after each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Lockstep steps taken.
    pub step: usize,
    /// Trajectories still running.
    pub running: usize,
    /// Trajectories in all.
    pub trajectories: usize,
    /// Passes run so far.
    pub passes: usize,
    /// Passes in the last batch.
    pub batch_passes: usize,
    /// Estimated share of the work done, 0…1: per trajectory the larger of
    /// its share of its stopping distance and of the margin it has used
    /// towards its nearest limit.
    pub done: f64,
}

/// The plan of trajectories for a fleet: the groups, then the measured starts.
struct Plan {
    id: String,
    vehicle_type: usize,
    route: usize,
    axle_position: usize,
    start: Start,
}

fn mirror(p: usize, n: usize) -> usize {
    p.min(n + 1 - p)
}

fn group_id(fleet: &Fleet, t: usize, r: usize, p: usize) -> String {
    format!(
        "{}/{}/axle{p}",
        fleet.vehicle_types[t].name, fleet.routes[r].name
    )
}

/// The track every trajectory runs on: 60E1 (UIC60) rails inclined 1:40 at 1435 mm.
pub fn standard_track() -> Result<Track> {
    Ok(Track::symmetric(
        RailHead::Uic60.inclined(Some(40.0))?,
        1.435,
    ))
}

/// The trajectories of a fleet and who rides on them.
struct Layout {
    /// The groups' trajectories first, then one per measured profile.
    plans: Vec<Plan>,
    /// How many of `plans` are groups.
    groups: usize,
    /// Each wheelset's group trajectory.
    group_of: Vec<usize>,
    /// Each wheelset's own trajectory, where it is measured as a profile.
    own_of: Vec<Option<usize>>,
}

impl Layout {
    /// One trajectory per (type, route, mirrored axle position) with
    /// wheelsets, in the order of the wheelsets' first appearance, then one
    /// per measured profile in the wheelsets' order.
    fn of(fleet: &Fleet) -> Self {
        let mut plans: Vec<Plan> = Vec::new();
        let mut group_of = vec![0usize; fleet.wheelsets.len()];
        for (w, ws) in fleet.wheelsets.iter().enumerate() {
            let n = fleet.vehicle_types[ws.vehicle_type].vehicle.wheelsets.len();
            let p = mirror(ws.axle_position, n);
            let id = group_id(fleet, ws.vehicle_type, ws.route, p);
            group_of[w] = match plans.iter().position(|q| q.id == id) {
                Some(k) => k,
                None => {
                    plans.push(Plan {
                        id,
                        vehicle_type: ws.vehicle_type,
                        route: ws.route,
                        axle_position: p,
                        start: Start::Design,
                    });
                    plans.len() - 1
                }
            };
        }
        let groups = plans.len();
        let mut own_of = vec![None; fleet.wheelsets.len()];
        for (w, ws) in fleet.wheelsets.iter().enumerate() {
            if let Measured::Profile { files, .. } = &ws.measured {
                let g = &plans[group_of[w]];
                own_of[w] = Some(plans.len());
                plans.push(Plan {
                    id: format!("{}/{}", g.id, ws.id),
                    vehicle_type: g.vehicle_type,
                    route: g.route,
                    axle_position: g.axle_position,
                    start: Start::Measured {
                        wheelset: w,
                        file: if files[0] == files[1] {
                            files[0].clone()
                        } else {
                            format!("{} + {}", files[0], files[1])
                        },
                    },
                });
            }
        }
        Self {
            plans,
            groups,
            group_of,
            own_of,
        }
    }

    /// The sharding unit of trajectory `k`: its group's.
    fn unit(&self, k: usize) -> usize {
        match &self.plans[k].start {
            Start::Measured { wheelset, .. } => self.group_of[*wheelset],
            Start::Design => k,
        }
    }

    /// Each trajectory's loop (the fleet's law, limits and flange friction).
    fn loops(&self, fleet: &Fleet, params: &ForecastParameters) -> Result<Vec<WearLoop>> {
        let track = standard_track()?;
        self.plans
            .iter()
            .map(|p| {
                let lp = LoopParameters {
                    law: fleet.law,
                    limits: fleet.limits.clone(),
                    flange_mu: fleet.routes[p.route].scenario.flange_mu,
                    axle_position: Some(p.axle_position),
                    until_limit: true,
                    ..params.loop_params.clone()
                };
                WearLoop::new(
                    &fleet.vehicle_types[p.vehicle_type].vehicle,
                    &fleet.routes[p.route].route,
                    track.clone(),
                    lp,
                )
            })
            .collect()
    }

    /// Whether trajectory `k` is the shard's: its unit's expected cost (the
    /// passes of one wear step of each of its trajectories) balanced over the shards.
    fn selected(&self, loops: &[WearLoop], shard: Option<Shard>) -> Vec<bool> {
        let Some(shard) = shard else {
            return vec![true; self.plans.len()];
        };
        let mut cost = vec![0.0; self.groups];
        for (k, wl) in loops.iter().enumerate() {
            cost[self.unit(k)] += (wl.route().sections.len() * wl.route().loads.len()) as f64;
        }
        let to = assign(&cost, shard.count);
        (0..self.plans.len())
            .map(|k| to[self.unit(k)] == shard.index - 1)
            .collect()
    }
}

/// Runs the forecast of `fleet` on `backend`; `on_progress` sees every lockstep step.
pub fn forecast(
    fleet: &Fleet,
    params: &ForecastParameters,
    backend: &dyn Backend,
    mut on_progress: impl FnMut(&Progress),
) -> Result<FleetForecast> {
    let horizon = fleet.horizon_years;
    let layout = Layout::of(fleet);
    let Layout {
        plans,
        groups,
        group_of,
        own_of,
    } = &layout;
    let groups = *groups;
    let loops = layout.loops(fleet, params)?;
    let selected = layout.selected(&loops, params.shard);
    // The trajectories this run advances, by index into `plans`.
    let run: Vec<usize> = (0..plans.len()).filter(|&k| selected[k]).collect();
    let mut trajectories: Vec<Trajectory> = Vec::with_capacity(run.len());
    for &k in &run {
        let (plan, wl) = (&plans[k], &loops[k]);
        let mut t = match &plan.start {
            Start::Design => wl.trajectory()?,
            Start::Measured { wheelset, .. } => match &fleet.wheelsets[*wheelset].measured {
                Measured::Profile { profiles, .. } => wl.trajectory_from((**profiles).clone())?,
                _ => unreachable!("a measured start has a profile"),
            },
        };
        // Who rides on it, and how far each needs it.
        let riders: Vec<usize> = (0..fleet.wheelsets.len())
            .filter(|&w| {
                if k < groups {
                    group_of[w] == k
                } else {
                    own_of[w] == Some(k)
                }
            })
            .collect();
        let mut reach: f64 = 0.0;
        let mut to_limit = false;
        let mut biggest: f64 = 0.0;
        for &w in &riders {
            let ws = &fleet.wheelsets[w];
            let span = ws.annual_distance * horizon;
            biggest = biggest.max(ws.diameter);
            match (&ws.measured, k < groups) {
                (Measured::Gauges { .. }, true) => to_limit = true,
                (Measured::Profile { .. }, true) => reach = reach.max(span),
                (_, true) => reach = reach.max(ws.since_reprofiling + span),
                (_, false) => reach = reach.max(span),
            }
        }
        if k < groups {
            // Every rider joins this trajectory from the design after a reprofiling.
            for (w, ws) in fleet.wheelsets.iter().enumerate() {
                if group_of[w] == k && own_of[w].is_some() {
                    biggest = biggest.max(ws.diameter);
                }
            }
        }
        if !to_limit {
            t.max_distance = t.max_distance.min(reach.max(1.0));
        }
        t.limit_diameter_shift = biggest.max(wl.design_diameter()) - wl.design_diameter();
        trajectories.push(t);
    }
    // Lockstep.
    let start_margins: Vec<Vec<f64>> = trajectories
        .iter()
        .zip(&run)
        .map(|(t, &k)| margins(&t.steps[0], &loops[k]))
        .collect();
    let mut profiles: Vec<Vec<ProfilePair>> = trajectories
        .iter()
        .map(|t| vec![export_points(t)])
        .collect();
    let mut restored = (0, 0);
    let mut state = match &params.checkpoint {
        Some(cp) => {
            let inputs: serde_json::Map<String, serde_json::Value> = fleet
                .inputs
                .iter()
                .map(|i| (i.name.clone(), i.sha256.clone().into()))
                .collect();
            let name = backend.name();
            let run_description = serde_json::json!({
                "railwear": env!("CARGO_PKG_VERSION"),
                "backend": name.split_whitespace().next().unwrap_or_default(),
                "inputs": inputs,
                "parameters": format!("{:?}", params.loop_params),
                "shard": params.shard.map(|s| s.to_string()),
            });
            let mut dir = StateDir::open(cp, &run_description, plans.len())?;
            for (i, &k) in run.iter().enumerate() {
                if let Some((saved, points)) = dir.load(k, &plans[k].id)? {
                    restored.0 += 1;
                    restored.1 += saved.steps.len() - 1;
                    trajectories[i].restore(saved)?;
                    profiles[i] = points;
                }
            }
            Some(dir)
        }
        None => None,
    };
    let mut lockstep_steps = 0;
    loop {
        let batch_passes: usize = trajectories
            .iter()
            .zip(&run)
            .filter(|(t, _)| !t.done)
            .map(|(_, &k)| loops[k].route().sections.len() * loops[k].route().loads.len())
            .sum();
        if batch_passes == 0 {
            break;
        }
        let mut items: Vec<(&WearLoop, &mut Trajectory)> = run
            .iter()
            .map(|&k| &loops[k])
            .zip(trajectories.iter_mut())
            .collect();
        let before: Vec<(usize, bool)> =
            items.iter().map(|(_, t)| (t.steps.len(), t.done)).collect();
        advance(&mut items, backend)?;
        for (i, (_, t)) in items.iter().enumerate() {
            if t.steps.len() > before[i].0 {
                profiles[i].push(export_points(t));
            }
            if let Some(dir) = &mut state
                && !before[i].1
            {
                dir.save(run[i], &plans[run[i]].id, &t.state(), &profiles[i])?;
            }
        }
        lockstep_steps += 1;
        let done: f64 = trajectories
            .iter()
            .zip(&run)
            .zip(&start_margins)
            .map(|((t, &k), m0)| progress_of(t, &loops[k], m0))
            .sum::<f64>()
            / trajectories.len() as f64;
        on_progress(&Progress {
            step: lockstep_steps,
            running: trajectories.iter().filter(|t| !t.done).count(),
            trajectories: trajectories.len(),
            passes: trajectories.iter().map(|t| t.passes).sum(),
            batch_passes,
            done,
        });
    }
    let rail_shares = rail_shares(fleet, &layout, &loops, &run, &trajectories);
    let rails = match params.shard {
        None => mix_rails(fleet, &layout, &loops, &rail_shares)?,
        Some(_) => Vec::new(),
    };
    let passes = trajectories.iter().map(|t| t.passes).sum();
    // Where each plan's outcome is, if this run has it.
    let mut outcome_of = vec![None; plans.len()];
    for (i, &k) in run.iter().enumerate() {
        outcome_of[k] = Some(i);
    }
    let outcomes: Vec<TrajectoryOutcome> = run
        .iter()
        .zip(trajectories)
        .zip(profiles)
        .map(|((&k, t), profiles)| {
            let plan = &plans[k];
            TrajectoryOutcome {
                stopped: t.failure.as_ref().map(|e| {
                    format!(
                        "stopped at {:.0} km: {e}",
                        t.steps.last().map_or(0.0, |s| s.distance) / 1e3
                    )
                }),
                id: plan.id.clone(),
                vehicle_type: plan.vehicle_type,
                route: plan.route,
                axle_position: plan.axle_position,
                start: plan.start.clone(),
                steps: t.steps,
                profiles,
                forecast: t.forecast,
                passes: t.passes,
                warnings: t.warnings,
            }
        })
        .collect();
    let wheelsets = (0..fleet.wheelsets.len())
        .filter_map(|w| {
            let group = outcome_of[group_of[w]]?;
            let own = own_of[w].map(|k| outcome_of[k].expect("a unit runs whole"));
            Some(project(fleet, &outcomes, w, group, own))
        })
        .collect::<Result<_>>()?;
    Ok(FleetForecast {
        trajectories: outcomes,
        wheelsets,
        rails,
        rail_shares,
        lockstep_steps,
        restored,
        passes,
    })
}

/// The profiles of a trajectory's current step, every [`PROFILE_EXPORT_STEP`].
fn export_points(t: &Trajectory) -> ProfilePair {
    t.profiles().clone().map(|p| {
        let every = (PROFILE_EXPORT_STEP / crate::wear::distribute::GRID_STEP).round() as usize;
        p.points().iter().step_by(every.max(1)).copied().collect()
    })
}

/// Each wheel's gauge-limit margins at a step [m], left then right (the
/// progress shown; the critical speed's is left out: it need not fall steadily).
fn margins(r: &StepRecord, wl: &WearLoop) -> Vec<f64> {
    let l = &wl.params().limits;
    r.wheels
        .iter()
        .flat_map(|w| {
            l.margins(w.sd, w.sh, w.qr, w.diameter, None, r.line_speed)
                .map(|m| m.1)
        })
        .filter(|m| m.is_finite())
        .collect()
}

fn progress_of(t: &Trajectory, wl: &WearLoop, m0: &[f64]) -> f64 {
    if t.done {
        return 1.0;
    }
    let last = t.steps.last().expect("a start record");
    let used = margins(last, wl)
        .iter()
        .zip(m0)
        .filter(|(_, m0)| **m0 > 0.0)
        .map(|(m, m0)| 1.0 - m / m0)
        .fold(0.0, f64::max);
    let along = if t.max_distance.is_finite() && t.max_distance < 1e9 {
        t.distance / t.max_distance
    } else {
        0.0
    };
    used.max(along).clamp(0.0, 1.0)
}

/// The run group trajectories' shares of the rail wear of their routes'
/// sections: a group's rail wear over its distance, weighted by its
/// vehicle type's share of the gross tonne-km on the route and by its
/// share of the type's followed wheelsets there; route by route, then in
/// the fleet's order.
fn rail_shares(
    fleet: &Fleet,
    layout: &Layout,
    loops: &[WearLoop],
    run: &[usize],
    trajectories: &[Trajectory],
) -> Vec<RailShare> {
    let (plans, groups) = (&layout.plans, layout.groups);
    let mut out = Vec::new();
    for r in 0..fleet.routes.len() {
        // Each vehicle type's gross tonne-km on the route, from its wheelsets' distances.
        let mut tonne_km = vec![0.0; fleet.vehicle_types.len()];
        for (w, ws) in fleet.wheelsets.iter().enumerate() {
            if ws.route != r {
                continue;
            }
            let n = fleet.vehicle_types[ws.vehicle_type].vehicle.wheelsets.len() as f64;
            tonne_km[ws.vehicle_type] +=
                ws.annual_distance / n * loops[layout.group_of[w]].mean_mass();
        }
        let total: f64 = tonne_km.iter().sum();
        for (i, &k) in run.iter().enumerate() {
            if k >= groups || plans[k].route != r {
                continue;
            }
            let t = plans[k].vehicle_type;
            // The type's wheelsets its trajectories on the route follow, for the ones missing from the list.
            let followed: usize = (0..groups)
                .filter(|&j| plans[j].route == r && plans[j].vehicle_type == t)
                .map(|j| loops[j].followed_wheelsets().0.len())
                .sum();
            let n = loops[k].followed_wheelsets().1;
            let weight = tonne_km[t] / total * n as f64
                / followed as f64
                / trajectories[i].distance.max(f64::MIN_POSITIVE);
            for (section, sums) in trajectories[i].rail_sums().iter().enumerate() {
                out.push(RailShare {
                    trajectory_id: plans[k].id.clone(),
                    route: r,
                    section,
                    wear: sums.clone().map(|s| ProfileWear {
                        area: s.area.iter().map(|a| weight * a).collect(),
                        grid: s.grid,
                    }),
                });
            }
        }
    }
    out
}

/// The rails of every route section from the group trajectories' shares
/// of their wear, each section's summed in the fleet's order of the trajectories.
fn mix_rails(
    fleet: &Fleet,
    layout: &Layout,
    loops: &[WearLoop],
    shares: &[RailShare],
) -> Result<Vec<RouteRail>> {
    let index = |id: &str| {
        layout.plans[..layout.groups]
            .iter()
            .position(|p| p.id == id)
            .ok_or_else(|| {
                Error::Simulation(format!(
                    "rail wear of trajectory `{id}`: the fleet has no such group trajectory"
                ))
            })
    };
    let mut ordered: Vec<(usize, &RailShare)> = shares
        .iter()
        .map(|s| Ok((index(&s.trajectory_id)?, s)))
        .collect::<Result<_>>()?;
    ordered.sort_by_key(|(k, s)| (s.route, *k));
    let mut out = Vec::new();
    for r in 0..fleet.routes.len() {
        let Some(any) = (0..layout.groups).find(|&k| layout.plans[k].route == r) else {
            continue;
        };
        let mut mixed: Vec<[ProfileWear; 2]> = Vec::new();
        for (_, s) in ordered.iter().filter(|(_, s)| s.route == r) {
            while mixed.len() <= s.section {
                mixed.push(s.wear.clone().map(|w| ProfileWear::new(w.grid)));
            }
            for side in 0..2 {
                if s.wear[side].grid != mixed[s.section][side].grid {
                    return Err(Error::Simulation(format!(
                        "rail wear of trajectory `{}`, route `{}` section {}: its wear grid differs from the route's",
                        s.trajectory_id, fleet.routes[r].name, s.section
                    )));
                }
                mixed[s.section][side].add_scaled(&s.wear[side], 1.0);
            }
        }
        for (wear, worn) in loops[any].rail_report(&mixed, 1.0).into_iter().zip(mixed) {
            let limit_date = wear
                .years_to_limit
                .is_finite()
                .then(|| date_after(fleet.start_date, wear.years_to_limit))
                .flatten();
            out.push(RouteRail {
                route: r,
                wear,
                limit_date,
                worn,
            });
        }
    }
    Ok(out)
}

/// The rails of every route section of `fleet` from the shares of all its
/// group trajectories (the shards' of a sharded forecast, in any order).
pub fn rails_from_shares(
    fleet: &Fleet,
    params: &ForecastParameters,
    shares: &[RailShare],
) -> Result<Vec<RouteRail>> {
    let layout = Layout::of(fleet);
    let loops = layout.loops(fleet, params)?;
    mix_rails(fleet, &layout, &loops, shares)
}

/// The ids of `fleet`'s trajectories in the order an unsharded forecast
/// exports them (groups, then measured starts).
pub fn trajectory_ids(fleet: &Fleet) -> Vec<String> {
    Layout::of(fleet).plans.into_iter().map(|p| p.id).collect()
}

/// The date `years` after `start`.
pub fn date_after(start: NaiveDate, years: f64) -> Option<NaiveDate> {
    if !(0.0..1000.0).contains(&years) {
        return None;
    }
    start.checked_add_days(chrono::Days::new((years * DAYS_PER_YEAR).round() as u64))
}

/// Where on `t` a wheelset measured at (Sd, Sh, qR) sits [m]: the point of
/// the trajectory's path in (Sd, Sh, qR) nearest the measurement, on the wheel nearer to it.
pub fn nearest_position(t: &TrajectoryOutcome, sd: f64, sh: f64, qr: f64) -> f64 {
    if t.steps.len() < 2 {
        return 0.0;
    }
    let m = [sd, sh, qr];
    let point = |r: &StepRecord, side: usize| {
        let w = &r.wheels[side];
        [w.sd, w.sh, w.qr]
    };
    let mut best = (f64::INFINITY, 0.0);
    for pair in t.steps.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        for side in 0..2 {
            let (pa, pb) = (point(a, side), point(b, side));
            let d: [f64; 3] = std::array::from_fn(|i| pb[i] - pa[i]);
            let dd: f64 = d.iter().map(|x| x * x).sum();
            let u = if dd > 0.0 {
                ((0..3).map(|i| (m[i] - pa[i]) * d[i]).sum::<f64>() / dd).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let dist: f64 = (0..3).map(|i| (pa[i] + u * d[i] - m[i]).powi(2)).sum();
            if dist < best.0 {
                best = (dist, a.distance + u * (b.distance - a.distance));
            }
        }
    }
    best.1
}

/// The projection of wheelset `w` over the horizon, cycle after cycle.
fn project(
    fleet: &Fleet,
    trajectories: &[TrajectoryOutcome],
    w: usize,
    group: usize,
    own: Option<usize>,
) -> Result<WheelsetForecast> {
    let ws = &fleet.wheelsets[w];
    let limits = &fleet.limits;
    let vehicle = &fleet.vehicle_types[ws.vehicle_type].vehicle;
    let nominal = 2.0 * vehicle.wheel_radius;
    let scrap = nominal - limits.diameter_allowance;
    let first = own.unwrap_or(group);
    let position = match (&ws.measured, own) {
        (_, Some(_)) => 0.0,
        (Measured::Gauges { sd, sh, qr }, None) => {
            nearest_position(&trajectories[group], *sd, *sh, *qr)
        }
        _ => ws.since_reprofiling,
    };
    let mut out = WheelsetForecast {
        wheelset: w,
        trajectory: first,
        group_trajectory: group,
        position,
        events: Vec::new(),
        next: None,
        reprofilings_left: None,
        scrap_date: None,
        overdue: false,
    };
    let (mut k, mut x, mut diameter, mut years, mut run) = (first, position, ws.diameter, 0.0, 0.0);
    for n in 0..MAX_EVENTS {
        let t = &trajectories[k];
        // The wheelset's diameter against the trajectory's, where the Sd minimum depends on it.
        let shift = diameter - t.diameter_at(x);
        let Some(c) = first_crossing(&t.steps, limits, x, shift) else {
            break;
        };
        let to_go = c.distance - x;
        if n == 0 && to_go <= 0.0 {
            out.overdue = true;
        }
        years += to_go / ws.annual_distance;
        run += to_go;
        let before = diameter + t.diameter_at(c.distance) - t.diameter_at(x);
        let after = before - 2.0 * c.cut;
        let kind = if after < scrap {
            EventKind::Replace
        } else {
            EventKind::Reprofile
        };
        let date = date_after(fleet.start_date, years).ok_or_else(|| {
            Error::Simulation(format!("wheelset `{}`: a date beyond the calendar", ws.id))
        })?;
        let event = Event {
            date,
            years,
            distance_from_start: run,
            distance_in_cycle: c.distance,
            kind,
            limit: c.limit,
            criterion: c.limit.describe(limits, before),
            side: c.side,
            cut: c.cut,
            diameter_before: before,
            diameter_after: if kind == EventKind::Replace {
                nominal
            } else {
                after
            },
            sd_limit: limits.sd_min_at(before),
        };
        if n == 0 {
            out.reprofilings_left = Some(if c.cut > 0.0 {
                ((after - scrap).max(0.0) / (2.0 * c.cut) + 1e-9).floor() as u32
            } else {
                u32::MAX
            });
            out.next = Some(event.clone());
        }
        if kind == EventKind::Replace && out.scrap_date.is_none() {
            out.scrap_date = Some(date);
        }
        let within = years <= fleet.horizon_years;
        if within {
            out.events.push(event.clone());
        } else if kind == EventKind::Replace || years > fleet.horizon_years + SCRAP_SEARCH_YEARS {
            break;
        }
        // The next cycle: the group's trajectory from the design profile.
        k = group;
        x = 0.0;
        diameter = event.diameter_after;
    }
    Ok(out)
}
