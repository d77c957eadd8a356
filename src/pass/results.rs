//! What a pass reports: per wheel the loads, forces, creepages, T-gamma
//! and wear number, angle of attack, lateral displacement and share of
//! distance in flange contact; per axle the track-shift force ΣY against
//! Prud'homme's limit; Y/Q against Nadal's limit (on the 2 m sliding mean
//! of EN 14363), wheel unloading and flange climbing in a derailment flag;
//! the axle's sum of |Y/Q| against Weinstock's limit (on the same sliding
//! mean, reported beside the flag); and the FASTSIM wear samples.

use super::{PassParameters, WheelState};
use crate::contact::Side;
use crate::contact::fastsim::FastsimProblem;
use crate::contact::friction::{FLANGE_BLEND_END, FLANGE_BLEND_START};
use crate::track::Layout;
use crate::vehicle::Vehicle;
use crate::vehicle::bearing::{Bearing, BearingLoad};
use serde::Serialize;
use std::collections::VecDeque;

/// Share of the static wheel load below which a wheel counts as lifted:
/// 10 %, the unloading ΔQ/Q0 = 0.9 beyond which flange climbing is imminent.
pub(crate) const UNLOADED: f64 = 0.1;

/// Length of the sliding mean of Y/Q for the derailment check [m] (EN 14363).
pub(crate) const YQ_WINDOW: f64 = 2.0;

/// How a wear sample's strips lie across its patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StripLayout {
    /// Hertz's ellipse: the strips span −b…b from the contact point, and
    /// the distribution stretches them over the conformal band where the
    /// surfaces stay close beyond it (`crate::wear::distribute`).
    Ellipse,
    /// A non-Hertzian patch's own strips: they span `offset` ± b along the
    /// contact plane [m] and are laid as they are.
    Patch {
        /// Centre of the span from the contact point [m].
        offset: f64,
    },
}

/// FASTSIM's frictional power across one patch at one place (across a
/// jump of the touching point, a patch's share at each of the two points;
/// where the wear loop splits it between Hertz's ellipse and the
/// non-Hertzian patch, each one's share).
#[derive(Debug, Clone, PartialEq)]
pub struct WearSample {
    /// Vehicle position along the track [m].
    pub s: f64,
    /// Wheelset index, leading first.
    pub wheelset: usize,
    /// Wheel.
    pub side: Side,
    /// 0 for the touching patch, 1 for a second one.
    pub patch: usize,
    /// Contact point on the wheel profile [m] (wheel frame).
    pub y_wheel: f64,
    /// Contact point on the rail profile [m] (rail frame).
    pub y_rail: f64,
    /// Contact angle [rad].
    pub contact_angle: f64,
    /// Rolling radius of the wheel at the patch [m].
    pub rolling_radius: f64,
    /// Elastic approach of the patch's Hertz contact [m].
    pub approach: f64,
    /// Half-width of the strips' span [m]: the ellipse's lateral semi-axis
    /// (the strips span −b…b from the contact point), or the span of a
    /// non-Hertzian patch's strips about its offset ([`StripLayout`]).
    pub b: f64,
    /// How the strips lie across the patch.
    pub layout: StripLayout,
    /// Frictional power of each strip across the patch [W] (empty until a
    /// backend solves it where the pass deferred its wear), from −b to +b
    /// along the contact plane's lateral axis, the profile tangent turned to
    /// point to +y of the track: towards the field side of the left wheel,
    /// towards the flange of the right one. Strip j lies an arc length
    /// −b + (j + ½)·2b/n from the contact point along the profile.
    pub strip_power: Vec<f64>,
    /// Mass worn per metre rolled in each strip [kg/m], by the pass's wear
    /// law; the same strips as `strip_power`.
    pub strip_mass: Vec<f64>,
    /// The dynamics' T-gamma of the patch [N] (its share, like the strips').
    pub t_gamma: f64,
    /// The patch's FASTSIM problem, whole.
    pub problem: FastsimProblem,
    /// This sample's share of the patch (1, or the two shares across a
    /// jump of the touching point, each split again where the wear loop
    /// lays a share on the non-Hertzian patch); the strips are already
    /// scaled by it.
    pub weight: f64,
}

/// Decides, for a pass's wear samples in their order, which take their
/// FASTSIM strips from an earlier sample of the same patch (wheelset,
/// wheel, patch index) instead of a solve of their own: those whose
/// problem is within the tolerance (see [`FastsimProblem::within`]) of
/// the last one solved there, and always the second place of a patch
/// across a jump (the same problem). A reused sample's strips are the
/// source's, scaled by the ratio of the two patches' T-gamma from the
/// dynamics (their power follows the creep forces' power).
#[derive(Debug, Clone, Default)]
pub struct StripReuse {
    tolerance: f64,
    /// Per patch, the last solved one.
    last: Vec<SolvedPatch>,
}

/// The last solved wear sample of one patch, for [`StripReuse`].
#[derive(Debug, Clone)]
struct SolvedPatch {
    /// Wheelset, wheel and patch index.
    key: (usize, Side, usize),
    problem: FastsimProblem,
    /// The patch's whole T-gamma [N].
    t_gamma: f64,
    /// The id its solve goes by.
    id: usize,
}

impl StripReuse {
    /// A planner for one pass at `tolerance` (`None`: identical problems only).
    pub fn new(tolerance: Option<f64>) -> Self {
        Self {
            tolerance: tolerance.unwrap_or(0.0),
            last: Vec::new(),
        }
    }

    /// For the next sample (patch `key`, problem, the patch's whole T-gamma
    /// [N]), the id of the solved sample whose strips it takes and their
    /// scale, or `None` when it must be solved: it then becomes the patch's
    /// source under `id`.
    pub fn source(
        &mut self,
        key: (usize, Side, usize),
        problem: &FastsimProblem,
        t_gamma: f64,
        id: usize,
    ) -> Option<(usize, f64)> {
        let slot = self.last.iter().position(|l| l.key == key);
        if let Some(k) = slot {
            let last = &self.last[k];
            if problem.within(&last.problem, self.tolerance) {
                let scale = if last.t_gamma > 0.0 && *problem != last.problem {
                    t_gamma / last.t_gamma
                } else {
                    1.0
                };
                return Some((last.id, scale));
            }
        }
        let entry = SolvedPatch {
            key,
            problem: *problem,
            t_gamma,
            id,
        };
        match slot {
            Some(k) => self.last[k] = entry,
            None => self.last.push(entry),
        }
        None
    }
}

impl PassResult {
    /// Fills the strips of the deferred wear samples (empty strips) with
    /// `solve`, which gets the problems that need a solve of their own
    /// (see [`StripReuse`] at `tolerance`) and returns, per problem, its
    /// unweighted strip power [W] and mass [kg/m], `ny` strips each.
    pub fn fill_strips(
        &mut self,
        tolerance: Option<f64>,
        ny: usize,
        solve: impl FnOnce(&[FastsimProblem]) -> crate::error::Result<(Vec<f64>, Vec<f64>)>,
    ) -> crate::error::Result<()> {
        let plan = self.strip_plan(tolerance);
        let problems: Vec<FastsimProblem> = plan
            .iter()
            .zip(&self.wear_samples)
            .filter(|(p, _)| p.is_none())
            .map(|(_, s)| s.problem)
            .collect();
        let (power, mass) = solve(&problems)?;
        self.apply_strips(&plan, ny, &power, &mass);
        Ok(())
    }

    /// Per deferred sample, `None` when solved (in order), or the index of
    /// the sample it reuses and the scale. Samples already solved are left out
    /// (`Some((own index, 1))` and never a source).
    pub(crate) fn strip_plan(&self, tolerance: Option<f64>) -> Vec<Option<(usize, f64)>> {
        let mut reuse = StripReuse::new(tolerance);
        self.wear_samples
            .iter()
            .enumerate()
            .map(|(i, s)| {
                if !s.strip_power.is_empty() {
                    return Some((i, 1.0));
                }
                reuse.source(
                    (s.wheelset, s.side, s.patch),
                    &s.problem,
                    s.t_gamma / s.weight,
                    i,
                )
            })
            .collect()
    }

    /// Writes the strips of `plan` (see [`Self::strip_plan`]): the solved
    /// samples' from `power` and `mass` (unweighted, `ny` each, in order),
    /// the others' from their source; each scaled by its sample's weight.
    pub(crate) fn apply_strips(
        &mut self,
        plan: &[Option<(usize, f64)>],
        ny: usize,
        power: &[f64],
        mass: &[f64],
    ) {
        // The row of `power` and `mass` of each solved sample, by sample index.
        let mut solved: Vec<Option<usize>> = vec![None; plan.len()];
        let mut next = 0;
        for (i, p) in plan.iter().enumerate() {
            if p.is_none() {
                solved[i] = Some(next);
                next += 1;
            }
        }
        for (i, p) in plan.iter().enumerate() {
            let (row, scale) = match *p {
                None => (solved[i].expect("a solved sample"), 1.0),
                Some((source, _)) if source == i => continue,
                Some((source, scale)) => (solved[source].expect("a source is solved"), scale),
            };
            let strips = row * ny..(row + 1) * ny;
            let w = self.wear_samples[i].weight * scale;
            self.wear_samples[i].strip_power =
                power[strips.clone()].iter().map(|x| x * w).collect();
            self.wear_samples[i].strip_mass = mass[strips].iter().map(|x| x * w).collect();
        }
    }
}

/// The state of the vehicle at one step (with `record_timeseries`).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSample {
    /// Vehicle position along the track [m].
    pub s: f64,
    /// Per wheelset, leading first: lateral displacement [m] and yaw angle [rad].
    pub wheelsets: Vec<(f64, f64)>,
    /// Per wheelset, left then right: vertical load [N], lateral force on the wheel [N], T-gamma [N].
    pub wheels: Vec<[(f64, f64, f64); 2]>,
}

/// The mean of a quantity over the last [`YQ_WINDOW`] of distance: the
/// oldest steps are dropped while the rest still spans the window, so the
/// mean is always over at least 2 m (at most 2 m + one step).
#[derive(Debug, Clone, Default)]
pub(crate) struct SlidingMean {
    /// Each step's length [m] and value × length.
    steps: VecDeque<(f64, f64)>,
    /// Their sums.
    sum: (f64, f64),
}

impl SlidingMean {
    /// Adds a step of length `ds` [m] with `value`; the mean once the steps span the window.
    fn push(&mut self, ds: f64, value: f64) -> Option<f64> {
        self.steps.push_back((ds, value * ds));
        self.sum.0 += ds;
        self.sum.1 += value * ds;
        while let Some(&(d, v)) = self.steps.front() {
            if self.sum.0 - d < YQ_WINDOW {
                break;
            }
            self.steps.pop_front();
            self.sum.0 -= d;
            self.sum.1 -= v;
        }
        (self.sum.0 >= YQ_WINDOW).then(|| self.sum.1 / self.sum.0)
    }
}

/// Running statistics of one wheelset.
#[derive(Debug, Clone, Default)]
pub(crate) struct AxleStats {
    /// Largest |ΣY| [N].
    pub(crate) sum_y_max: f64,
    /// Largest |ψ| [rad].
    pub(crate) attack_max: f64,
    /// Largest lateral displacement relative to the rails [m].
    pub(crate) lateral_max: f64,
    /// The 2 m mean of |Y/Q| summed over its wheels.
    pub(crate) weinstock_window: SlidingMean,
    /// Its largest value [-].
    pub(crate) weinstock_max: f64,
}

/// Running statistics of one wheel.
#[derive(Debug, Clone, Default)]
pub(crate) struct WheelStats {
    pub(crate) distance: f64,
    pub(crate) q_sum: f64,
    pub(crate) q_max: f64,
    pub(crate) q_min: Option<f64>,
    pub(crate) y_sum: f64,
    pub(crate) yq_sum: f64,
    pub(crate) y_max: f64,
    pub(crate) yq_max: f64,
    pub(crate) yq_window: SlidingMean,
    pub(crate) yq_mean_max: f64,
    pub(crate) normal_max: f64,
    pub(crate) creep_sum: [f64; 3],
    pub(crate) t_gamma_sum: f64,
    pub(crate) t_gamma_flange_sum: f64,
    pub(crate) arc_distance: f64,
    pub(crate) arc_t_gamma_sum: f64,
    pub(crate) arc_t_gamma_no_spin_sum: f64,
    pub(crate) t_gamma_max: f64,
    pub(crate) flange_distance: f64,
}

/// Nadal's limit [-] for the flange's largest contact angle (the S1002
/// flank, ~70°) and the flange friction `mu` [-].
pub(crate) fn nadal_limit(mu: f64) -> f64 {
    let t = 70f64.to_radians().tan();
    (t - mu) / (1.0 + mu * t)
}

/// Weinstock's limit of the axle's sum of |Y/Q| [-]: Nadal's limit of the
/// flanging wheel at the flange friction `flange` plus the tread friction
/// `tread` of the other wheel, the most lateral force its tread can put on
/// its rail (H. Weinstock, *Wheel climb derailment criteria for evaluation
/// of rail vehicle safety*, ASME paper 84-WA/RT-1, 1984).
pub(crate) fn weinstock_limit(flange: f64, tread: f64) -> f64 {
    nadal_limit(flange) + tread
}

/// A derailment criterion a wheel exceeded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Derailment {
    /// Its load fell below [`UNLOADED`] of the static one (`share` of it).
    Unloaded { share: f64 },
    /// The 2 m mean of Y/Q exceeded Nadal's limit.
    Nadal { mean: f64, limit: f64 },
    /// The wheelset shifted [m] beyond the flange's climb shift [m].
    Climbing { shift: f64, climb: f64 },
}

impl Derailment {
    /// The report of wheelset `w` (from 0), wheel `side`, at vehicle position `s` [m].
    pub(crate) fn reason(self, w: usize, side: Side, s: f64) -> String {
        let wheel = format!("wheelset {} {}", w + 1, side.name());
        match self {
            Self::Unloaded { share } => format!(
                "{wheel}: wheel unloaded to {:.0} % of its static load at s = {s:.1} m",
                100.0 * share
            ),
            Self::Nadal { mean, limit } => {
                format!("{wheel}: 2 m mean Y/Q {mean:.2} above Nadal's {limit:.2} at s = {s:.1} m")
            }
            Self::Climbing { shift, climb } => format!(
                "{wheel}: flange climbing (shift {:.1} mm beyond {:.1} mm) at s = {s:.1} m",
                shift * 1e3,
                climb * 1e3
            ),
        }
    }
}

/// Summary of one wheel over the pass (JSON keys carry their units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelReport {
    /// Wheelset number, 1 = leading.
    pub wheelset: usize,
    /// `left` or `right`.
    pub side: &'static str,
    /// Largest vertical wheel load [kN].
    pub q_max_kn: f64,
    /// Smallest vertical wheel load [kN].
    pub q_min_kn: f64,
    /// Mean vertical wheel load [kN].
    pub q_mean_kn: f64,
    /// Largest lateral force the wheel puts on the rail, outwards positive [kN].
    pub y_max_kn: f64,
    /// Mean lateral force on the rail, outwards positive [kN].
    pub y_mean_kn: f64,
    /// Mean Y/Q [-] (melnik-2020 compares this).
    pub y_over_q_mean: f64,
    /// Largest Y/Q [-].
    pub y_over_q_max: f64,
    /// Largest 2 m sliding mean of Y/Q [-].
    pub y_over_q_2m_max: f64,
    /// Nadal's limit for the flange angle and flange friction [-].
    pub nadal_limit: f64,
    /// Largest patch normal force [kN].
    pub normal_force_max_kn: f64,
    /// Mean |ξ| of the touching patch [-].
    pub cksi_abs_mean: f64,
    /// Mean |η| of the touching patch [-].
    pub ceta_abs_mean: f64,
    /// Mean |φ| of the touching patch [1/m].
    pub cphi_abs_mean_per_m: f64,
    /// Largest T-gamma [N].
    pub t_gamma_max_n: f64,
    /// Wear number: energy dissipated per metre travelled, the distance mean of T-gamma [J/m].
    pub wear_number_j_per_m: f64,
    /// Wear number over the circular arcs only (steady curving), if the layout has any [J/m].
    pub arc_wear_number_j_per_m: Option<f64>,
    /// The same without the spin term, Fx ξ + Fy η, as seeds 001 and 004 define it [J/m].
    pub arc_wear_number_without_spin_j_per_m: Option<f64>,
    /// The part of the wear number dissipated in flange / gauge-face patches (contact
    /// angle above the start of the friction blend, 0.35 rad) [J/m].
    pub flange_wear_number_j_per_m: f64,
    /// Share of the distance with a patch on the flange (contact angle above the friction blend) [-].
    pub flange_contact_share: f64,
    /// Resistive torque of the wheel's axlebox bearing at its mean load and
    /// mean lateral force (lubricants-2022 §4.6, [`crate::vehicle::bearing`]; the
    /// wheel's longitudinal creep force is left out of the radial load, which
    /// it raises by 2 % at Tx = 0.2 Q) [N m]; null where a load is outside the model's range.
    pub bearing_torque_mean_nm: Option<f64>,
    /// ... at its largest load and largest outward lateral force, an upper
    /// bound of the pass's torque (it grows with both) [N m].
    pub bearing_torque_max_nm: Option<f64>,
    /// Power the bearing dissipates at the mean torque [W].
    pub bearing_power_mean_w: Option<f64>,
}

/// Summary of one wheelset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxleReport {
    /// Wheelset number, 1 = leading.
    pub wheelset: usize,
    /// Largest track-shift force |ΣY| [kN].
    pub sum_y_max_kn: f64,
    /// Prud'homme's limit 0.85 (10 + P/3) for the static axle load P [kN].
    pub prudhomme_limit_kn: f64,
    /// Largest angle of attack |ψ| [mrad].
    pub attack_angle_max_mrad: f64,
    /// Largest lateral displacement relative to the rails (their mean position) [mm].
    pub lateral_displacement_max_mm: f64,
    /// Weinstock's criterion: the largest 2 m sliding mean of the sum of
    /// the two wheels' |Y/Q| [-] (the window of Nadal's Y/Q, EN 14363).
    pub weinstock_2m_max: f64,
    /// Weinstock's limit: Nadal's at the flange friction plus the tread friction [-].
    pub weinstock_limit: f64,
}

/// The result of one pass.
#[derive(Debug, Clone)]
pub struct PassResult {
    vehicle: String,
    track: String,
    speed: f64,
    time_step: f64,
    nadal_limit: f64,
    weinstock_limit: f64,
    /// Shift towards each wheel's rail (left, right) beyond which its flange has climbed [m].
    climb_shift: [f64; 2],
    axle_load: f64,
    /// The axlebox bearing, the wheels' angular speed [rad/s] and the static axlebox load [N].
    bearing: (Bearing, f64, f64),
    wheelset_bodies: Vec<usize>,
    wheels: Vec<[WheelStats; 2]>,
    axles: Vec<AxleStats>,
    /// Where the settling stretch starts and its second half starts [m], if kept.
    pub(crate) settle: Option<(f64, f64)>,
    /// Per wheelset: least and largest lateral displacement over the settling
    /// stretch's first half, then its second [m].
    settling: Vec<[f64; 4]>,
    derailment: Option<String>,
    /// FASTSIM samples of every patch, every wear interval.
    pub wear_samples: Vec<WearSample>,
    /// Every step, when asked for.
    pub timeseries: Vec<TimeSample>,
    /// Patch evaluations (normal and tangential problem of one patch) in the dynamics.
    pub contact_evaluations: u64,
}

/// The JSON form of a pass result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassSummary {
    /// Vehicle name.
    pub vehicle: String,
    /// Track layout name.
    pub track: String,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Distance travelled [m].
    pub distance_m: f64,
    /// Integration time step [s].
    pub time_step_s: f64,
    /// Whether a derailment criterion was exceeded.
    pub derailment: bool,
    /// Which one, and where.
    pub derailment_reason: Option<String>,
    /// One object per wheel, leading wheelset first, left then right.
    pub wheels: Vec<WheelReport>,
    /// One object per wheelset.
    pub axles: Vec<AxleReport>,
}

impl PassResult {
    pub(crate) fn new(
        vehicle: &Vehicle,
        layout: &Layout,
        params: &PassParameters,
        time_step: f64,
        climb_shift: [f64; 2],
    ) -> Self {
        let n = vehicle.wheelsets.len();
        Self {
            vehicle: vehicle.name.clone(),
            track: layout.name().to_string(),
            speed: params.speed,
            time_step,
            nadal_limit: nadal_limit(params.friction.flange),
            weinstock_limit: weinstock_limit(params.friction.flange, params.friction.tread),
            climb_shift,
            axle_load: 2.0 * vehicle.static_wheel_load(),
            bearing: (
                vehicle.bearing,
                params.speed / vehicle.wheel_radius,
                vehicle.static_axlebox_load(),
            ),
            wheelset_bodies: vehicle.wheelsets.clone(),
            wheels: vec![Default::default(); n],
            axles: vec![AxleStats::default(); n],
            settle: None,
            settling: vec![
                [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY
                ];
                n
            ],
            derailment: None,
            wear_samples: Vec::new(),
            timeseries: Vec::new(),
            contact_evaluations: 0,
        }
    }

    /// Appends the state of this step to the time series.
    pub(super) fn push_time_sample(
        &mut self,
        state: &[f64],
        wheels: &[[Option<WheelState>; 2]],
        s: f64,
    ) {
        let wheelsets = self
            .wheelset_bodies
            .iter()
            .map(|&b| (state[2 * b], state[2 * b + 1]))
            .collect();
        let wheels = wheels
            .iter()
            .map(|sides| {
                sides.map(|w| w.map_or((0.0, 0.0, 0.0), |w| (w.load, w.lateral(), w.t_gamma())))
            })
            .collect();
        self.timeseries.push(TimeSample {
            s,
            wheelsets,
            wheels,
        });
    }

    /// The time series as CSV: `s_m`, then per wheelset `wsN_y_mm,wsN_yaw_mrad`
    /// and per wheel `wsN_{left,right}_{q_kn,y_kn,t_gamma_n}`.
    pub fn timeseries_csv(&self) -> String {
        let mut out = String::from("s_m");
        for w in 1..=self.wheelset_bodies.len() {
            out.push_str(&format!(",ws{w}_y_mm,ws{w}_yaw_mrad"));
            for side in ["left", "right"] {
                out.push_str(&format!(
                    ",ws{w}_{side}_q_kn,ws{w}_{side}_y_kn,ws{w}_{side}_t_gamma_n"
                ));
            }
        }
        out.push('\n');
        for t in &self.timeseries {
            out.push_str(&format!("{:.4}", t.s));
            for (&(y, psi), wheels) in t.wheelsets.iter().zip(&t.wheels) {
                out.push_str(&format!(",{:.4},{:.4}", y * 1e3, psi * 1e3));
                for (q, lat, tg) in wheels {
                    out.push_str(&format!(",{:.3},{:.3},{:.2}", q / 1e3, lat / 1e3, tg));
                }
            }
            out.push('\n');
        }
        out
    }

    /// Adds one step of length `ds` [m] at vehicle position `s` [m];
    /// `in_arc[w]` tells whether wheelset w is in a circular arc.
    pub(super) fn record(
        &mut self,
        state: &[f64],
        wheels: &[[Option<WheelState>; 2]],
        in_arc: &[bool],
        s: f64,
        ds: f64,
    ) {
        for (w, sides) in wheels.iter().enumerate() {
            let body = self.wheelset_bodies[w];
            let psi = state[2 * body + 1];
            let (mut sum_y, mut abs_yq) = (0.0, 0.0);
            for (k, side) in Side::BOTH.into_iter().enumerate() {
                let Some(ws) = &sides[k] else { continue };
                let st = &mut self.wheels[w][k];
                let lateral = ws.lateral();
                sum_y += lateral;
                let y_out = -side.sign() * lateral;
                let yq = if ws.load > 0.0 { y_out / ws.load } else { 0.0 };
                st.distance += ds;
                st.q_sum += ws.load * ds;
                st.q_max = st.q_max.max(ws.load);
                st.q_min = Some(st.q_min.map_or(ws.load, |q| q.min(ws.load)));
                if ws.load < UNLOADED * 0.5 * self.axle_load && self.derailment.is_none() {
                    let share = ws.load / (0.5 * self.axle_load);
                    self.derailment = Some(Derailment::Unloaded { share }.reason(w, side, s));
                }
                st.y_max = st.y_max.max(y_out);
                st.y_sum += y_out * ds;
                st.yq_sum += yq * ds;
                st.yq_max = st.yq_max.max(yq);
                if let Some(mean) = st.yq_window.push(ds, yq) {
                    st.yq_mean_max = st.yq_mean_max.max(mean);
                    if mean > self.nadal_limit && self.derailment.is_none() {
                        let limit = self.nadal_limit;
                        self.derailment =
                            Some(Derailment::Nadal { mean, limit }.reason(w, side, s));
                    }
                }
                abs_yq += yq.abs();
                if let Some(p) = &ws.patches[0] {
                    st.creep_sum[0] += p.creepage[0].abs() * ds;
                    st.creep_sum[1] += p.creepage[1].abs() * ds;
                    st.creep_sum[2] += p.creepage[2].abs() * ds;
                }
                st.normal_max = ws
                    .patches
                    .iter()
                    .flatten()
                    .map(|p| p.normal)
                    .fold(st.normal_max, f64::max);
                let tg = ws.t_gamma();
                st.t_gamma_sum += tg * ds;
                if in_arc[w] {
                    st.arc_distance += ds;
                    st.arc_t_gamma_sum += tg * ds;
                    st.arc_t_gamma_no_spin_sum += ws
                        .patches
                        .iter()
                        .flatten()
                        .map(|p| p.t_gamma_without_spin)
                        .sum::<f64>()
                        * ds;
                }
                st.t_gamma_flange_sum += ws
                    .patches
                    .iter()
                    .flatten()
                    .filter(|p| p.patch.point.contact_angle > FLANGE_BLEND_START)
                    .map(|p| p.t_gamma)
                    .sum::<f64>()
                    * ds;
                st.t_gamma_max = st.t_gamma_max.max(tg);
                if ws
                    .patches
                    .iter()
                    .flatten()
                    .any(|p| p.patch.point.contact_angle > FLANGE_BLEND_END)
                {
                    st.flange_distance += ds;
                }
                let climb = self.climb_shift[k];
                if side.sign() * ws.shift > climb && self.derailment.is_none() {
                    let shift = ws.shift;
                    self.derailment =
                        Some(Derailment::Climbing { shift, climb }.reason(w, side, s));
                }
            }
            // Displacement relative to the rails (their mean lateral position), as a track engineer measures it.
            let relative = sides.iter().flatten().map(|s| s.shift).sum::<f64>()
                / sides.iter().flatten().count().max(1) as f64;
            let axle = &mut self.axles[w];
            axle.sum_y_max = axle.sum_y_max.max(sum_y.abs());
            axle.attack_max = axle.attack_max.max(psi.abs());
            axle.lateral_max = axle.lateral_max.max(relative.abs());
            if let Some(mean) = axle.weinstock_window.push(ds, abs_yq) {
                axle.weinstock_max = axle.weinstock_max.max(mean);
            }
            if let Some((from, split)) = self.settle {
                let half = if s >= split {
                    Some(2)
                } else {
                    (s >= from).then_some(0)
                };
                if let Some(k) = half {
                    let e = &mut self.settling[w];
                    e[k] = e[k].min(relative);
                    e[k + 1] = e[k + 1].max(relative);
                }
            }
        }
    }

    /// Sets the statistics of wheel `k` (0 left, 1 right) of wheelset `w`,
    /// as a backend that integrated the pass computed them.
    pub(crate) fn set_wheel(&mut self, w: usize, k: usize, stats: WheelStats) {
        self.wheels[w][k] = stats;
    }

    /// Sets wheelset `w`'s statistics, as a backend that integrated the pass computed them.
    pub(crate) fn set_axle(&mut self, w: usize, stats: AxleStats) {
        self.axles[w] = stats;
    }

    /// Sets wheelset `w`'s settling extremes (see [`Self::settling`]), as a backend computed them.
    pub(crate) fn set_settling(&mut self, w: usize, extremes: [f64; 4]) {
        self.settling[w] = extremes;
    }

    /// Half the peak-to-peak lateral displacement [m] of wheelset `w` over
    /// the first and the second half of the settling stretch
    /// (`PassParameters::settle_from`); `None` where the pass kept none or
    /// ended (derailed) before the second half.
    pub fn settling(&self, w: usize) -> Option<(f64, f64)> {
        let e = self.settling.get(w)?;
        self.settle?;
        (e[3] >= e[2]).then(|| (0.5 * (e[1] - e[0]).max(0.0), 0.5 * (e[3] - e[2])))
    }

    /// Marks the pass derailed (the first reason is kept).
    /// Distance the vehicle travelled [m] (to its end, or to where it derailed).
    pub fn distance(&self) -> f64 {
        self.wheels.first().map_or(0.0, |w| w[0].distance)
    }

    pub(crate) fn derailed(&mut self, reason: String) {
        self.derailment.get_or_insert(reason);
    }

    /// Whether a derailment criterion was exceeded, and which.
    pub fn derailment(&self) -> Option<&str> {
        self.derailment.as_deref()
    }

    /// The JSON-ready summary.
    pub fn summary(&self) -> PassSummary {
        let p_kn = self.axle_load / 1e3;
        let mut wheels = Vec::new();
        for (w, sides) in self.wheels.iter().enumerate() {
            for (k, side) in Side::BOTH.into_iter().enumerate() {
                let st = &sides[k];
                let d = st.distance.max(f64::MIN_POSITIVE);
                let (bearing, omega, static_axlebox) = self.bearing;
                let torque = |q: f64, y: f64| {
                    let load = BearingLoad {
                        vertical: q,
                        longitudinal: 0.0,
                        lateral: y,
                        static_axlebox,
                    };
                    bearing.torque(omega, &load).ok()
                };
                let mean = torque(st.q_sum / d, st.y_sum / d);
                let max = torque(st.q_max, st.y_max);
                wheels.push(WheelReport {
                    wheelset: w + 1,
                    side: side.name(),
                    q_max_kn: st.q_max / 1e3,
                    q_min_kn: st.q_min.unwrap_or(0.0) / 1e3,
                    q_mean_kn: st.q_sum / d / 1e3,
                    y_max_kn: st.y_max / 1e3,
                    y_mean_kn: st.y_sum / d / 1e3,
                    y_over_q_mean: st.yq_sum / d,
                    y_over_q_max: st.yq_max,
                    y_over_q_2m_max: st.yq_mean_max,
                    nadal_limit: self.nadal_limit,
                    normal_force_max_kn: st.normal_max / 1e3,
                    cksi_abs_mean: st.creep_sum[0] / d,
                    ceta_abs_mean: st.creep_sum[1] / d,
                    cphi_abs_mean_per_m: st.creep_sum[2] / d,
                    t_gamma_max_n: st.t_gamma_max,
                    wear_number_j_per_m: st.t_gamma_sum / d,
                    flange_wear_number_j_per_m: st.t_gamma_flange_sum / d,
                    arc_wear_number_j_per_m: (st.arc_distance > 0.0)
                        .then(|| st.arc_t_gamma_sum / st.arc_distance),
                    arc_wear_number_without_spin_j_per_m: (st.arc_distance > 0.0)
                        .then(|| st.arc_t_gamma_no_spin_sum / st.arc_distance),
                    flange_contact_share: st.flange_distance / d,
                    bearing_torque_mean_nm: mean.map(|t| t.total_nm),
                    bearing_torque_max_nm: max.map(|t| t.total_nm),
                    bearing_power_mean_w: mean.map(|t| t.power()),
                });
            }
        }
        let axles = self
            .axles
            .iter()
            .enumerate()
            .map(|(w, a)| AxleReport {
                wheelset: w + 1,
                sum_y_max_kn: a.sum_y_max / 1e3,
                prudhomme_limit_kn: 0.85 * (10.0 + p_kn / 3.0),
                attack_angle_max_mrad: a.attack_max * 1e3,
                lateral_displacement_max_mm: a.lateral_max * 1e3,
                weinstock_2m_max: a.weinstock_max,
                weinstock_limit: self.weinstock_limit,
            })
            .collect();
        PassSummary {
            vehicle: self.vehicle.clone(),
            track: self.track.clone(),
            speed_kmh: self.speed * 3.6,
            distance_m: self.wheels.first().map_or(0.0, |w| w[0].distance),
            time_step_s: self.time_step,
            derailment: self.derailment.is_some(),
            derailment_reason: self.derailment.clone(),
            wheels,
            axles,
        }
    }
}
