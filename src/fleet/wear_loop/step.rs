//! One wear step of many trajectories as named stages ([`advance`]): the
//! contact models of their current wheels, their passes in one backend
//! batch, the passes' wear samples in one FASTSIM batch, each
//! trajectory's wear laid onto its own wheel and rail grids and weighted
//! by the route's shares ([`RouteWear`]), then each trajectory's step: its
//! length from the fastest wear, the new profiles, the record, the limits.

use super::ProfileUpdate;
use super::WearLoop;
use super::patches::reshape_samples;
use super::trajectory::{Prediction, Trajectory, predicted_profiles};
use crate::backend::{
    Backend, PassBatch, PassWearGrids, WearBatch, WearSurfaces, solve_wear_samples,
};
use crate::contact::fastsim::FastsimParameters;
use crate::error::{Error, Result};
use crate::pass::{PassContact, PassResult, PassSetup, WearSample};
use crate::profile::Profile;
use crate::wear::distribute::{GRID_STEP, Heights, LateralGrid, ProfileWear, worn};
use crate::wear::law::WearLaw;
use rayon::prelude::*;

/// The wear of one step of the route, per metre travelled.
#[derive(Debug, Clone)]
pub struct RouteWear {
    /// Worn area per metre travelled of each wheel (left, right), mean over the wheelsets [m²/m].
    pub wheels: [ProfileWear; 2],
    /// Worn mass per metre travelled of each wheel, summed from the wear samples [kg/m].
    pub wheel_mass: [f64; 2],
    /// Worn area of each section's rails per MGT of the route's traffic [m²/MGT].
    pub rails: Vec<[ProfileWear; 2]>,
    /// Passes run.
    pub passes: usize,
    /// Derailment flags of passes, by section.
    pub warnings: Vec<String>,
}

/// A pass's wear samples that count, the distance each stands for [m]
/// and the pass's derailment warning.
struct CountedPass<'p> {
    samples: Vec<&'p WearSample>,
    dx: f64,
    warning: Option<String>,
}

/// A pass's wear on the wheel and rail grids, per metre travelled (wheels,
/// mean over the followed wheelsets) and per vehicle passage (rails).
struct PassWear {
    wheels: [ProfileWear; 2],
    mass: [f64; 2],
    rails: [ProfileWear; 2],
    warning: Option<String>,
}

impl WearLoop {
    /// The wear per metre travelled of one step's `passes` (in the order of
    /// [`Self::jobs`], their wear samples solved) on the wheels `profiles`:
    /// each pass's samples of the followed wheelsets over the section
    /// itself laid onto the grids on `backend`, then weighted by the
    /// section's and load state's shares.
    fn collect_wear(
        &self,
        backend: &dyn Backend,
        profiles: &[Profile; 2],
        passes: Vec<PassResult>,
    ) -> Result<RouteWear> {
        let counted = self.counted_samples(&passes)?;
        let per_pass = self.pass_wears(backend, profiles, counted)?;
        Ok(self.weighted(per_pass))
    }

    /// Per pass (in the order of [`Self::jobs`]): the derailment check
    /// (a pass stopped before the end of its section is an error), the
    /// wear samples that count (the followed wheelsets' over the section
    /// itself), the distance each stands for [m] (the wet factor in it)
    /// and the pass's warning.
    fn counted_samples<'p>(&self, passes: &'p [PassResult]) -> Result<Vec<CountedPass<'p>>> {
        self.jobs()
            .par_iter()
            .zip(passes)
            .map(|(&(i, k), result)| {
                let sec = &self.route.sections[i];
                let vehicle = &self.vehicles[k].0;
                let (lo, hi) = sec.counted;
                let mut warning = None;
                if let Some(reason) = result.derailment() {
                    // The vehicle starts with its last body at the layout's start.
                    let last = vehicle.bodies.iter().map(|b| b.x).fold(f64::INFINITY, f64::min);
                    let reached = result.distance() - last;
                    if reached < hi {
                        return Err(Error::Simulation(format!(
                            "route section `{}` ({}): the pass stopped at s = {reached:.1} m: {reason}",
                            sec.name, vehicle.name
                        )));
                    }
                    warning = Some(format!("section `{}` ({}): {reason}", sec.name, vehicle.name));
                }
                let factor = if sec.wet { self.params.wet_factor } else { 1.0 };
                let dx = self.pass_parameters(sec, true).wear_interval * factor;
                let samples = result
                    .wear_samples
                    .iter()
                    .filter(|s| {
                        self.followed.contains(&s.wheelset)
                            && (lo..hi).contains(&(s.s + vehicle.bodies[vehicle.wheelsets[s.wheelset]].x))
                    })
                    .collect();
                Ok(CountedPass {
                    samples,
                    dx,
                    warning,
                })
            })
            .collect()
    }

    /// Each pass's `counted` samples laid onto the wheel grids (per metre
    /// of its section, mean over the followed wheelsets) and the rail grids
    /// (per vehicle passage) on `backend`, with the mass they wore.
    fn pass_wears(
        &self,
        backend: &dyn Backend,
        profiles: &[Profile; 2],
        counted: Vec<CountedPass>,
    ) -> Result<Vec<PassWear>> {
        let (tracks, of) = self.tracks();
        let jobs = self.jobs();
        let n = self.followed.len() as f64;
        let mut out: Vec<Option<PassWear>> = (0..counted.len()).map(|_| None).collect();
        let mut counted: Vec<Option<CountedPass>> = counted.into_iter().map(Some).collect();
        let wheel_heights = [Heights::new(&profiles[0]), Heights::new(&profiles[1])];
        let (wheel_grid, rail_grids) = (self.grid(), self.rail_grids());
        // One batch per distinct track, each with its rails' surfaces.
        for (g, track) in tracks.iter().enumerate() {
            let members: Vec<usize> = (0..jobs.len()).filter(|&j| of[jobs[j].0] == g).collect();
            if members.is_empty() {
                continue;
            }
            let surfaces = WearSurfaces {
                wheel_heights: wheel_heights.clone(),
                rail_heights: [Heights::new(&track.left), Heights::new(&track.right)],
                wheel_grid: wheel_grid.clone(),
                rail_grids: rail_grids.clone(),
            };
            let (samples, warnings): (Vec<_>, Vec<_>) = members
                .iter()
                .map(|&j| {
                    let c = counted[j].take().expect("each pass in one batch");
                    ((c.samples, c.dx), c.warning)
                })
                .unzip();
            let batch = WearBatch {
                surfaces: &surfaces,
                passes: samples,
            };
            let grids = backend.distribute_wear(&batch)?;
            for ((((samples, dx), warning), grids), &j) in
                batch.passes.iter().zip(warnings).zip(grids).zip(&members)
            {
                let (lo, hi) = self.route.sections[jobs[j].0].counted;
                let length = hi - lo;
                let PassWearGrids {
                    mut wheels,
                    mut rails,
                } = grids;
                let mut mass = [0.0; 2];
                for s in samples {
                    mass[s.side as usize] += s.strip_mass.iter().sum::<f64>() * dx;
                }
                for side in 0..2 {
                    wheels[side].area.iter_mut().for_each(|a| *a /= length * n);
                    rails[side].area.iter_mut().for_each(|a| *a /= length);
                    mass[side] /= length * n;
                }
                out[j] = Some(PassWear {
                    wheels,
                    mass,
                    rails,
                    warning,
                });
            }
        }
        Ok(out
            .into_iter()
            .map(|p| p.expect("every pass laid"))
            .collect())
    }

    /// `passes` (in the order of [`Self::jobs`], their samples solved on
    /// the wheels `profiles`) with their samples on non-Hertzian patches
    /// where the loop puts them there, each pass against its section's rails.
    fn reshaped(
        &self,
        profiles: &[Profile; 2],
        passes: Vec<PassResult>,
        grid: FastsimParameters,
        law: WearLaw,
    ) -> Vec<PassResult> {
        let (tracks, of) = self.tracks();
        let jobs = self.jobs();
        let mut slots: Vec<Option<PassResult>> = passes.into_iter().map(Some).collect();
        for (g, track) in tracks.iter().enumerate() {
            let members: Vec<usize> = (0..jobs.len()).filter(|&j| of[jobs[j].0] == g).collect();
            let mut group: Vec<PassResult> = members
                .iter()
                .map(|&j| slots[j].take().expect("each pass in one group"))
                .collect();
            reshape_samples(
                profiles,
                [&track.left, &track.right],
                &mut group,
                self.params.patches,
                grid,
                law,
            );
            for (j, p) in members.into_iter().zip(group) {
                slots[j] = Some(p);
            }
        }
        slots
            .into_iter()
            .map(|p| p.expect("every pass reshaped"))
            .collect()
    }

    /// The route's wear from its passes' (`per_pass`, in the order of
    /// [`Self::jobs`]): the wheels' weighted by each section's and load
    /// state's share of the distance, each section's rails by the load
    /// states' shares per MGT of the traffic, all by the wear scale.
    fn weighted(&self, per_pass: Vec<PassWear>) -> RouteWear {
        let wheel_grid = self.grid();
        let rail_grids = self.rail_grids();
        let mut out = RouteWear {
            wheels: [
                ProfileWear::new(wheel_grid.clone()),
                ProfileWear::new(wheel_grid),
            ],
            wheel_mass: [0.0; 2],
            rails: Vec::new(),
            passes: per_pass.len(),
            warnings: Vec::new(),
        };
        // Vehicle passages per MGT of this traffic: 1e9 kg over the mean gross mass.
        let passages_per_mgt = 1e9 / self.mean_mass;
        let scale = self.params.wear_scale;
        for (i, sec) in self.route.sections.iter().enumerate() {
            let mut rails = [
                ProfileWear::new(rail_grids[0].clone()),
                ProfileWear::new(rail_grids[1].clone()),
            ];
            for (k, (_, load_share)) in self.vehicles.iter().enumerate() {
                let r = &per_pass[i * self.vehicles.len() + k];
                let w = sec.share * load_share * scale;
                for side in 0..2 {
                    out.wheels[side].add_scaled(&r.wheels[side], w);
                    out.wheel_mass[side] += w * r.mass[side];
                    rails[side].add_scaled(&r.rails[side], load_share * passages_per_mgt * scale);
                }
                out.warnings.extend(r.warning.clone());
            }
            out.rails.push(rails);
        }
        out
    }

    /// The wear grids of the left and right rails.
    fn rail_grids(&self) -> [LateralGrid; 2] {
        [
            LateralGrid::covering(&self.track.left, GRID_STEP),
            LateralGrid::covering(&self.track.right, GRID_STEP),
        ]
    }

    /// Applies one step's route wear to `t`: the step length from the
    /// fastest wear, the profiles, the record and the limit check; under
    /// the trapezoidal update, the prediction for the next step.
    fn apply(&self, t: &mut Trajectory, wear: RouteWear) -> Result<()> {
        t.passes += wear.passes;
        for w in wear.warnings {
            if !t.warnings.contains(&w) {
                t.warnings.push(w);
            }
        }
        let rates = [
            wear.wheels[0].smoothed(self.params.smoothing),
            wear.wheels[1].smoothed(self.params.smoothing),
        ];
        // The step's rate: the passes' own (Euler, and the trapezoid's
        // first step) or their mean with the rate that predicted the
        // profiles they ran on, over the step fixed by that prediction.
        let (step, applied, applied_rails) = match t.predicted.take() {
            Some((p, _)) => (
                p.step,
                [mean(&p.rates[0], &rates[0]), mean(&p.rates[1], &rates[1])],
                p.rails
                    .iter()
                    .zip(&wear.rails)
                    .map(|(a, b)| [mean(&a[0], &b[0]), mean(&a[1], &b[1])])
                    .collect(),
            ),
            None => (
                self.step_length(t, &rates)?,
                rates.clone(),
                wear.rails.clone(),
            ),
        };
        for (i, rails) in applied_rails.iter().enumerate() {
            if t.rail_sum.len() <= i {
                t.rail_sum.push(rails.clone().map(|r| ProfileWear {
                    area: vec![0.0; r.area.len()],
                    ..r
                }));
            }
            for side in 0..2 {
                t.rail_sum[i][side].add_scaled(&rails[side], step);
            }
        }
        t.distance += step;
        for side in 0..2 {
            t.worn_area[side].add_scaled(&applied[side], step);
        }
        let name = format!("{} worn {:.0} km", self.design.name(), t.distance / 1e3);
        let next = [
            worn(&t.start[0], &t.worn_area[0], name.clone())?,
            worn(&t.start[1], &t.worn_area[1], name)?,
        ];
        let rec = self.record(t.steps.len(), t.distance, t.passes, &next, &t.worn_area)?;
        t.profiles = next;
        t.steps.push(rec);
        if t.forecast.is_none() {
            t.forecast = self.forecast(&t.steps, t.limit_diameter_shift);
        }
        t.done = self.ends(
            t.forecast.is_some(),
            t.distance,
            t.max_distance,
            t.steps.len(),
        );
        if self.params.update == ProfileUpdate::Trapezoid && !t.done {
            t.predicted = Some(self.predicted(t, rates, wear.rails)?);
        }
        Ok(())
    }

    /// The longest step from `t`'s current profiles that wears at most the
    /// largest step anywhere at `rates` [m] (to its stopping distance at most).
    fn step_length(&self, t: &Trajectory, rates: &[ProfileWear; 2]) -> Result<f64> {
        let fastest = (0..2)
            .map(|s| {
                rates[s]
                    .normal_depth(&t.profiles[s])
                    .into_iter()
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        if !(fastest > 0.0) {
            return Err(Error::Simulation(format!(
                "route `{}` wears the wheels by nothing: no limit can be reached",
                self.route.name
            )));
        }
        Ok((self.params.max_step_depth / fastest).min(t.max_distance - t.distance))
    }

    /// The trapezoidal update's prediction of `t`'s next step from its
    /// current profiles at `rates` (with the rails' `rails`), and the
    /// profiles it predicts.
    /// `t`'s prediction (restored from a cache entry that ran to another
    /// stopping distance) made again for its own stopping distance: the
    /// step it predicts is cut at the distance the trajectory now stops at.
    pub fn retarget(&self, t: &mut Trajectory) -> Result<()> {
        if let Some((p, _)) = t.predicted.take() {
            t.predicted = Some(self.predicted(t, p.rates, p.rails)?);
        }
        Ok(())
    }

    fn predicted(
        &self,
        t: &Trajectory,
        rates: [ProfileWear; 2],
        rails: Vec<[ProfileWear; 2]>,
    ) -> Result<(Prediction, [Profile; 2])> {
        let step = self.step_length(t, &rates)?;
        let p = Prediction { rates, rails, step };
        let profiles = predicted_profiles(&t.start, &t.worn_area, &p)?;
        Ok((p, profiles))
    }
}

/// The mean of two wear rates on one grid.
fn mean(a: &ProfileWear, b: &ProfileWear) -> ProfileWear {
    let mut m = a.clone();
    m.area
        .iter_mut()
        .zip(&b.area)
        .for_each(|(x, y)| *x = 0.5 * (*x + y));
    m
}

/// Moves every unfinished trajectory of `items` (each with its loop) by one
/// wear step, all their passes in one batch and all their wear samples in
/// one FASTSIM batch on `backend`; each keeps its own step length and stops
/// at its own limit. A trajectory's step does not depend on the others in
/// the batch (bit-identical on the CPU). The loops must share their wear
/// law, FASTSIM grid and reuse. The stages: the contact models, the
/// passes, their wear samples' FASTSIM, the wear on each trajectory's
/// surfaces ([`route_wears`]), then the steps.
pub fn advance(items: &mut [(&WearLoop, &mut Trajectory)], backend: &dyn Backend) -> Result<()> {
    let wears = route_wears(items, backend)?;
    apply_wears(items, wears);
    Ok(())
}

/// The first stages of [`advance`]: each unfinished trajectory's route
/// wear per metre travelled on its current wheels, by index into `items`
/// (an `Err` where that trajectory's wear failed). A trajectory whose
/// wheels no longer make contact, or whose passes fail, stops here.
pub fn route_wears(
    items: &mut [(&WearLoop, &mut Trajectory)],
    backend: &dyn Backend,
) -> Result<Vec<(usize, Result<RouteWear>)>> {
    let active: Vec<usize> = (0..items.len()).filter(|&i| !items[i].1.done).collect();
    if active.is_empty() {
        return Ok(Vec::new());
    }
    let (grid, law, reuse) = shared_wear_solve(items, &active)?;
    let (ready, contacts) = contact_models(items, &active);
    let setups: Vec<Vec<PassSetup>> = ready
        .iter()
        .zip(&contacts)
        .map(|(&i, c)| items[i].0.setups(c))
        .collect();
    let mut solved = run_passes(items, &ready, &setups, backend);
    solve_wear_samples(
        backend,
        solved.iter_mut().flat_map(|(_, p)| p.iter_mut()),
        grid,
        law,
        reuse,
    )?;
    drop(setups);
    Ok(lay_wear(items, solved, backend, grid, law))
}

/// The FASTSIM grid, wear law and strip reuse that the `active`
/// trajectories' loops share (one FASTSIM batch takes them all), or an
/// error naming a loop that differs.
fn shared_wear_solve(
    items: &[(&WearLoop, &mut Trajectory)],
    active: &[usize],
) -> Result<(FastsimParameters, WearLaw, Option<f64>)> {
    let shared = items[active[0]].0.wear_solve();
    match active.iter().find(|&&i| items[i].0.wear_solve() != shared) {
        Some(&i) => Err(Error::Simulation(format!(
            "trajectories of one batch must share the wear law, FASTSIM grid and reuse; `{}` differs",
            items[i].0.route.name
        ))),
        None => Ok(shared),
    }
}

/// Stage 1: the contact models of each `active` trajectory's current
/// wheels, one per distinct track of its sections (and the conicity it
/// records, on the track as laid); a trajectory whose wheels no longer
/// make contact stops there. Returns the trajectories that go on and their models.
fn contact_models(
    items: &mut [(&WearLoop, &mut Trajectory)],
    active: &[usize],
) -> (Vec<usize>, Vec<Vec<PassContact>>) {
    let built: Vec<Result<(Vec<PassContact>, Option<PassContact>)>> = active
        .par_iter()
        .map(|&i| {
            let (wl, t) = &items[i];
            // The trapezoidal update's passes run on the predicted wheels;
            // the conicity is of the current ones, on the track as laid.
            Ok(match &t.predicted {
                Some((_, profiles)) => (wl.contacts(profiles)?, Some(wl.contact(&t.profiles)?)),
                None => (wl.contacts(&t.profiles)?, None),
            })
        })
        .collect();
    let mut ready = Vec::with_capacity(active.len());
    let mut contacts = Vec::with_capacity(active.len());
    for (&i, c) in active.iter().zip(built) {
        match c {
            Ok((passes, own)) => {
                let (wl, t) = &mut items[i];
                wl.record_stability(t, own.as_ref().unwrap_or(&passes[0]));
                // A critical speed below its limit ends the trajectory here.
                if !t.done {
                    ready.push(i);
                    contacts.push(passes);
                }
            }
            Err(e) => items[i].1.stop_with(e),
        }
    }
    (ready, contacts)
}

/// Stage 2: every `ready` trajectory's passes (on its `setups`) in one
/// backend batch; should the batch fail, each trajectory's alone, so that
/// one trajectory's failure stops only it. Returns each trajectory that
/// goes on with its passes.
fn run_passes(
    items: &mut [(&WearLoop, &mut Trajectory)],
    ready: &[usize],
    setups: &[Vec<PassSetup>],
    backend: &dyn Backend,
) -> Vec<(usize, Vec<PassResult>)> {
    let inline = backend.solves_inline();
    let loops: Vec<&WearLoop> = ready.iter().map(|&i| items[i].0).collect();
    let offsets: Vec<f64> = ready
        .iter()
        .map(|&i| items[i].0.sample_offset(items[i].1.steps.len() - 1))
        .collect();
    let batch_of = |k: usize| {
        let wl = loops[k];
        let offset = offsets[k];
        wl.jobs()
            .into_iter()
            .zip(&setups[k])
            .map(move |((sec, _), s)| {
                let mut p = wl.pass_parameters(&wl.route.sections[sec], inline);
                p.sample_offset = offset;
                (s, p)
            })
    };
    let batch = PassBatch {
        passes: (0..ready.len()).flat_map(batch_of).collect(),
    };
    let per_trajectory: Vec<Result<Vec<PassResult>>> = match backend.integrate_pass(&batch) {
        Ok(results) => {
            let mut rest = results.into_iter();
            loops
                .iter()
                .map(|wl| Ok(rest.by_ref().take(wl.jobs().len()).collect()))
                .collect()
        }
        Err(_) => (0..ready.len())
            .map(|k| {
                backend.integrate_pass(&PassBatch {
                    passes: batch_of(k).collect(),
                })
            })
            .collect(),
    };
    let mut solved = Vec::with_capacity(ready.len());
    for (&i, r) in ready.iter().zip(per_trajectory) {
        match r {
            Ok(passes) => solved.push((i, passes)),
            Err(e) => items[i].1.stop_with(e),
        }
    }
    solved
}

/// Stage 4 (after the wear samples' FASTSIM, stage 3): each trajectory's
/// samples on non-Hertzian patches where its loop puts them there (on
/// FASTSIM grid `grid`, wear law `law`), then its wear per metre from its
/// solved passes, laid onto its own surfaces.
fn lay_wear(
    items: &[(&WearLoop, &mut Trajectory)],
    solved: Vec<(usize, Vec<PassResult>)>,
    backend: &dyn Backend,
    grid: FastsimParameters,
    law: WearLaw,
) -> Vec<(usize, Result<RouteWear>)> {
    solved
        .into_par_iter()
        .map(|(i, passes)| {
            let (wl, t) = &items[i];
            let passes = wl.reshaped(t.pass_profiles(), passes, grid, law);
            (i, wl.collect_wear(backend, t.pass_profiles(), passes))
        })
        .collect()
}

/// Stage 5: each trajectory's step from its wear (the profiles, the
/// record, the limits); a trajectory whose wear fails stops; one that is
/// done records the conicity of its last profiles.
fn apply_wears(items: &mut [(&WearLoop, &mut Trajectory)], wears: Vec<(usize, Result<RouteWear>)>) {
    for (i, wear) in wears {
        let (wl, t) = &mut items[i];
        if let Err(e) = wear.and_then(|w| wl.apply(t, w)) {
            t.stop_with(e);
            continue;
        }
        if t.done
            && let Ok(contact) = wl.contact(&t.profiles)
        {
            wl.record_stability(t, &contact);
        }
    }
}
