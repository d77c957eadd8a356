//! One vehicle running through one track section at constant speed: the
//! lateral and yaw motion of every body, integrated in time in a frame
//! that follows the track centre line, with the wheel–rail forces from the
//! contact table, Hertz and a creep law, and FASTSIM sampled along the way
//! for the wear distribution.
//!
//! Equations (track-following coordinates; y and ψ of each body relative
//! to the track centre line and tangent at its own position s):
//! `m (ÿ + V²κ − g θ) = ΣF_y` and `I (ψ̈ + V² dκ/ds) = ΣM_z`, with κ the
//! curvature, θ the cant angle (see `crate::track::layout`), and the
//! suspension acting on the relative displacement of the bodies it joins,
//! `Δy = y_c − (y_p + dψ_p − κd²/2)`, `Δψ = ψ_c − ψ_p + κd` for a child at
//! distance d ahead of its parent. Wheel loads are the static share with
//! the quasi-static transfer of the cant deficiency, `ΔQ = m a_nc h / 2b0`,
//! and, over vertical joint dips z(s), `kz z + (m/2) V² z''` (the body
//! stays level above a 3 m dip). Lateral irregularities (random alignment,
//! lateral joint dips, gauge widening) move each rail, and each wheel meets
//! its own rail at its own relative shift in the contact table.
//! Wheelset roll and height follow the contact constraint (contact table);
//! the wheelset spin is V/r0 (no traction or braking). Integration: classic
//! fourth-order Runge–Kutta at a fixed step of 2 over the fastest
//! creep-damping rate 2f22/(mV), inside RK4's stability limit (2.8/λ),
//! and at most 2 ms (halving it changes wear numbers by less than 1 %, and
//! Y/Q on the standard wagon, a test; the largest Y/Q in hard flange
//! contact can move by 5–17 %, see docs/models/limits.md); every step is
//! deterministic.

pub mod contact;
mod model;
pub mod results;
pub mod standard;

use crate::contact::Side;
use crate::contact::creep::CreepMethod;
use crate::contact::fastsim::FastsimParameters;
use crate::contact::fastsim::FastsimProblem;
use crate::contact::friction::Friction;
use crate::contact::geometry::{
    SearchParameters, Track, Wheelset, WheelsetContact as SolvedContact,
};
use crate::contact::hertz::Elastic;
use crate::contact::table::ContactTable;
use crate::error::{Result, check_range};
use crate::profile;
use crate::track::{Alignment, FraClass, JointDips, Layout};
use crate::vehicle::Vehicle;
use crate::wear::law::WearLaw;
use crate::wear::strips::strip_wear;
use contact::{ContactModel, PatchForces};
use model::{Model, Rk4};
pub use results::{PassResult, StripLayout, StripReuse, TimeSample, WearSample};

/// Most time steps one pass may take (about a minute of computing).
const MAX_STEPS: usize = 20_000_000;

/// Lateral distance between the rails' contact points used for load transfer [m] (2b0 = 1.5 m).
pub(crate) const LOAD_TRANSFER_BASE: f64 = 1.5;

/// Parameters of one pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassParameters {
    /// Vehicle speed [m/s].
    pub speed: f64,
    /// Friction of tread and flange contact.
    pub friction: Friction,
    /// Creep law of the dynamics.
    pub creep: CreepMethod,
    /// Time step [s]; `None` picks a stable one (see the module doc).
    pub time_step: Option<f64>,
    /// Distance between FASTSIM wear samples [m]; 0.1 m resolves a 10 mm patch moving over a 1 m wave.
    pub wear_interval: f64,
    /// Where the first wear sample lies past the vehicle's start [m], in
    /// [0, `wear_interval`): the samples lie at s0 + offset + k·interval.
    pub sample_offset: f64,
    /// FASTSIM grid of the wear samples.
    pub wear_grid: FastsimParameters,
    /// Rail-joint dips (jointed track), or none (continuously welded rail).
    pub joints: Option<JointDips>,
    /// Lateral displacement of every body at the start [m] (a kick; 0 starts centred).
    pub initial_shift: f64,
    /// Vehicle position [m] from which each wheelset's lateral excursions
    /// are also kept apart, over the two halves of the rest of the pass
    /// ([`PassResult::settling`]): whether a disturbance dies away or
    /// settles on a limit cycle (hunting). `None`: not kept.
    pub settle_from: Option<f64>,
    /// Keep a time series of every step.
    pub record_timeseries: bool,
    /// Wear law that turns each wear sample's FASTSIM field into worn mass.
    pub wear_law: WearLaw,
    /// Leave the wear samples' FASTSIM to a backend: the samples carry
    /// their problem and empty strips, which the backend fills for many
    /// passes at once (with [`PassResult::fill_strips`]).
    pub defer_wear: bool,
    /// Reuse of a patch's FASTSIM strips by its later wear samples whose
    /// problem stays within this tolerance (see [`StripReuse`]); `None`
    /// (the default) solves every sample, save the second place of a
    /// patch across a jump, which always shares its patch's solve. At 0.03
    /// the standard pass solves ~40 % of its samples and runs 13 % faster,
    /// one wear step's distribution moves by < 0.2 % of its peak
    /// (`tests/wear.rs`), but a wear loop's distance to a limit can move by
    /// a few per cent (4 % on a lubricated R 150 m curve over 20 steps),
    /// and the GPU's f32 inputs make other reuse choices than the CPU's.
    pub fastsim_reuse: Option<f64>,
    /// Where wear samples are taken (`None`: every wheelset, the whole
    /// layout): a wear loop counts only a section's own stretch and the
    /// wheelsets it follows, and FASTSIM elsewhere would be thrown away.
    pub wear_window: Option<WearWindow>,
}

/// The wheelsets and the stretch of layout whose wear samples a pass takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearWindow {
    /// A wheelset's own position along the layout (vehicle position plus
    /// its offset) from which it is sampled [m].
    pub from: f64,
    /// ... and up to which (exclusive) [m].
    pub to: f64,
    /// The sampled wheelsets: bit i for wheelset i (leading first).
    pub wheelsets: u32,
}

impl WearWindow {
    /// Whether wheelset `w` at its own position `s` [m] is sampled.
    pub fn takes(&self, w: usize, s: f64) -> bool {
        w < 32 && self.wheelsets & (1 << w) != 0 && (self.from..self.to).contains(&s)
    }
}

impl PassParameters {
    /// Defaults for a speed [m/s] and friction: Shen–Hedrick–Elkins in the
    /// dynamics, FASTSIM 20 × 20 wear samples every 0.1 m with the BRR
    /// wear law, welded rail.
    pub fn new(speed: f64, friction: Friction) -> Self {
        Self {
            speed,
            friction,
            creep: CreepMethod::ShenHedrickElkins,
            time_step: None,
            wear_interval: 0.1,
            sample_offset: 0.0,
            wear_grid: FastsimParameters {
                nx: 20,
                ny: 20,
                ..FastsimParameters::default()
            },
            joints: None,
            initial_shift: 0.0,
            settle_from: None,
            record_timeseries: false,
            wear_law: WearLaw::Brr,
            defer_wear: false,
            fastsim_reuse: None,
            wear_window: None,
        }
    }
}

/// Range of the contact table a pass uses [m]: ±30 mm of relative shift
/// covers a wheel running inwards on a widened gauge; a flange has
/// climbed its rail long before.
pub(crate) const TABLE_RANGE: f64 = 0.030;
/// Step of the contact table [m].
const TABLE_STEP: f64 = 1e-4;
/// Fall of the contact angle below the flank's steepest that marks a climbed flange [rad] (15°).
const CLIMB_ANGLE_DROP: f64 = 0.2618;

/// A vehicle on a track section, ready to run passes at various speeds and frictions.
pub struct PassSetup<'a> {
    pub(crate) vehicle: &'a Vehicle,
    pub(crate) layout: &'a Layout,
    pub(crate) contact: ContactModel,
    /// Shift towards each wheel's rail (left, right) beyond which its flange has climbed [m].
    pub(crate) climb_shift: [f64; 2],
    /// Nominal rolling radius: the wheelsets spin at V / r0 [m].
    pub(crate) nominal_radius: f64,
    /// Random alignment of the rails, if any.
    pub(crate) alignment: Option<Alignment>,
}

/// The contact model of one wheelset on one track, built once and shared
/// by the passes of every layout it runs on.
#[derive(Debug, Clone)]
pub struct PassContact {
    model: ContactModel,
    climb_shift: [f64; 2],
    nominal_radius: f64,
    /// The table's rolling-radius difference Δr(y) [m] at each shift [m].
    delta_r: Vec<(f64, f64)>,
}

impl PassContact {
    /// Builds the contact table of `wheelset` on `track` and its patches.
    pub fn build(wheelset: &Wheelset, track: &Track) -> Result<Self> {
        let ws = wheelset;
        let table = ContactTable::build(
            ws,
            track,
            -TABLE_RANGE,
            TABLE_RANGE,
            TABLE_STEP,
            SearchParameters::default(),
        )?;
        // Past the flank's steepest point the contact runs up the flange's
        // tip arc and the wheel lifts; once the contact angle has fallen
        // CLIMB_ANGLE_DROP below the steepest one, the flange has climbed.
        // Each wheel by its own profile: worn wheels differ.
        let rows = table.rows();
        let climb_shift = Side::BOTH.map(|side| {
            let toward = |r: &SolvedContact| side.sign() * r.y;
            let angle = |r: &SolvedContact| r.side(side).primary.contact_angle;
            let steepest = rows
                .iter()
                .filter(|r| toward(r) > 0.0)
                .max_by(|a, b| angle(a).total_cmp(&angle(b)))
                .map_or((0.0, 0.0), |r| (toward(r), angle(r)));
            rows.iter()
                .filter(|r| toward(r) > steepest.0 && angle(r) < steepest.1 - CLIMB_ANGLE_DROP)
                .map(toward)
                .fold(TABLE_RANGE, f64::min)
        });
        Ok(Self {
            model: ContactModel::new(&table, Elastic::STEEL)?,
            climb_shift,
            nominal_radius: 0.5 * (ws.left_radius + ws.right_radius),
            delta_r: table.delta_r(),
        })
    }

    /// The rolling-radius difference Δr(y) [m] at each tabulated shift y [m].
    pub fn delta_r(&self) -> &[(f64, f64)] {
        &self.delta_r
    }

    /// The contact table with its patches.
    pub fn model(&self) -> &ContactModel {
        &self.model
    }

    /// Rolling radius of the centred wheelset [m] (the wheels spin at V / r0).
    pub fn nominal_radius(&self) -> f64 {
        self.nominal_radius
    }
}

/// What one wheel experiences at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelState {
    /// Its patches (one or two).
    pub patches: [Option<PatchForces>; 2],
    /// Relative shift of the wheelset to this rail [m].
    pub shift: f64,
    /// Vertical load [N].
    pub load: f64,
}

impl WheelState {
    /// Lateral force on the wheel, track plane [N].
    pub fn lateral(&self) -> f64 {
        self.patches.iter().flatten().map(|p| p.lateral).sum()
    }

    /// Energy dissipated per distance [J/m].
    pub fn t_gamma(&self) -> f64 {
        self.patches.iter().flatten().map(|p| p.t_gamma).sum()
    }
}

impl<'a> PassSetup<'a> {
    /// Builds the contact model of the vehicle's wheels (its built-in profile) on `track`.
    pub fn new(vehicle: &'a Vehicle, layout: &'a Layout, track: &Track) -> Result<Self> {
        let wheel = match vehicle.wheel_profile.to_ascii_lowercase().as_str() {
            "s1002" => profile::s1002::s1002(),
            other => {
                return Err(crate::Error::Input {
                    file: vehicle.name.clone(),
                    line: 0,
                    field: "wheels.profile".into(),
                    message: format!("unknown wheel profile `{other}`; expected `s1002`"),
                });
            }
        };
        let ws = Wheelset::symmetric(wheel, vehicle.flange_back_spacing, vehicle.wheel_radius);
        Self::with_wheelset(vehicle, layout, track, &ws)
    }

    /// As `new`, with every wheelset of the vehicle given the wheels of `wheelset`
    /// (measured or worn profiles; its radii replace the vehicle's).
    pub fn with_wheelset(
        vehicle: &'a Vehicle,
        layout: &'a Layout,
        track: &Track,
        wheelset: &Wheelset,
    ) -> Result<Self> {
        Ok(Self::with_contact(
            vehicle,
            layout,
            &PassContact::build(wheelset, track)?,
        ))
    }

    /// As `with_wheelset`, from a contact model built once for many layouts.
    pub fn with_contact(vehicle: &'a Vehicle, layout: &'a Layout, contact: &PassContact) -> Self {
        Self {
            vehicle,
            layout,
            contact: contact.model.clone(),
            climb_shift: contact.climb_shift,
            nominal_radius: contact.nominal_radius,
            alignment: None,
        }
    }

    /// Adds a random alignment of FRA `class` over the layout, reproducible for `seed`.
    pub fn with_irregularities(self, class: FraClass, seed: u64) -> Result<Self> {
        let alignment = Self::alignment_for(self.layout, class, seed)?;
        Ok(self.with_alignment(alignment))
    }

    /// The random alignment `with_irregularities` gives `layout` (generated
    /// once, for the many passes of one section a wear loop runs).
    pub fn alignment_for(layout: &Layout, class: FraClass, seed: u64) -> Result<Alignment> {
        Alignment::generate(class, layout.length() + 10.0, seed)
    }

    /// Adds the random alignment `alignment` (from [`Self::alignment_for`]).
    pub fn with_alignment(mut self, alignment: Alignment) -> Self {
        self.alignment = Some(alignment);
        self
    }

    /// Checks `params` against this setup and fixes the pass's time step,
    /// start and number of steps (every backend integrates this plan).
    pub fn plan(&self, params: &PassParameters) -> Result<PassPlan> {
        check_range(
            "speed [m/s]",
            params.speed,
            0.5,
            100.0,
            "0.5 to 100 m/s (1.8 to 360 km/h)",
        )?;
        check_range(
            "wear sample interval [m]",
            params.wear_interval,
            0.001,
            100.0,
            "1 mm to 100 m",
        )?;
        if !(0.0..params.wear_interval).contains(&params.sample_offset) {
            return Err(crate::Error::Parameter {
                name: "first wear sample's offset [m]",
                value: params.sample_offset,
                expected: "at least 0 and less than the distance between wear samples",
            });
        }
        if let Some(j) = &params.joints {
            j.validate()?;
            if j.vertical_depth > 0.0 && self.vehicle.primary_kz == 0.0 {
                return Err(crate::Error::Input {
                    file: self.vehicle.name.clone(),
                    line: 0,
                    field: "primary.kz_n_per_m".into(),
                    message: "vertical joint dips need the primary vertical stiffness; the vehicle file gives none".into(),
                });
            }
        }
        let model = Model::new(self, params);
        let time_step = match params.time_step {
            Some(dt) => check_range("time step [s]", dt, 1e-6, 0.01, "1 µs to 10 ms")?,
            None => model.stable_step(),
        };
        let v = self.vehicle;
        let x_min = v.bodies.iter().map(|b| b.x).fold(f64::INFINITY, f64::min);
        let x_max = v
            .bodies
            .iter()
            .map(|b| b.x)
            .fold(f64::NEG_INFINITY, f64::max);
        let s0 = -x_min;
        let s_end = self.layout.length() - x_max;
        let n_steps = ((s_end - s0) / (params.speed * time_step)).ceil().max(1.0) as usize;
        if n_steps > MAX_STEPS {
            return Err(crate::Error::Parameter {
                name: "speed [m/s]",
                value: params.speed,
                expected: "a speed at which the pass takes at most 20 million time steps (the creep damping shortens the step as the speed falls; shorten the layout or raise the speed)",
            });
        }
        check_range(
            "initial shift [m]",
            params.initial_shift,
            -0.01,
            0.01,
            "within ±10 mm",
        )?;
        let s_last = s0 + params.speed * time_step * n_steps as f64;
        let settle = match params.settle_from {
            Some(from) => {
                check_range(
                    "settling stretch start [m]",
                    from,
                    s0,
                    s_last - 1.0,
                    "a vehicle position at least 1 m before the pass ends",
                )?;
                Some((from, 0.5 * (from + s_last)))
            }
            None => None,
        };
        Ok(PassPlan {
            time_step,
            s0,
            n_steps,
            static_load: model.static_load,
            sprung_share: model.sprung_share,
            settle,
        })
    }

    /// Runs one pass; the vehicle starts at rest laterally with its last
    /// wheelset at the start of the layout and stops when its first wheelset reaches the end.
    pub fn run(&self, params: &PassParameters) -> Result<PassResult> {
        let plan = self.plan(params)?;
        let model = Model::new(self, params);
        let (dt, s0, n_steps) = (plan.time_step, plan.s0, plan.n_steps);
        let v = self.vehicle;
        let mut state = vec![0.0; 4 * v.bodies.len()];
        for (i, body) in v.bodies.iter().enumerate() {
            if !body.guided {
                state[2 * i] = params.initial_shift;
            }
        }
        let mut result = PassResult::new(v, self.layout, params, dt, self.climb_shift);
        result.settle = plan.settle;
        let mut next_sample = s0 + params.sample_offset;
        let mut wheels = vec![[None; 2]; v.wheelsets.len()];
        let len = state.len();
        // The state's derivative, the integrator's stages and the force accumulator, reused every step.
        let mut f0 = vec![0.0; len];
        let mut stages = Rk4::new(len);
        let mut force = vec![0.0; len / 2];
        let mut in_arc = vec![false; v.wheelsets.len()];
        for step in 0..n_steps {
            let t = step as f64 * dt;
            model.derivative(t, &state, &mut f0, &mut force, Some(&mut wheels));
            let s = s0 + params.speed * t;
            for (flag, &i) in in_arc.iter_mut().zip(&v.wheelsets) {
                let tp = self.layout.at(s + v.bodies[i].x);
                *flag = tp.curvature != 0.0 && tp.curvature_rate == 0.0;
            }
            result.record(&state, &wheels, &in_arc, s, params.speed * dt);
            if params.record_timeseries {
                result.push_time_sample(&state, &wheels, s);
            }
            if s >= next_sample {
                self.sample_wear(&wheels, s, params, &mut result);
                next_sample += params.wear_interval;
            }
            stages.step(&model, t, dt, &mut state, &f0, &mut force);
            if state.iter().any(|q| !q.is_finite()) {
                return Err(diverged(s, dt));
            }
            // Beyond the contact table the wheel has left the rail: report, stop.
            if wheels
                .iter()
                .flatten()
                .flatten()
                .any(|w| w.shift.abs() >= TABLE_RANGE)
            {
                result.derailed(left_rail(s));
                break;
            }
        }
        result.contact_evaluations = model.evaluations.get();
        if !params.defer_wear {
            let (grid, law, speed) = (params.wear_grid, params.wear_law, params.speed);
            let ny = grid.ny.max(1);
            result.fill_strips(params.fastsim_reuse, ny, |problems| {
                let (mut power, mut mass) = (
                    vec![0.0; problems.len() * ny],
                    vec![0.0; problems.len() * ny],
                );
                for ((p, sp), sm) in problems
                    .iter()
                    .zip(power.chunks_mut(ny))
                    .zip(mass.chunks_mut(ny))
                {
                    strip_wear(&p.input, &p.kalker, &grid, &law, speed, sp, sm);
                }
                Ok((power, mass))
            })?;
        }
        Ok(result)
    }

    /// FASTSIM on every patch: its frictional power and worn mass across the patch, strip by strip.
    fn sample_wear(
        &self,
        wheels: &[[Option<WheelState>; 2]],
        s: f64,
        params: &PassParameters,
        result: &mut PassResult,
    ) {
        for (w, sides) in wheels.iter().enumerate() {
            let own = s + self.vehicle.bodies[self.vehicle.wheelsets[w]].x;
            if params.wear_window.is_some_and(|win| !win.takes(w, own)) {
                continue;
            }
            for (side, state) in Side::BOTH.iter().zip(sides) {
                let Some(state) = state else { continue };
                for (patch_index, patch) in state.patches.iter().enumerate() {
                    let Some(p) = patch else { continue };
                    let problem = FastsimProblem {
                        input: p.creep_input(self.contact.g, self.contact.nu),
                        kalker: p.patch.kalker,
                        speed: params.speed,
                    };
                    // The touching patch's wear goes where its rows' points
                    // really lie (two of them across a jump), the second
                    // patch's at its own point.
                    let places = if patch_index == 0 {
                        self.contact.touching_points(state.shift, *side)
                    } else {
                        [(p.patch.point, 1.0), (p.patch.point, 0.0)]
                    };
                    for (point, weight) in places.into_iter().filter(|place| place.1 > 0.0) {
                        result.wear_samples.push(WearSample {
                            s,
                            wheelset: w,
                            side: *side,
                            patch: patch_index,
                            y_wheel: point.y_wheel,
                            y_rail: point.y_rail,
                            contact_angle: point.contact_angle,
                            rolling_radius: point.rolling_radius,
                            approach: p.patch.approach1 * p.normal.powf(2.0 / 3.0),
                            b: p.b,
                            layout: StripLayout::Ellipse,
                            strip_power: Vec::new(),
                            strip_mass: Vec::new(),
                            t_gamma: p.t_gamma * weight,
                            problem,
                            weight,
                        });
                    }
                }
            }
        }
    }
}

/// The error of a pass whose motion diverged at vehicle position `s` [m] with time step `dt` [s].
pub(crate) fn diverged(s: f64, dt: f64) -> crate::Error {
    crate::Error::Simulation(format!(
        "the motion diverged at s = {s:.2} m (time step {dt:.2e} s too large?)"
    ))
}

/// The derailment report of a wheelset that left its rail at vehicle position `s` [m].
pub(crate) fn left_rail(s: f64) -> String {
    format!(
        "a wheelset left the rail (relative shift beyond {:.0} mm) at s = {s:.1} m",
        TABLE_RANGE * 1e3
    )
}

/// What a pass integrates: its time step, start and steps, and the loads
/// of its equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassPlan {
    /// Time step [s].
    pub time_step: f64,
    /// Vehicle position at the start [m] (its last wheelset at the layout's start).
    pub s0: f64,
    /// Time steps: the first wheelset reaches the layout's end.
    pub n_steps: usize,
    /// Static wheel load [N].
    pub static_load: f64,
    /// Sprung mass per wheelset [kg] (for the quasi-static load transfer).
    pub sprung_share: f64,
    /// The settling stretch's start and the start of its second half
    /// (vehicle positions [m]), where the pass keeps them.
    pub settle: Option<(f64, f64)>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::measure::thinned_s1002;
    use crate::profile::rail::RailHead;
    use crate::profile::s1002::s1002;

    /// Each wheel climbs by its own profile: a right flange thinned by
    /// 2 mm lets the wheelset shift about 2 mm further towards the right
    /// rail before that flange climbs (within 0.3 mm: the flank's shape
    /// changes with the ramped cut), while the new left wheel keeps the
    /// new wheelset's climb shift.
    #[test]
    fn climb_shift_per_wheel() {
        let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
        let new = PassContact::build(&Wheelset::symmetric(s1002(), 1.36, 0.46), &track)
            .unwrap()
            .climb_shift;
        let worn = Wheelset {
            right: thinned_s1002(2e-3),
            ..Wheelset::symmetric(s1002(), 1.36, 0.46)
        };
        let worn = PassContact::build(&worn, &track).unwrap().climb_shift;
        assert!((new[0] - new[1]).abs() < 1e-4, "{new:?}");
        assert!((worn[0] - new[0]).abs() < 1e-4, "{worn:?}");
        assert!(
            (worn[1] - new[1] - 2e-3).abs() < 0.3e-3,
            "{worn:?} vs {new:?}"
        );
    }
}
