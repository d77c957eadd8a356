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
//! linearly between steps. The wheels run on the rails as laid, or on
//! each section's own (worn) rails where the loop is given them
//! ([`WearLoop::with_section_rails`], [`crate::fleet::rail_loop`]); the
//! rail wear of each curve is reported per MGT, averaged over the wheel's life.
//!
//! A [`WearLoop`] holds what is fixed (vehicle, route, track, design,
//! parameters; this file); a [`Trajectory`] is one wear history under it,
//! from the design or from a measured profile (`trajectory.rs`).
//! [`advance`] moves any number of trajectories, of any loops, by one step
//! in one batch on the backend the caller passes, as named stages
//! (`step.rs`): the fleet forecast runs its trajectories in lockstep with
//! it, and [`WearLoop::run`] is the same call with one trajectory. Each
//! step's wheels are measured and their limits found in `gauges.rs`; the
//! rails' wear per MGT is reported in `rails.rs`.

mod gauges;
mod members;
mod patches;
mod rails;
mod replay;
mod settings;
mod step;
mod trajectory;

pub use gauges::{
    Crossing, Forecast, StepRecord, WheelGauges, first_crossing, removed_volume, stretched,
};
pub use members::{MAX_MEMBERS, Members, Spread, SpreadCheck, member_seed, step_factor};
pub use patches::{
    DEPARTURE, DEPARTURE_BAND, PATCH_POINT, WearPatches, departure, patch_share, reshape_samples,
};
pub use rails::RailWear;
pub use replay::{Replay, Stop};
pub use settings::{FAST_WEAR_INTERVAL, ProfileUpdate, Settings};
pub use step::{RouteWear, advance, route_wears};
pub use trajectory::{Prediction, ProfilePair, Trajectory, TrajectoryState};

use super::limits::Limits;
use super::route::{Route, RouteSection};
use crate::backend::Backend;
use crate::contact::conicity::{KinematicWheelset, equivalent_conicity};
use crate::contact::creep::CreepMethod;
use crate::contact::fastsim::FastsimParameters;
use crate::contact::geometry::{Track, Wheelset};
use crate::error::{Error, Result};
use crate::pass::{PassContact, PassParameters, PassSetup, WearWindow};
use crate::profile::{Profile, s1002};
use crate::stability::{LinearContact, LinearVehicle};
use crate::track::Alignment;
use crate::vehicle::Vehicle;
use crate::wear::distribute::{GRID_STEP, LateralGrid, ProfileWear, resampled};
use crate::wear::law::WearLaw;
use rayon::prelude::*;

/// Standard deviation of the Gaussian that smooths each step's wear [m].
pub const SMOOTHING: f64 = 1e-3;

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
    /// Distance between a pass's FASTSIM wear samples [m] (see
    /// [`crate::pass::PassParameters::wear_interval`]).
    pub wear_interval: f64,
    /// How a step's wear rate makes the next profile: from the rate on
    /// the step's start profile alone, or averaged with the rate on a
    /// predicted end profile ([`ProfileUpdate`]).
    pub update: ProfileUpdate,
    /// Each step's wear samples start at a golden-ratio fraction of their
    /// spacing further than the step before's (step n: frac(n·0.618…) ×
    /// `wear_interval`), so that consecutive steps sample the route at
    /// other places; otherwise every step samples at the same places.
    pub staggered_samples: bool,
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
    /// Factor on every wear rate, the wheels' and the rails' [-] (1: the
    /// law's own): a wear coefficient scaled, as a calibration to measured
    /// wheels scales it. A trajectory at factor k is the trajectory at 1
    /// with its distances divided by k ([`stretched`]): each step wears
    /// the same depth in 1/k of the distance.
    pub wear_scale: f64,
    /// Creep law of the dynamics.
    pub creep: CreepMethod,
    /// Wheel limits.
    pub limits: Limits,
    /// Side wear of the high rail at which it is renewed [m] (10 mm,
    /// assumed: [`super::limits::RailLimits`]).
    pub rail_side_wear_limit: f64,
    /// Most steps the loop takes.
    pub max_steps: usize,
    /// Tolerance of the wear samples' FASTSIM reuse (see
    /// [`crate::pass::PassParameters::fastsim_reuse`]); `None` solves every sample.
    pub fastsim_reuse: Option<f64>,
    /// Which normal model places the wear samples' strips (default
    /// `Auto`: the non-Hertzian patch where it departs from Hertz's
    /// ellipse; docs/models/wear.md).
    pub patches: WearPatches,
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
            wear_interval: 0.1,
            update: ProfileUpdate::Euler,
            staggered_samples: false,
            max_distance: 2e9,
            until_limit: true,
            smoothing: SMOOTHING,
            flange_mu: None,
            wet_factor: 1.0,
            wear_scale: 1.0,
            creep: CreepMethod::ShenHedrickElkins,
            limits: Limits::default(),
            rail_side_wear_limit: super::limits::RailLimits::default().side_wear,
            max_steps: 2000,
            fastsim_reuse: None,
            patches: WearPatches::Auto,
            axle_position: None,
        }
    }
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
    /// What stopped the trajectory before its end, if something did (a
    /// member's failure; a run's own failure is its error).
    pub stopped: Option<String>,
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
    /// The track as laid (new rails): the rails' wear grids, and the
    /// wheels' equivalent conicity and critical speed.
    track: Track,
    /// Each section's rails where they are not as laid (e.g. worn), by section.
    section_rails: Vec<Option<Track>>,
    /// Whether each step records the wheels' conicity and critical speed
    /// (the rails' loop, which takes no wheel steps, needs neither).
    records_stability: bool,
    design: Profile,
    params: LoopParameters,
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
        crate::error::check_range(
            "distance between wear samples [m]",
            params.wear_interval,
            0.01,
            5.0,
            "0.01 to 5 m",
        )?;
        crate::error::check_range("wet factor [-]", params.wet_factor, 0.0, 1.0, "0 to 1")?;
        crate::error::check_range(
            "wear scale [-]",
            params.wear_scale,
            1e-3,
            1e3,
            "0.001 to 1000",
        )?;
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
            section_rails: vec![None; route.sections.len()],
            records_stability: true,
            design: resampled(&design, &grid)?,
            params,
        })
    }

    /// This loop with each section's rails `rails` (by section; `None`:
    /// as laid), e.g. worn by the traffic ([`crate::fleet::rail_loop`]).
    pub fn with_section_rails(mut self, rails: Vec<Option<Track>>) -> Result<Self> {
        if rails.len() != self.route.sections.len() {
            return Err(Error::Simulation(format!(
                "route `{}` has {} sections, the rails given {}",
                self.route.name,
                self.route.sections.len(),
                rails.len()
            )));
        }
        self.section_rails = rails;
        Ok(self)
    }

    /// This loop's passes over route section `section` alone, on `track`
    /// (the section's rails, e.g. worn): what those rails see of the
    /// loop's traffic ([`crate::fleet::rail_loop`]). Its trajectories
    /// record no conicity or critical speed and have no critical-speed
    /// limit (the rails' loop takes the wear of wheels whose life the
    /// wheels' loop decides).
    pub fn on_section_rails(&self, section: usize, track: Track) -> Self {
        let mut route = self.route.clone();
        route.sections = vec![route.sections[section].clone()];
        let mut params = self.params.clone();
        params.limits.critical_speed_factor = None;
        Self {
            route,
            vehicles: self.vehicles.clone(),
            mean_mass: self.mean_mass,
            followed: self.followed.clone(),
            alignments: vec![self.alignments[section].clone()],
            track,
            section_rails: vec![None],
            records_stability: false,
            design: self.design.clone(),
            params,
        }
    }

    /// The track as laid.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// The distinct tracks the sections run on, the laid one first, and
    /// each section's index into them.
    fn tracks(&self) -> (Vec<&Track>, Vec<usize>) {
        let mut tracks = vec![&self.track];
        let of = self
            .section_rails
            .iter()
            .map(|r| match r {
                Some(t) => {
                    tracks.push(t);
                    tracks.len() - 1
                }
                None => 0,
            })
            .collect();
        (tracks, of)
    }

    /// The rails of section `i`.
    fn section_track(&self, i: usize) -> &Track {
        self.section_rails[i].as_ref().unwrap_or(&self.track)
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
        p.wear_interval = self.params.wear_interval;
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

    /// Where the wear samples of a trajectory's wear step `step` (0: its
    /// first) start past the vehicle's start [m]: 0, or with staggered
    /// samples frac(step·(√5 − 1)/2) of their spacing. The golden ratio's
    /// fractions fill the spacing evenly in any run of consecutive steps
    /// (Weyl's equidistribution): five steps at 0.5 m sample the route
    /// about as densely as one at 0.1 m, and the profile changes little
    /// in five steps.
    fn sample_offset(&self, step: usize) -> f64 {
        if !self.params.staggered_samples {
            return 0.0;
        }
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        (step as f64 * golden).fract() * self.params.wear_interval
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

    /// The contact model of the wheels `profiles` (left, right) on the loop's track as laid.
    fn contact(&self, profiles: &[Profile; 2]) -> Result<PassContact> {
        PassContact::build(&self.wheelset(profiles), &self.track)
    }

    /// The contact models of the wheels `profiles` on each of the
    /// sections' distinct tracks ([`Self::tracks`]), the laid one first.
    fn contacts(&self, profiles: &[Profile; 2]) -> Result<Vec<PassContact>> {
        let wheelset = self.wheelset(profiles);
        self.tracks()
            .0
            .par_iter()
            .map(|t| PassContact::build(&wheelset, t))
            .collect()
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
    /// speed has crossed its limit (which ends the trajectory like any
    /// limit); nothing where the loop records no stability.
    fn record_stability(&self, t: &mut Trajectory, contact: &PassContact) {
        if !self.records_stability {
            return;
        }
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

    /// The step's pass setups on `contacts` (one per distinct track,
    /// [`Self::contacts`]), in the order of [`Self::jobs`].
    fn setups<'s>(&'s self, contacts: &[PassContact]) -> Vec<PassSetup<'s>> {
        let of = self.tracks().1;
        self.jobs()
            .par_iter()
            .map(|&(i, k)| {
                let sec = &self.route.sections[i];
                let setup =
                    PassSetup::with_contact(&self.vehicles[k].0, &sec.layout, &contacts[of[i]]);
                match &self.alignments[i] {
                    Some(a) => setup.with_alignment(a.clone()),
                    None => setup,
                }
            })
            .collect()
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
            predicted: None,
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

    /// Everything that determines trajectory `t`'s steps, in words: the
    /// route (its sections and their irregularity seeds), the vehicle in
    /// each load state, the track, the design wheel, every loop
    /// parameter, the trajectory's start profiles (their points: a
    /// measured profile's name is the path it was read from, and a fleet
    /// folder moved or copied elsewhere starts from the same wheels) — all
    /// but where it stops (its stopping distance and its limits' diameter
    /// shift), which sets how many of the same steps it takes, not the
    /// steps ([`Self::replay`], [`crate::fleet::cache`]). Floats are
    /// written exactly (Rust's shortest round-trip form).
    pub fn fingerprint(&self, t: &Trajectory) -> String {
        let start = t.start.each_ref().map(|p| (p.kind(), p.points()));
        format!(
            "{:?}",
            (
                &self.route,
                &self.vehicles,
                &self.followed,
                &self.track,
                &self.section_rails,
                &self.design,
                &self.params,
                start,
            )
        )
    }

    /// Runs one trajectory from the design wheels on `backend`;
    /// `on_step` sees each step's record and profiles as soon as they are
    /// complete — when the next step has built the contact model that
    /// gives the record its conicity and critical speed — to write them
    /// out: a long run keeps what it finished.
    pub fn run(
        &self,
        backend: &dyn Backend,
        mut on_step: impl FnMut(&StepRecord, &[Profile; 2]) -> Result<()>,
    ) -> Result<Evolution> {
        let mut evolutions =
            run_members(std::slice::from_ref(self), backend, |_, r, p| on_step(r, p))?;
        Ok(evolutions.remove(0))
    }

    /// The outcome of a finished trajectory.
    /// The outcome of a finished trajectory.
    pub fn evolution(&self, t: Trajectory) -> Evolution {
        Evolution {
            rails: self.rail_report(&t.rail_sum, t.distance),
            steps: t.steps,
            forecast: t.forecast,
            passes: t.passes,
            warnings: t.warnings,
            stopped: t.failure.map(|e| e.to_string()),
        }
    }
}

/// Runs one trajectory from the design wheels of each of `loops` (the
/// members of one run, [`Members::loops`]) in lockstep on `backend`, one
/// batch per step; `on_step` sees each member's step record and profiles
/// as soon as they are complete (see [`WearLoop::run`]). A failure of
/// member 0 (a pass derailed before its section's end, wheels out of
/// contact) is the run's error; another member's ends that member, its
/// [`Evolution::stopped`] saying why.
pub fn run_members(
    loops: &[WearLoop],
    backend: &dyn Backend,
    mut on_step: impl FnMut(usize, &StepRecord, &[Profile; 2]) -> Result<()>,
) -> Result<Vec<Evolution>> {
    let mut ts = loops
        .iter()
        .map(WearLoop::trajectory)
        .collect::<Result<Vec<_>>>()?;
    let mut pending: Vec<Option<(usize, [Profile; 2])>> =
        ts.iter().map(|t| Some((0, t.profiles.clone()))).collect();
    while ts.iter().any(|t| !t.done) {
        let mut items: Vec<(&WearLoop, &mut Trajectory)> =
            loops.iter().zip(ts.iter_mut()).collect();
        advance(&mut items, backend)?;
        for (m, t) in ts.iter_mut().enumerate() {
            if let Some((k, profiles)) = pending[m].take() {
                on_step(m, &t.steps[k], &profiles)?;
                if t.steps.len() > k + 1 {
                    pending[m] = Some((t.steps.len() - 1, t.profiles.clone()));
                }
            }
            if t.failure.is_some() {
                if let Some((k, profiles)) = pending[m].take() {
                    on_step(m, &t.steps[k], &profiles)?;
                }
                if m == 0 {
                    return Err(t.failure.take().expect("a failure"));
                }
            }
        }
    }
    for (m, p) in pending.into_iter().enumerate() {
        if let Some((k, profiles)) = p {
            on_step(m, &ts[m].steps[k], &profiles)?;
        }
    }
    Ok(loops
        .iter()
        .zip(ts)
        .map(|(wl, t)| wl.evolution(t))
        .collect())
}
