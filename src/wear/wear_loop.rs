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

use super::distribute::{GRID_STEP, Heights, LateralGrid, ProfileWear, resampled, worn};
use super::law::WearLaw;
use super::limits::{Limit, Limits, crossing, reprofiling_cut, reprofilings_left};
use super::route::{Route, RouteSection};
use crate::backend::distribute::{PassWearGrids, WearBatch, WearSurfaces};
use crate::backend::{Backend, CpuBackend, PassBatch, solve_wear_samples};
use crate::contact::Side;
use crate::contact::creep::CreepMethod;
use crate::contact::fastsim::FastsimParameters;
use crate::contact::geometry::{Track, Wheelset};
use crate::error::{Error, Result};
use crate::pass::{PassParameters, PassResult, PassSetup, WearSample, WheelsetContact};
use crate::profile::measure::measure;
use crate::profile::{Profile, s1002};
use crate::vehicle::Vehicle;
use rayon::prelude::*;
use std::sync::Arc;

/// Standard deviation of the Gaussian that smooths each step's wear [m].
pub const SMOOTHING: f64 = 1e-3;
/// Tread band of the hollow-depth reading [m] (wheel frame).
const TREAD_BAND: (f64, f64) = (-0.020, 0.040);
/// The flange lies beyond this lateral position [m] (wheel frame).
const FLANGE_FROM: f64 = -0.020;
/// Steepness of the rail surface beyond which its wear counts as side wear (45°).
const GAUGE_FACE_SLOPE: f64 = 1.0;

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
        }
    }
}

/// Gauges of one wheel after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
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
#[derive(Debug, Clone, PartialEq)]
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
}

/// When and why the wheelset is due for reprofiling.
#[derive(Debug, Clone, PartialEq)]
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

/// One wheelset type on one route.
pub struct WearLoop<'a> {
    route: &'a Route,
    /// The vehicle in each of the route's load states, with the state's share.
    vehicles: Vec<(Vehicle, f64)>,
    /// Gross mass of the vehicle, mean over the load states by share [kg].
    mean_mass: f64,
    track: Track,
    design: Profile,
    params: LoopParameters,
    /// Where the wear samples' FASTSIM runs.
    backend: Arc<dyn Backend>,
}

impl<'a> WearLoop<'a> {
    /// Prepares the loop of `vehicle`'s wheels (its built-in profile) on `route` and `track`.
    pub fn new(
        vehicle: &Vehicle,
        route: &'a Route,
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
        let vehicles = route
            .loads
            .iter()
            .map(|&(state, share)| Ok((vehicle.in_state(state)?, share)))
            .collect::<Result<Vec<_>>>()?;
        let grid = LateralGrid::covering(&design, GRID_STEP);
        let mean_mass = vehicles.iter().map(|(v, share)| share * v.mass()).sum();
        Ok(Self {
            route,
            vehicles,
            mean_mass,
            track,
            design: resampled(&design, &grid)?,
            params,
            backend: Arc::new(CpuBackend),
        })
    }

    /// The loop with its wear samples solved on `backend` (the CPU by default).
    pub fn with_backend(mut self, backend: Arc<dyn Backend>) -> Self {
        self.backend = backend;
        self
    }

    /// The design wheel resampled on the wear grid.
    pub fn design(&self) -> &Profile {
        &self.design
    }

    fn grid(&self) -> LateralGrid {
        LateralGrid::covering(&self.design, GRID_STEP)
    }

    /// A pass's parameters on section `sec`: its speed and friction (the
    /// loop's flange friction where set), the loop's law and creep law,
    /// wear deferred to the backend unless it solves samples inline.
    fn pass_parameters(&self, sec: &RouteSection) -> PassParameters {
        let mut friction = sec.friction;
        if let Some(mu) = self.params.flange_mu {
            friction.flange = mu;
        }
        let mut p = PassParameters::new(sec.speed, friction);
        p.wear_law = self.params.law;
        p.creep = self.params.creep;
        p.defer_wear = !self.backend.solves_inline();
        p
    }

    fn wheelset(&self, left: &Profile, right: &Profile) -> Wheelset {
        let v = &self.vehicles[0].0;
        Wheelset {
            left: left.clone(),
            right: right.clone(),
            flange_back_spacing: v.flange_back_spacing,
            left_radius: v.wheel_radius,
            right_radius: v.wheel_radius,
        }
    }

    /// Runs the route's passes on the wheels `profiles` (left, right) and
    /// collects their wear per metre travelled.
    pub fn route_wear(&self, profiles: &[Profile; 2]) -> Result<RouteWear> {
        let contact =
            WheelsetContact::build(&self.wheelset(&profiles[0], &profiles[1]), &self.track)?;
        let wheel_grid = self.grid();
        let rail_grids = [
            LateralGrid::covering(&self.track.left, GRID_STEP),
            LateralGrid::covering(&self.track.right, GRID_STEP),
        ];
        let wheel_heights = [Heights::new(&profiles[0]), Heights::new(&profiles[1])];
        let rail_heights = [
            Heights::new(&self.track.left),
            Heights::new(&self.track.right),
        ];
        let jobs: Vec<(usize, usize)> = (0..self.route.sections.len())
            .flat_map(|i| (0..self.vehicles.len()).map(move |k| (i, k)))
            .collect();
        struct PassWear {
            wheels: [ProfileWear; 2],
            mass: [f64; 2],
            rails: [ProfileWear; 2],
            warning: Option<String>,
        }
        // The passes (their wear samples deferred unless the backend solves
        // them inline); then every deferred sample of the step on the
        // backend in one batch; then each pass's wear laid out.
        let setups: Vec<PassSetup> = jobs
            .par_iter()
            .map(|&(i, k)| -> Result<PassSetup> {
                let sec = &self.route.sections[i];
                let setup = PassSetup::with_contact(&self.vehicles[k].0, &sec.layout, &contact);
                match sec.irregularities {
                    Some((class, seed)) => setup.with_irregularities(class, seed),
                    None => Ok(setup),
                }
            })
            .collect::<Result<_>>()?;
        let batch = PassBatch {
            passes: jobs
                .iter()
                .zip(&setups)
                .map(|(&(i, _), setup)| (setup, self.pass_parameters(&self.route.sections[i])))
                .collect(),
        };
        let mut passes: Vec<PassResult> = self.backend.passes(&batch)?;
        let grid = self
            .route
            .sections
            .first()
            .map_or(FastsimParameters::default(), |s| {
                self.pass_parameters(s).wear_grid
            });
        solve_wear_samples(self.backend.as_ref(), &mut passes, grid, self.params.law)?;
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
                    let reached = result
                        .wear_samples
                        .iter()
                        .map(|s| s.s)
                        .fold(f64::NEG_INFINITY, f64::max);
                    if reached < hi {
                        return Err(Error::Simulation(format!(
                            "route section `{}` ({}): the pass stopped at s = {reached:.1} m: {reason}",
                            sec.name, vehicle.name
                        )));
                    }
                    warning = Some(format!("section `{}` ({}): {reason}", sec.name, vehicle.name));
                }
                let factor = if sec.wet { self.params.wet_factor } else { 1.0 };
                let dx = self.pass_parameters(sec).wear_interval * factor;
                let samples = result
                    .wear_samples
                    .iter()
                    .filter(|s| (lo..hi).contains(&(s.s + vehicle.bodies[vehicle.wheelsets[s.wheelset]].x)))
                    .collect();
                Ok((samples, dx, warning))
            })
            .collect::<Result<_>>()?;
        let surfaces = WearSurfaces {
            wheel_heights,
            rail_heights,
            wheel_grid: wheel_grid.clone(),
            rail_grids: rail_grids.clone(),
        };
        let (passes, warnings): (Vec<_>, Vec<_>) = counted
            .into_iter()
            .map(|(samples, dx, warning)| ((samples, dx), warning))
            .unzip();
        let batch = WearBatch {
            surfaces: &surfaces,
            passes,
        };
        let grids = self.backend.distribute(&batch)?;
        let results: Vec<PassWear> = batch
            .passes
            .iter()
            .zip(warnings)
            .zip(grids)
            .zip(&jobs)
            .map(|((((samples, dx), warning), grids), &(i, k))| {
                let (lo, hi) = self.route.sections[i].counted;
                let (length, n) = (hi - lo, self.vehicles[k].0.wheelsets.len() as f64);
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

    /// Runs the loop; `on_step` sees each step's record and profiles as
    /// soon as they exist (to write them out: a long run keeps what it finished).
    pub fn run(
        &self,
        mut on_step: impl FnMut(&StepRecord, &[Profile; 2]) -> Result<()>,
    ) -> Result<Evolution> {
        let grid = self.grid();
        let mut worn_area = [ProfileWear::new(grid.clone()), ProfileWear::new(grid)];
        let mut profiles = [self.design.clone(), self.design.clone()];
        let record = |step,
                      distance,
                      passes,
                      profiles: &[Profile; 2],
                      wear: &[ProfileWear; 2]|
         -> Result<StepRecord> {
            let wheels = [
                self.gauges(&profiles[0], &wear[0])?,
                self.gauges(&profiles[1], &wear[1])?,
            ];
            Ok(StepRecord {
                step,
                distance,
                gross_mtkm: self.gross_mtkm(distance),
                max_depth: wheels[0].flange_depth.max(wheels[1].flange_depth).max(
                    (0..2)
                        .map(|s| {
                            wear[s]
                                .normal_depth(&profiles[s])
                                .into_iter()
                                .fold(0.0, f64::max)
                        })
                        .fold(0.0, f64::max),
                ),
                wheels,
                passes,
            })
        };
        let mut steps = vec![record(0, 0.0, 0, &profiles, &worn_area)?];
        on_step(&steps[0], &profiles)?;
        let mut forecast = None;
        let mut passes = 0;
        let mut warnings: Vec<String> = Vec::new();
        let n_sections = self.route.sections.len();
        let mut rail_sum: Vec<[ProfileWear; 2]> = Vec::new();
        let mut distance = 0.0;
        let mut cuts = [0.0; 2];
        while steps.len() <= self.params.max_steps && distance < self.params.max_distance {
            let wear = self.route_wear(&profiles)?;
            passes += wear.passes;
            for w in wear.warnings {
                if !warnings.contains(&w) {
                    warnings.push(w);
                }
            }
            let rates = [
                wear.wheels[0].smoothed(self.params.smoothing),
                wear.wheels[1].smoothed(self.params.smoothing),
            ];
            let fastest = (0..2)
                .map(|s| {
                    rates[s]
                        .normal_depth(&profiles[s])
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
            let step =
                (self.params.max_step_depth / fastest).min(self.params.max_distance - distance);
            for (i, rails) in wear.rails.iter().enumerate() {
                if rail_sum.len() < n_sections {
                    rail_sum.push(rails.clone().map(|r| ProfileWear {
                        area: vec![0.0; r.area.len()],
                        ..r
                    }));
                }
                for side in 0..2 {
                    rail_sum[i][side].add_scaled(&rails[side], step);
                }
            }
            distance += step;
            for side in 0..2 {
                worn_area[side].add_scaled(&rates[side], step);
            }
            let next = [
                worn(
                    &self.design,
                    &worn_area[0],
                    format!("{} worn {:.0} km", self.design.name(), distance / 1e3),
                )?,
                worn(
                    &self.design,
                    &worn_area[1],
                    format!("{} worn {:.0} km", self.design.name(), distance / 1e3),
                )?,
            ];
            let rec = record(steps.len(), distance, passes, &next, &worn_area)?;
            on_step(&rec, &next)?;
            let prev = steps
                .last()
                .expect("the new wheel is recorded first")
                .clone();
            let next_cuts = [
                reprofiling_cut(&self.design, &next[0]),
                reprofiling_cut(&self.design, &next[1]),
            ];
            if forecast.is_none() {
                forecast = self.crossing(&prev, &rec, cuts, next_cuts);
            }
            cuts = next_cuts;
            profiles = next;
            steps.push(rec);
            if forecast.is_some() && self.params.until_limit {
                break;
            }
        }
        let rails = self.rail_report(&rail_sum, distance);
        Ok(Evolution {
            steps,
            forecast,
            rails,
            passes,
            warnings,
        })
    }

    /// The first limit crossed between two steps, interpolated.
    fn crossing(
        &self,
        a: &StepRecord,
        b: &StepRecord,
        cut_a: [f64; 2],
        cut_b: [f64; 2],
    ) -> Option<Forecast> {
        let limits = &self.params.limits;
        let mut first: Option<(f64, Limit, usize)> = None;
        for side in 0..2 {
            let (wa, wb) = (&a.wheels[side], &b.wheels[side]);
            let ma = limits.margins(wa.sd, wa.sh, wa.qr, wa.diameter);
            let mb = limits.margins(wb.sd, wb.sh, wb.qr, wb.diameter);
            for (&(limit, fa), &(_, fb)) in ma.iter().zip(&mb) {
                if fb <= 0.0 {
                    let x = crossing(a.distance, fa, b.distance, fb);
                    if first.is_none_or(|f| x < f.0) {
                        first = Some((x, limit, side));
                    }
                }
            }
        }
        let (x, limit, side) = first?;
        let t = if b.distance > a.distance {
            (x - a.distance) / (b.distance - a.distance)
        } else {
            1.0
        };
        let cut = (0..2)
            .map(|s| cut_a[s] + t * (cut_b[s] - cut_a[s]))
            .fold(0.0, f64::max);
        let years = x / self.route.annual_distance;
        let date = self.route.service_start.as_deref().and_then(|d| {
            let start = chrono::NaiveDate::parse_from_str(d, "%Y-%m-%d").ok()?;
            let days = (years * 365.25).round() as u64;
            start
                .checked_add_days(chrono::Days::new(days))
                .map(|d| d.to_string())
        });
        Some(Forecast {
            distance: x,
            gross_mtkm: self.gross_mtkm(x),
            years,
            date,
            limit,
            side: Side::BOTH[side],
            description: limit.describe(limits, b.wheels[side].diameter),
            cut,
            reprofilings_left: reprofilings_left(cut, limits.diameter_allowance),
        })
    }

    /// Rail wear per MGT of each section, the mean over the distance run.
    fn rail_report(&self, sums: &[[ProfileWear; 2]], distance: f64) -> Vec<RailWear> {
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
