//! The wear loop: one wheelset type on one route, its profiles worn step
//! by step until a limit is crossed or the distance runs out.
//!
//! Each step runs every (section, load state) pass of the route on the
//! current profiles (one contact table per step, shared by the passes,
//! run in parallel), turns the FASTSIM wear samples into worn area per
//! metre travelled on each wheel's lateral grid, spread over the band
//! where wheel and rail lie within Kik & Piotrowski's virtual penetration
//! (wider than the Hertz patch in conformal contact; mean over the vehicle's
//! wheelsets: wagons run their routes both ways, so each wheelset leads
//! half the time), weights sections and load states by their shares,
//! smooths the rate with a Gaussian of 1 mm (area-conserving, see
//! [`ProfileWear::smoothed`]), and takes the largest step that removes at
//! most `max_step_depth` (normal to the surface) anywhere. The worn
//! profile is the design resampled on the grid less the accumulated
//! depth; both wheels evolve on their own. After every step the gauges
//! are measured and the limits checked; a crossing is interpolated
//! linearly between steps. Rails stay new for the wheels (a wheelset
//! meets many rails); the rail wear of each curve is reported per MGT,
//! averaged over the wheel's life.
//!
//! A [`WearLoop`] holds what is fixed (vehicle, route, track, design,
//! parameters); a [`Trajectory`] is one wear history under it, from the
//! design or from a measured profile. [`advance`] moves any number of
//! trajectories, of any loops, by one step in one backend batch: the fleet
//! forecast runs its trajectories in lockstep with it, and
//! [`WearLoop::run`] is the same call with one trajectory.

use super::limits::{Limit, Limits, crossing, reprofiling_cut, reprofilings_left};
use super::route::{Route, RouteSection};
use crate::backend::{Backend, CpuBackend, PassBatch, solve_wear_samples};
use crate::contact::Side;
use crate::contact::conicity::{KinematicWheelset, equivalent_conicity};
use crate::contact::creep::CreepMethod;
use crate::contact::fastsim::FastsimParameters;
use crate::contact::geometry::{Track, Wheelset};
use crate::error::{Error, Result};
use crate::kernels::distribute_wear::{PassWearGrids, WearBatch, WearSurfaces};
use crate::pass::{PassContact, PassParameters, PassResult, PassSetup, WearSample, WearWindow};
use crate::profile::measure::measure;
use crate::profile::{Profile, s1002};
use crate::stability::{LinearContact, LinearVehicle};
use crate::track::Alignment;
use crate::vehicle::Vehicle;
use crate::wear::distribute::{GRID_STEP, Heights, LateralGrid, ProfileWear, resampled, worn};
use crate::wear::law::WearLaw;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Standard deviation of the Gaussian that smooths each step's wear [m].
pub const SMOOTHING: f64 = 1e-3;
/// Tread band of the hollow-depth reading [m] (wheel frame).
const TREAD_BAND: (f64, f64) = (-0.020, 0.040);
/// The flange lies beyond this lateral position [m] (wheel frame).
const FLANGE_FROM: f64 = -0.020;
/// Steepness of the rail surface beyond which its wear counts as side wear (45°).
const GAUGE_FACE_SLOPE: f64 = 1.0;
/// Amplitude of the equivalent conicity recorded after each step [m] (EN 15302's 3 mm).
pub const CONICITY_AMPLITUDE: f64 = 3e-3;
/// Highest speed the linear critical speed is sought to [m/s].
const CRITICAL_SPEED_RANGE: f64 = 150.0;

/// How a wear loop runs.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopParameters {
    /// Wear law (default BRR: calibrated on field wheel-profile wear; USFD,
    /// from twin-disc tests, wears the demo routes' treads about 10× faster).
    pub law: WearLaw,
    /// Most material a step removes anywhere, normal to the surface [m].
    pub max_step_depth: f64,
    /// Distance at which the loop stops in any case [m].
    pub max_distance: f64,
    /// Stop at the first limit crossed.
    pub until_limit: bool,
    /// Smoothing of each step's wear [m] (0: none).
    pub smoothing: f64,
    /// Wheel flange friction on every section, overriding the route's [-].
    pub flange_mu: Option<f64>,
    /// Factor on the wear rates of wet sections [-] (1: the lower μ of wet
    /// rail is the only effect; below 1 where wear tests show a lower
    /// coefficient in wet contact too).
    pub wet_factor: f64,
    /// Creep law of the dynamics.
    pub creep: CreepMethod,
    /// Wheel limits.
    pub limits: Limits,
    /// Side wear of the high rail at which it is renewed [m] (10 mm, assumed).
    pub rail_side_wear_limit: f64,
    /// Most steps the loop takes.
    pub max_steps: usize,
    /// Tolerance of the wear samples' FASTSIM reuse (see
    /// [`crate::pass::PassParameters::fastsim_reuse`]); `None` solves every sample.
    pub fastsim_reuse: Option<f64>,
    /// The axle position (1 = leading) whose wheels the loop follows, or
    /// `None` for the mean over all the vehicle's wheelsets. Vehicles run
    /// their routes both ways, so position p stands with its mirror n + 1 − p.
    pub axle_position: Option<usize>,
}

impl Default for LoopParameters {
    fn default() -> Self {
        Self {
            law: WearLaw::Brr,
            max_step_depth: 0.1e-3,
            max_distance: 2e9,
            until_limit: true,
            smoothing: SMOOTHING,
            flange_mu: None,
            wet_factor: 1.0,
            creep: CreepMethod::ShenHedrickElkins,
            limits: Limits::default(),
            rail_side_wear_limit: 0.010,
            max_steps: 2000,
            fastsim_reuse: None,
            axle_position: None,
        }
    }
}

/// Gauges of one wheel after a step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WheelGauges {
    /// Flange thickness Sd [m].
    pub sd: f64,
    /// Flange height Sh [m].
    pub sh: f64,
    /// Flange slope qR [m].
    pub qr: f64,
    /// Wheel diameter at the taping line [m].
    pub diameter: f64,
    /// Deepest wear on the flange, normal to the surface [m].
    pub flange_depth: f64,
    /// Depth of the hollow worn into the tread [m]: the deepest radial wear
    /// of the band −20…+40 mm less the smaller of the band's end values.
    pub hollow_depth: f64,
}

/// The state after one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// Step number (0: the new wheel).
    pub step: usize,
    /// Distance run [m].
    pub distance: f64,
    /// Gross tonne-kilometres the vehicle has run: distance times its mean
    /// gross mass over the load states [million t·km].
    pub gross_mtkm: f64,
    /// Left and right wheel.
    pub wheels: [WheelGauges; 2],
    /// Deepest wear on either wheel, normal to the surface [m].
    pub max_depth: f64,
    /// Passes run so far.
    pub passes: usize,
    /// Radial cut that would restore the design profile on each wheel (left, right) [m].
    pub cut: [f64; 2],
    /// Equivalent conicity of the wheelset on the loop's track at 3 mm
    /// amplitude (EN 15302) [-]; `None` until its contact table is built
    /// (the next step's) or where Δr does not centre the wheelset.
    pub conicity: Option<f64>,
    /// Linear critical speed of the vehicle on these wheels (conicity and
    /// contact angles at 3 mm, `crate::stability`), the least over the
    /// route's load states [m/s]; infinite where stable up to 150 m/s,
    /// `None` as the conicity.
    pub critical_speed: Option<f64>,
    /// The route's line speed, its fastest section's [m/s].
    pub line_speed: f64,
}

/// When and why the wheelset is due for reprofiling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Forecast {
    /// Distance to the first limit [m].
    pub distance: f64,
    /// Gross tonne-kilometres by then [million t·km].
    pub gross_mtkm: f64,
    /// Years in service by then.
    pub years: f64,
    /// The date, where the route gives its service start (ISO).
    pub date: Option<String>,
    /// The limit.
    pub limit: Limit,
    /// The wheel that reached it.
    pub side: Side,
    /// The limit in words ("Sd < 22.0 mm").
    pub description: String,
    /// Radial cut that restores the design profile on both wheels [m].
    pub cut: f64,
    /// Reprofilings the diameter allowance still permits at that cut.
    pub reprofilings_left: u32,
}

/// Rail wear of one route section, per million gross tonnes of the route's traffic.
#[derive(Debug, Clone, PartialEq)]
pub struct RailWear {
    /// Section name.
    pub section: String,
    /// Curve radius [m] (`None`: straight).
    pub radius: Option<f64>,
    /// The high (outer) rail of a curve.
    pub high_rail: Option<Side>,
    /// Side wear of each rail (left, right), normal to the gauge face [m/MGT].
    pub side_wear_per_mgt: [f64; 2],
    /// Top wear of each rail (left, right) [m/MGT].
    pub top_wear_per_mgt: [f64; 2],
    /// MGT until the worse rail's side wear reaches the limit.
    pub mgt_to_limit: f64,
    /// Years until then at the route's annual traffic.
    pub years_to_limit: f64,
}

/// A wear loop's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Evolution {
    /// Every step, the new wheel first.
    pub steps: Vec<StepRecord>,
    /// The first limit crossed, if one was.
    pub forecast: Option<Forecast>,
    /// Rail wear per route section.
    pub rails: Vec<RailWear>,
    /// Passes run.
    pub passes: usize,
    /// Notes on passes that flagged a derailment risk (they still count).
    pub warnings: Vec<String>,
}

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

/// One wheelset type on one route: the vehicle in each load state, the
/// track, the design wheel and how the loop runs. A [`Trajectory`] is one
/// wear history under it; [`advance`] moves many trajectories by one step
/// in one backend batch.
pub struct WearLoop {
    route: Route,
    /// The vehicle in each of the route's load states, with the state's share.
    vehicles: Vec<(Vehicle, f64)>,
    /// Gross mass of the vehicle, mean over the load states by share [kg].
    mean_mass: f64,
    /// The wheelsets (0-based, leading first) whose wear the loop follows.
    followed: Vec<usize>,
    /// Each section's random alignment, generated once.
    alignments: Vec<Option<Alignment>>,
    track: Track,
    design: Profile,
    params: LoopParameters,
    /// Where `run` and `route_wear` run their passes.
    backend: Arc<dyn Backend>,
}

/// A pass's wear on the wheel and rail grids, per metre travelled (wheels,
/// mean over the followed wheelsets) and per vehicle passage (rails).
struct PassWear {
    wheels: [ProfileWear; 2],
    mass: [f64; 2],
    rails: [ProfileWear; 2],
    warning: Option<String>,
}

/// One wear history: the profiles and gauges of a wheelset type's wheels,
/// step by step, from a start (the design, or a measured profile) until a
/// limit or its stopping distance.
#[derive(Debug)]
pub struct Trajectory {
    /// The profiles the wear is taken from (resampled on the wear grid).
    start: [Profile; 2],
    /// Area worn from `start` so far on each wheel.
    worn_area: [ProfileWear; 2],
    /// The current profiles.
    profiles: [Profile; 2],
    /// Every step, the start first.
    pub steps: Vec<StepRecord>,
    /// The first limit crossed.
    pub forecast: Option<Forecast>,
    /// Passes run.
    pub passes: usize,
    /// Derailment notes of passes (they still count).
    pub warnings: Vec<String>,
    /// Rail wear of each section summed over the distance run [m² per MGT × m].
    rail_sum: Vec<[ProfileWear; 2]>,
    /// Distance run [m].
    pub distance: f64,
    /// Distance at which this trajectory stops in any case [m].
    pub max_distance: f64,
    /// Added to the trajectory's own diameter where a limit depends on it
    /// (EN 15313's Sd minimum) when deciding the crossing that stops it [m]:
    /// a trajectory shared by wheels of several diameters stops at the
    /// loosest limit any of them sees.
    pub limit_diameter_shift: f64,
    /// No further steps: a limit crossed, the distance or the step count
    /// reached, or the trajectory stopped by an error.
    pub done: bool,
    /// What stopped the trajectory before its end, if something did: its
    /// wheels no longer make contact, a pass derailed before the end of
    /// its section or diverged. The steps before it stand.
    pub failure: Option<Error>,
}

/// All a trajectory carries from one wear step to the next (what a
/// checkpoint holds): its current profiles as points, the worn area, the
/// step records, the rail wear so far, its stopping state. The start
/// profiles come from the loop again, and no random state is carried (the
/// passes' irregularities come from fixed seeds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryState {
    /// The current profiles (left, right): name and points (y, z) [m].
    pub profiles: [(String, Vec<(f64, f64)>); 2],
    /// Area worn from the start so far on each wheel [m² per node].
    pub worn_area: [ProfileWear; 2],
    /// Every step, the start first.
    pub steps: Vec<StepRecord>,
    /// The first limit crossed.
    pub forecast: Option<Forecast>,
    /// Passes run.
    pub passes: usize,
    /// Derailment notes of passes.
    pub warnings: Vec<String>,
    /// Rail wear of each section summed over the distance run [m² per MGT × m].
    pub rail_sum: Vec<[ProfileWear; 2]>,
    /// Distance run [m].
    pub distance: f64,
    /// Distance at which it stops in any case [m].
    pub max_distance: f64,
    /// Diameter shift of the stopping limit [m].
    pub limit_diameter_shift: f64,
    /// No further steps.
    pub done: bool,
    /// What stopped it before its end, in words.
    pub failure: Option<String>,
}

impl Trajectory {
    /// Its state now.
    pub fn state(&self) -> TrajectoryState {
        TrajectoryState {
            profiles: self
                .profiles
                .clone()
                .map(|p| (p.name().to_string(), p.points().to_vec())),
            worn_area: self.worn_area.clone(),
            steps: self.steps.clone(),
            forecast: self.forecast.clone(),
            passes: self.passes,
            warnings: self.warnings.clone(),
            rail_sum: self.rail_sum.clone(),
            distance: self.distance,
            max_distance: self.max_distance,
            limit_diameter_shift: self.limit_diameter_shift,
            done: self.done,
            failure: self.failure.as_ref().map(ToString::to_string),
        }
    }

    /// This trajectory (fresh from its start) carried on to `state`: the
    /// same trajectory as the one `state` was taken of.
    pub fn restore(&mut self, state: TrajectoryState) -> Result<()> {
        let kind = self.start[0].kind();
        let [(l, lp), (r, rp)] = state.profiles;
        self.profiles = [Profile::new(l, kind, &lp)?, Profile::new(r, kind, &rp)?];
        for (side, w) in state.worn_area.iter().enumerate() {
            if w.grid != self.worn_area[side].grid {
                return Err(Error::Simulation(format!(
                    "a checkpoint's wear grid ({} nodes from {} m) is not the trajectory's ({} from {} m)",
                    w.grid.n, w.grid.y0, self.worn_area[side].grid.n, self.worn_area[side].grid.y0
                )));
            }
        }
        self.worn_area = state.worn_area;
        self.steps = state.steps;
        self.forecast = state.forecast;
        self.passes = state.passes;
        self.warnings = state.warnings;
        self.rail_sum = state.rail_sum;
        self.distance = state.distance;
        self.max_distance = state.max_distance;
        self.limit_diameter_shift = state.limit_diameter_shift;
        self.done = state.done;
        self.failure = state.failure.map(Error::Restored);
        Ok(())
    }
}

impl WearLoop {
    /// Prepares the loop of `vehicle`'s wheels (its built-in profile) on `route` and `track`.
    pub fn new(
        vehicle: &Vehicle,
        route: &Route,
        track: Track,
        params: LoopParameters,
    ) -> Result<Self> {
        let design = match vehicle.wheel_profile.to_ascii_lowercase().as_str() {
            "s1002" => s1002::s1002(),
            other => {
                return Err(Error::Input {
                    file: vehicle.name.clone(),
                    line: 0,
                    field: "wheels.profile".into(),
                    message: format!("unknown wheel profile `{other}`; expected `s1002`"),
                });
            }
        };
        crate::error::check_range(
            "largest wear per step [m]",
            params.max_step_depth,
            1e-6,
            2e-3,
            "1 µm to 2 mm",
        )?;
        crate::error::check_range("wet factor [-]", params.wet_factor, 0.0, 1.0, "0 to 1")?;
        if let Some(mu) = params.flange_mu {
            crate::error::check_range("flange friction [-]", mu, 0.01, 1.0, "0.01 to 1")?;
        }
        let n = vehicle.wheelsets.len();
        let followed = match params.axle_position {
            None => (0..n).collect(),
            Some(p) if (1..=n).contains(&p) => {
                let mut w = vec![p - 1, n - p];
                w.dedup();
                w.sort_unstable();
                w
            }
            Some(p) => {
                return Err(Error::Input {
                    file: vehicle.name.clone(),
                    line: 0,
                    field: "axle_position".into(),
                    message: format!("{p}; expected 1 to {n} (the vehicle has {n} wheelsets)"),
                });
            }
        };
        let vehicles = route
            .loads
            .iter()
            .map(|&(state, share)| Ok((vehicle.in_state(state)?, share)))
            .collect::<Result<Vec<_>>>()?;
        let grid = LateralGrid::covering(&design, GRID_STEP);
        let mean_mass = vehicles.iter().map(|(v, share)| share * v.mass()).sum();
        let alignments = route
            .sections
            .iter()
            .map(|sec| {
                sec.irregularities
                    .map(|(class, seed)| PassSetup::alignment_for(&sec.layout, class, seed))
                    .transpose()
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            route: route.clone(),
            vehicles,
            mean_mass,
            followed,
            alignments,
            track,
            design: resampled(&design, &grid)?,
            params,
            backend: Arc::new(CpuBackend),
        })
    }

    /// The loop with its passes run on `backend` (the CPU by default).
    pub fn with_backend(mut self, backend: Arc<dyn Backend>) -> Self {
        self.backend = backend;
        self
    }

    /// The design wheel resampled on the wear grid.
    pub fn design(&self) -> &Profile {
        &self.design
    }

    /// The route.
    pub fn route(&self) -> &Route {
        &self.route
    }

    /// How the loop runs.
    pub fn params(&self) -> &LoopParameters {
        &self.params
    }

    /// Gross mass of the vehicle, the mean over the route's load states [kg].
    pub fn mean_mass(&self) -> f64 {
        self.mean_mass
    }

    /// The vehicle's new wheel diameter at the taping line [m].
    pub fn design_diameter(&self) -> f64 {
        2.0 * self.vehicles[0].0.wheel_radius
    }

    /// The wheelsets (0-based, leading first) whose wear the loop follows,
    /// and how many the vehicle has.
    pub fn followed_wheelsets(&self) -> (&[usize], usize) {
        (&self.followed, self.vehicles[0].0.wheelsets.len())
    }

    fn grid(&self) -> LateralGrid {
        LateralGrid::covering(&self.design, GRID_STEP)
    }

    /// A pass's parameters on section `sec`: its speed and friction (the
    /// loop's flange friction where set), the loop's law and creep law,
    /// wear deferred to the backend unless it solves samples inline.
    fn pass_parameters(&self, sec: &RouteSection, inline: bool) -> PassParameters {
        let mut friction = sec.friction;
        if let Some(mu) = self.params.flange_mu {
            friction.flange = mu;
        }
        let mut p = PassParameters::new(sec.speed, friction);
        p.wear_law = self.params.law;
        p.creep = self.params.creep;
        p.defer_wear = !inline;
        p.fastsim_reuse = self.params.fastsim_reuse;
        p.wear_window = Some(WearWindow {
            from: sec.counted.0,
            to: sec.counted.1,
            wheelsets: self.followed.iter().fold(0, |m, &w| m | (1 << w)),
        });
        p
    }

    fn wheelset(&self, profiles: &[Profile; 2]) -> Wheelset {
        let v = &self.vehicles[0].0;
        Wheelset {
            left: profiles[0].clone(),
            right: profiles[1].clone(),
            flange_back_spacing: v.flange_back_spacing,
            left_radius: v.wheel_radius,
            right_radius: v.wheel_radius,
        }
    }

    /// The contact model of the wheels `profiles` (left, right) on the loop's track.
    fn contact(&self, profiles: &[Profile; 2]) -> Result<PassContact> {
        PassContact::build(&self.wheelset(profiles), &self.track)
    }

    /// Equivalent conicity of the wheels `profiles` on the loop's track at
    /// 3 mm amplitude (EN 15302), from the contact model's Δr, and the
    /// linear critical speed on them, the least over the load states
    /// (infinite where stable up to 150 m/s) [m/s]; `None` where Δr does
    /// not centre the wheelset.
    fn stability(&self, contact: &PassContact) -> (Option<f64>, Option<f64>) {
        let ws = KinematicWheelset {
            r0: self.vehicles[0].0.wheel_radius,
            ..KinematicWheelset::default()
        };
        let conicity = equivalent_conicity(contact.delta_r(), CONICITY_AMPLITUDE, ws)
            .ok()
            .map(|c| c.conicity);
        let critical = conicity.and_then(|_| {
            self.vehicles
                .iter()
                .map(|(v, _)| {
                    let linear = LinearContact::from_contact(
                        contact,
                        v.static_wheel_load(),
                        CONICITY_AMPLITUDE,
                    )
                    .ok()?;
                    let vc = LinearVehicle::new(v, linear)
                        .ok()?
                        .critical_speed(1.0, CRITICAL_SPEED_RANGE, 1.0)
                        .ok()?;
                    Some(vc.unwrap_or(f64::INFINITY))
                })
                .try_fold(f64::INFINITY, |a, v| v.map(|v| a.min(v)))
        });
        (conicity, critical)
    }

    /// Records the conicity and critical speed of `contact` (the trajectory's
    /// current wheels) on its last step, and the forecast if the critical
    /// speed has crossed its limit (which ends the trajectory like any limit).
    fn record_stability(&self, t: &mut Trajectory, contact: &PassContact) {
        let (conicity, critical) = self.stability(contact);
        let last = t.steps.last_mut().expect("a start record");
        last.conicity = conicity;
        last.critical_speed = critical;
        if t.forecast.is_none() && self.params.limits.critical_speed_factor.is_some() {
            t.forecast = self.forecast(&t.steps, t.limit_diameter_shift);
            if t.forecast.is_some() && self.params.until_limit {
                t.done = true;
            }
        }
    }

    /// The (section, load state) passes of one step, in that order.
    fn jobs(&self) -> Vec<(usize, usize)> {
        (0..self.route.sections.len())
            .flat_map(|i| (0..self.vehicles.len()).map(move |k| (i, k)))
            .collect()
    }

    /// The step's pass setups on `contact`, in the order of [`Self::jobs`].
    fn setups<'s>(&'s self, contact: &PassContact) -> Vec<PassSetup<'s>> {
        self.jobs()
            .par_iter()
            .map(|&(i, k)| {
                let sec = &self.route.sections[i];
                let setup = PassSetup::with_contact(&self.vehicles[k].0, &sec.layout, contact);
                match &self.alignments[i] {
                    Some(a) => setup.with_alignment(a.clone()),
                    None => setup,
                }
            })
            .collect()
    }

    /// Runs the route's passes on the wheels `profiles` (left, right) on
    /// the loop's backend and collects their wear per metre travelled.
    pub fn route_wear(&self, profiles: &[Profile; 2]) -> Result<RouteWear> {
        let contact = self.contact(profiles)?;
        let setups = self.setups(&contact);
        let inline = self.backend.solves_inline();
        let batch = PassBatch {
            passes: self
                .jobs()
                .iter()
                .zip(&setups)
                .map(|(&(i, _), s)| (s, self.pass_parameters(&self.route.sections[i], inline)))
                .collect(),
        };
        let mut passes = self.backend.integrate_pass(&batch)?;
        let (grid, law, reuse) = self.wear_solve();
        solve_wear_samples(self.backend.as_ref(), &mut passes, grid, law, reuse)?;
        self.collect_wear(self.backend.as_ref(), profiles, passes)
    }

    /// The FASTSIM grid, wear law and strip reuse of the loop's wear samples.
    fn wear_solve(&self) -> (FastsimParameters, WearLaw, Option<f64>) {
        let grid = self
            .route
            .sections
            .first()
            .map_or(FastsimParameters::default(), |s| {
                self.pass_parameters(s, true).wear_grid
            });
        (grid, self.params.law, self.params.fastsim_reuse)
    }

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
        let jobs = self.jobs();
        let wheel_grid = self.grid();
        let rail_grids = [
            LateralGrid::covering(&self.track.left, GRID_STEP),
            LateralGrid::covering(&self.track.right, GRID_STEP),
        ];
        // Per pass: the derailment check, the samples that count and the distance each stands for.
        let counted: Vec<(Vec<&WearSample>, f64, Option<String>)> = jobs
            .par_iter()
            .zip(&passes)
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
                Ok((samples, dx, warning))
            })
            .collect::<Result<_>>()?;
        let surfaces = WearSurfaces {
            wheel_heights: [Heights::new(&profiles[0]), Heights::new(&profiles[1])],
            rail_heights: [
                Heights::new(&self.track.left),
                Heights::new(&self.track.right),
            ],
            wheel_grid: wheel_grid.clone(),
            rail_grids: rail_grids.clone(),
        };
        let (samples, warnings): (Vec<_>, Vec<_>) = counted
            .into_iter()
            .map(|(samples, dx, warning)| ((samples, dx), warning))
            .unzip();
        let batch = WearBatch {
            surfaces: &surfaces,
            passes: samples,
        };
        let grids = backend.distribute_wear(&batch)?;
        let n = self.followed.len() as f64;
        let results: Vec<PassWear> = batch
            .passes
            .iter()
            .zip(warnings)
            .zip(grids)
            .zip(&jobs)
            .map(|((((samples, dx), warning), grids), &(i, _))| {
                let (lo, hi) = self.route.sections[i].counted;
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
                PassWear {
                    wheels,
                    mass,
                    rails,
                    warning,
                }
            })
            .collect();
        let mut out = RouteWear {
            wheels: [
                ProfileWear::new(wheel_grid.clone()),
                ProfileWear::new(wheel_grid),
            ],
            wheel_mass: [0.0; 2],
            rails: Vec::new(),
            passes: jobs.len(),
            warnings: Vec::new(),
        };
        // Vehicle passages per MGT of this traffic: 1e9 kg over the mean gross mass.
        let passages_per_mgt = 1e9 / self.mean_mass;
        for (i, sec) in self.route.sections.iter().enumerate() {
            let mut rails = [
                ProfileWear::new(rail_grids[0].clone()),
                ProfileWear::new(rail_grids[1].clone()),
            ];
            for (k, (_, load_share)) in self.vehicles.iter().enumerate() {
                let r = &results[i * self.vehicles.len() + k];
                let w = sec.share * load_share;
                for side in 0..2 {
                    out.wheels[side].add_scaled(&r.wheels[side], w);
                    out.wheel_mass[side] += w * r.mass[side];
                    rails[side].add_scaled(&r.rails[side], load_share * passages_per_mgt);
                }
                out.warnings.extend(r.warning.clone());
            }
            out.rails.push(rails);
        }
        Ok(out)
    }

    /// The gauges of a wheel worn by `wear` into `profile`.
    fn gauges(&self, profile: &Profile, wear: &ProfileWear) -> Result<WheelGauges> {
        let m = measure(profile)?;
        let r0 = self.vehicles[0].0.wheel_radius;
        let z0 = profile.z_at(0.0).unwrap_or(0.0);
        let depth = wear.depth();
        let normal = wear.normal_depth(profile);
        let grid = &wear.grid;
        let at = |y: f64| {
            depth[((y - grid.y0) / grid.step)
                .round()
                .clamp(0.0, (grid.n - 1) as f64) as usize]
        };
        let (mut flange, mut tread) = (0.0f64, 0.0f64);
        for i in 0..grid.n {
            let y = grid.y(i);
            if y < FLANGE_FROM {
                flange = flange.max(normal[i]);
            } else if y <= TREAD_BAND.1 {
                tread = tread.max(depth[i]);
            }
        }
        Ok(WheelGauges {
            sd: m.sd,
            sh: m.sh,
            qr: m.qr,
            diameter: 2.0 * (r0 + z0),
            flange_depth: flange,
            hollow_depth: (tread - at(TREAD_BAND.0).min(at(TREAD_BAND.1))).max(0.0),
        })
    }

    fn gross_mtkm(&self, distance: f64) -> f64 {
        distance / 1e3 * self.mean_mass / 1e3 / 1e6
    }

    /// The record of the wheels `profiles`, worn by `wear` from the trajectory's start.
    fn record(
        &self,
        step: usize,
        distance: f64,
        passes: usize,
        profiles: &[Profile; 2],
        wear: &[ProfileWear; 2],
    ) -> Result<StepRecord> {
        let wheels = [
            self.gauges(&profiles[0], &wear[0])?,
            self.gauges(&profiles[1], &wear[1])?,
        ];
        let worst_normal = (0..2)
            .map(|s| {
                wear[s]
                    .normal_depth(&profiles[s])
                    .into_iter()
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        Ok(StepRecord {
            step,
            distance,
            gross_mtkm: self.gross_mtkm(distance),
            max_depth: wheels[0]
                .flange_depth
                .max(wheels[1].flange_depth)
                .max(worst_normal),
            wheels,
            passes,
            cut: [
                reprofiling_cut(&self.design, &profiles[0]),
                reprofiling_cut(&self.design, &profiles[1]),
            ],
            conicity: None,
            critical_speed: None,
            line_speed: self.line_speed(),
        })
    }

    /// The route's line speed: its fastest section's [m/s].
    fn line_speed(&self) -> f64 {
        self.route
            .sections
            .iter()
            .map(|s| s.speed)
            .fold(0.0, f64::max)
    }

    /// A trajectory from the design wheels, stopping at the loop's limits and distance.
    pub fn trajectory(&self) -> Result<Trajectory> {
        self.trajectory_from([self.design.clone(), self.design.clone()])
    }

    /// A trajectory from the wheels `start` (left, right; e.g. measured
    /// worn profiles), resampled on the wear grid of the design.
    pub fn trajectory_from(&self, start: [Profile; 2]) -> Result<Trajectory> {
        let grid = self.grid();
        let start = [resampled(&start[0], &grid)?, resampled(&start[1], &grid)?];
        let worn_area = [ProfileWear::new(grid.clone()), ProfileWear::new(grid)];
        let first = self.record(0, 0.0, 0, &start, &worn_area)?;
        Ok(Trajectory {
            profiles: start.clone(),
            start,
            worn_area,
            steps: vec![first],
            forecast: None,
            passes: 0,
            warnings: Vec::new(),
            rail_sum: Vec::new(),
            distance: 0.0,
            max_distance: self.params.max_distance,
            limit_diameter_shift: 0.0,
            done: false,
            failure: None,
        })
    }

    /// Applies one step's route wear to `t`: the step length from the
    /// fastest wear, the profiles, the record and the limit check. Returns
    /// the new record.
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
        let step = (self.params.max_step_depth / fastest).min(t.max_distance - t.distance);
        for (i, rails) in wear.rails.iter().enumerate() {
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
            t.worn_area[side].add_scaled(&rates[side], step);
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
        t.done = (t.forecast.is_some() && self.params.until_limit)
            || t.distance >= t.max_distance
            || t.steps.len() > self.params.max_steps;
        Ok(())
    }

    /// Runs one trajectory from the design wheels on the loop's backend;
    /// `on_step` sees each step's record and profiles as soon as they are
    /// complete — when the next step has built the contact model that
    /// gives the record its conicity and critical speed — to write them
    /// out: a long run keeps what it finished.
    pub fn run(
        &self,
        mut on_step: impl FnMut(&StepRecord, &[Profile; 2]) -> Result<()>,
    ) -> Result<Evolution> {
        let mut t = self.trajectory()?;
        let mut pending = Some((0, t.profiles.clone()));
        while !t.done {
            advance(&mut [(self, &mut t)], self.backend.as_ref())?;
            if let Some((k, profiles)) = pending.take() {
                on_step(&t.steps[k], &profiles)?;
                if t.steps.len() > k + 1 {
                    pending = Some((t.steps.len() - 1, t.profiles.clone()));
                }
            }
            if let Some(e) = t.failure.take() {
                if let Some((k, profiles)) = pending.take() {
                    on_step(&t.steps[k], &profiles)?;
                }
                return Err(e);
            }
        }
        if let Some((k, profiles)) = pending {
            on_step(&t.steps[k], &profiles)?;
        }
        Ok(self.evolution(t))
    }

    /// The outcome of a finished trajectory.
    pub fn evolution(&self, t: Trajectory) -> Evolution {
        Evolution {
            rails: self.rail_report(&t.rail_sum, t.distance),
            steps: t.steps,
            forecast: t.forecast,
            passes: t.passes,
            warnings: t.warnings,
        }
    }

    /// The first limit crossed along `steps`, its Sd minimum read at each
    /// step's diameter plus `shift` [m].
    pub fn forecast(&self, steps: &[StepRecord], shift: f64) -> Option<Forecast> {
        let c = first_crossing(steps, &self.params.limits, 0.0, shift)?;
        let years = c.distance / self.route.annual_distance;
        let date = self.route.service_start.as_deref().and_then(|d| {
            let start = chrono::NaiveDate::parse_from_str(d, "%Y-%m-%d").ok()?;
            let days = (years * 365.25).round() as u64;
            start
                .checked_add_days(chrono::Days::new(days))
                .map(|d| d.to_string())
        });
        Some(Forecast {
            distance: c.distance,
            gross_mtkm: self.gross_mtkm(c.distance),
            years,
            date,
            limit: c.limit,
            side: Side::BOTH[c.side],
            description: c.limit.describe(&self.params.limits, c.diameter + shift),
            cut: c.cut,
            reprofilings_left: reprofilings_left(c.cut, self.params.limits.diameter_allowance),
        })
    }

    /// Rail wear per MGT of each section, the mean over `distance` [m] run.
    pub fn rail_report(&self, sums: &[[ProfileWear; 2]], distance: f64) -> Vec<RailWear> {
        let rails = [&self.track.left, &self.track.right];
        self.route
            .sections
            .iter()
            .zip(sums)
            .map(|(sec, sum)| {
                let (mut side_wear, mut top_wear) = ([0.0; 2], [0.0; 2]);
                for s in 0..2 {
                    let mean = ProfileWear {
                        grid: sum[s].grid.clone(),
                        area: sum[s]
                            .area
                            .iter()
                            .map(|a| a / distance.max(f64::MIN_POSITIVE))
                            .collect(),
                    };
                    let normal = mean.normal_depth(rails[s]);
                    for (i, d) in normal.iter().enumerate() {
                        let slope = rails[s]
                            .spline()
                            .at_y(mean.grid.y(i))
                            .map_or(0.0, |p| p.slope());
                        if slope.abs() > GAUGE_FACE_SLOPE {
                            side_wear[s] = f64::max(side_wear[s], *d);
                        } else {
                            top_wear[s] = f64::max(top_wear[s], *d);
                        }
                    }
                }
                let worst = side_wear[0].max(side_wear[1]);
                let mgt = if worst > 0.0 {
                    self.params.rail_side_wear_limit / worst
                } else {
                    f64::INFINITY
                };
                RailWear {
                    section: sec.name.clone(),
                    radius: sec.radius,
                    high_rail: sec.direction.map(|d| match d {
                        crate::track::Direction::Right => Side::Left,
                        crate::track::Direction::Left => Side::Right,
                    }),
                    side_wear_per_mgt: side_wear,
                    top_wear_per_mgt: top_wear,
                    mgt_to_limit: mgt,
                    years_to_limit: mgt / self.route.annual_traffic_mgt,
                }
            })
            .collect()
    }
}

impl Trajectory {
    fn stop_with(&mut self, e: Error) {
        self.done = true;
        self.failure = Some(e);
    }

    /// The current profiles (left, right).
    pub fn profiles(&self) -> &[Profile; 2] {
        &self.profiles
    }

    /// Each section's rail wear summed over the distance run, left and
    /// right rail [m² per MGT × m]: divided by the distance, the mean rail
    /// wear per MGT of this trajectory's traffic.
    pub fn rail_sums(&self) -> &[[ProfileWear; 2]] {
        &self.rail_sum
    }
}

/// A limit crossed along a trajectory, interpolated between two steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Distance along the trajectory [m].
    pub distance: f64,
    /// The limit.
    pub limit: Limit,
    /// The wheel (0 left, 1 right).
    pub side: usize,
    /// Radial cut restoring the design on both wheels there [m].
    pub cut: f64,
    /// The trajectory's wheel diameter there (the smaller wheel) [m].
    pub diameter: f64,
}

/// The first limit of `limits` crossed along `steps` beyond distance
/// `from` [m], with the Sd minimum read at each step's diameter plus
/// `shift` [m] (a wheel of another diameter on the same trajectory);
/// linear between steps. A limit already crossed before `from` is crossed
/// at `from` (a wheel that is overdue), with the cut where it was crossed.
pub fn first_crossing(
    steps: &[StepRecord],
    limits: &Limits,
    from: f64,
    shift: f64,
) -> Option<Crossing> {
    let first = crossing_after(steps, limits, 0.0, shift)?;
    if first.distance >= from {
        return crossing_after(steps, limits, from, shift);
    }
    Some(Crossing {
        distance: from,
        ..first
    })
}

fn crossing_after(
    steps: &[StepRecord],
    limits: &Limits,
    from: f64,
    shift: f64,
) -> Option<Crossing> {
    let margins = |r: &StepRecord, side: usize| {
        let w = &r.wheels[side];
        limits.margins(
            w.sd,
            w.sh,
            w.qr,
            w.diameter + shift,
            r.critical_speed,
            r.line_speed,
        )
    };
    let lerp = |a: &StepRecord, b: &StepRecord, x: f64, f: &dyn Fn(&StepRecord) -> f64| {
        let t = if b.distance > a.distance {
            ((x - a.distance) / (b.distance - a.distance)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        f(a) + t * (f(b) - f(a))
    };
    for w in steps.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if b.distance <= from {
            continue;
        }
        let mut first: Option<(f64, Limit, usize)> = None;
        for side in 0..2 {
            for (&(limit, fa), &(_, fb)) in margins(a, side).iter().zip(&margins(b, side)) {
                if fb <= 0.0 {
                    let x = crossing(a.distance, fa, b.distance, fb).max(from);
                    if first.is_none_or(|f| x < f.0) {
                        first = Some((x, limit, side));
                    }
                }
            }
        }
        if let Some((x, limit, side)) = first {
            return Some(Crossing {
                distance: x,
                limit,
                side,
                cut: lerp(a, b, x, &|r| r.cut[0].max(r.cut[1])),
                diameter: lerp(a, b, x, &|r| r.wheels[0].diameter.min(r.wheels[1].diameter)),
            });
        }
    }
    None
}

/// Moves every unfinished trajectory of `items` (each with its loop) by one
/// wear step, all their passes in one backend batch and all their wear
/// samples in one FASTSIM batch; each keeps its own step length and stops
/// at its own limit. A trajectory's step does not depend on the others in
/// the batch (bit-identical on the CPU). The loops must share their wear
/// law, FASTSIM grid and reuse. The stages: the contact models, the
/// passes, their wear samples' FASTSIM, the wear on each trajectory's
/// surfaces, the steps.
pub fn advance(items: &mut [(&WearLoop, &mut Trajectory)], backend: &dyn Backend) -> Result<()> {
    let active: Vec<usize> = (0..items.len()).filter(|&i| !items[i].1.done).collect();
    if active.is_empty() {
        return Ok(());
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
    let wears = route_wears(items, solved, backend);
    apply_wears(items, wears);
    Ok(())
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

/// Stage 1: the contact model of each `active` trajectory's current
/// wheels (and the conicity it records); a trajectory whose wheels no
/// longer make contact stops there. Returns the trajectories that go on
/// and their models.
fn contact_models(
    items: &mut [(&WearLoop, &mut Trajectory)],
    active: &[usize],
) -> (Vec<usize>, Vec<PassContact>) {
    let built: Vec<Result<PassContact>> = active
        .par_iter()
        .map(|&i| items[i].0.contact(&items[i].1.profiles))
        .collect();
    let mut ready = Vec::with_capacity(active.len());
    let mut contacts = Vec::with_capacity(active.len());
    for (&i, c) in active.iter().zip(built) {
        match c {
            Ok(c) => {
                let (wl, t) = &mut items[i];
                wl.record_stability(t, &c);
                // A critical speed below its limit ends the trajectory here.
                if !t.done {
                    ready.push(i);
                    contacts.push(c);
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
    let batch_of = |k: usize| {
        let wl = loops[k];
        wl.jobs()
            .into_iter()
            .zip(&setups[k])
            .map(move |((sec, _), s)| (s, wl.pass_parameters(&wl.route.sections[sec], inline)))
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
/// wear per metre from its solved passes, laid onto its own surfaces.
fn route_wears(
    items: &[(&WearLoop, &mut Trajectory)],
    solved: Vec<(usize, Vec<PassResult>)>,
    backend: &dyn Backend,
) -> Vec<(usize, Result<RouteWear>)> {
    solved
        .into_par_iter()
        .map(|(i, passes)| {
            (
                i,
                items[i]
                    .0
                    .collect_wear(backend, &items[i].1.profiles, passes),
            )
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

/// Volume removed from a wheel of radius `r0` [m] by `wear` [m³]: each
/// cell's area swept round its circle.
pub fn removed_volume(profile: &Profile, wear: &ProfileWear, r0: f64) -> f64 {
    wear.area
        .iter()
        .enumerate()
        .map(|(i, a)| {
            a * 2.0 * std::f64::consts::PI * (r0 + profile.z_at(wear.grid.y(i)).unwrap_or(0.0))
        })
        .sum()
}
