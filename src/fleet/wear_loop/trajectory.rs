//! One wear history under a [`WearLoop`](super::WearLoop): the profiles
//! and gauges of a wheelset type's wheels step by step from a start, and
//! its state as a checkpoint holds it.

use super::gauges::{Forecast, StepRecord};
use crate::error::{Error, Result};
use crate::profile::Profile;
use crate::wear::distribute::{ProfileWear, worn};
use serde::{Deserialize, Serialize};

/// A wheelset's two profiles (left, right) as points (y, z) [m].
pub type ProfilePair = [Vec<(f64, f64)>; 2];

/// One wear history: the profiles and gauges of a wheelset type's wheels,
/// step by step, from a start (the design, or a measured profile) until a
/// limit or its stopping distance.
#[derive(Debug)]
pub struct Trajectory {
    /// The profiles the wear is taken from (resampled on the wear grid).
    pub(super) start: [Profile; 2],
    /// Area worn from `start` so far on each wheel.
    pub(super) worn_area: [ProfileWear; 2],
    /// The current profiles.
    pub(super) profiles: [Profile; 2],
    /// The trapezoidal update's prediction for the next step and the
    /// profiles its passes run on; `None` under Euler and before the first step.
    pub(super) predicted: Option<(Prediction, [Profile; 2])>,
    /// Every step, the start first.
    pub steps: Vec<StepRecord>,
    /// The first limit crossed.
    pub forecast: Option<Forecast>,
    /// Passes run.
    pub passes: usize,
    /// Derailment notes of passes (they still count).
    pub warnings: Vec<String>,
    /// Rail wear of each section summed over the distance run [m² per MGT × m].
    pub(super) rail_sum: Vec<[ProfileWear; 2]>,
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

/// The trapezoidal update's prediction of a step
/// ([`ProfileUpdate::Trapezoid`](super::ProfileUpdate)): the step's passes
/// run on the profiles worn by `step` × `rates` more than the trajectory's
/// ([`predicted_profiles`]), and the step ends at its worn area plus
/// `step` × the mean of `rates` and the passes' rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// The wear rate of the prediction (the previous step's end rate), per
    /// metre travelled [m² per node / m].
    pub rates: [ProfileWear; 2],
    /// Each section's rail wear at that rate [m² per node / MGT].
    pub rails: Vec<[ProfileWear; 2]>,
    /// The step's length [m].
    pub step: f64,
}

/// The profiles `prediction` predicts for wheels worn by `worn_area` from
/// `start`: worn by its step at its rate more.
pub(super) fn predicted_profiles(
    start: &[Profile; 2],
    worn_area: &[ProfileWear; 2],
    prediction: &Prediction,
) -> Result<[Profile; 2]> {
    let mut area = worn_area.clone();
    for side in 0..2 {
        area[side].add_scaled(&prediction.rates[side], prediction.step);
    }
    let name = format!("{} predicted", start[0].name());
    Ok([
        worn(&start[0], &area[0], name.clone())?,
        worn(&start[1], &area[1], name)?,
    ])
}

/// Profiles as a checkpoint holds them: name and points.
fn as_points(profiles: &[Profile; 2]) -> [(String, Vec<(f64, f64)>); 2] {
    profiles
        .clone()
        .map(|p| (p.name().to_string(), p.points().to_vec()))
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
    /// The trapezoidal update's prediction for the next step.
    #[serde(default)]
    pub predicted: Option<Prediction>,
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
            steps: self.steps.clone(),
            ..self.state_without_steps()
        }
    }

    /// Its state now without its step records (the cache keeps the state
    /// a trajectory had before its last step this way: its records are
    /// the finished trajectory's but the last).
    pub fn state_without_steps(&self) -> TrajectoryState {
        TrajectoryState {
            profiles: as_points(&self.profiles),
            worn_area: self.worn_area.clone(),
            predicted: self.predicted.as_ref().map(|(p, _)| p.clone()),
            steps: Vec::new(),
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
    /// same trajectory as the one `state` was taken of. On an error the
    /// trajectory is as it was.
    pub fn restore(&mut self, state: TrajectoryState) -> Result<()> {
        let kind = self.start[0].kind();
        let [(l, lp), (r, rp)] = state.profiles;
        let profiles = [Profile::new(l, kind, &lp)?, Profile::new(r, kind, &rp)?];
        let rates = state.predicted.iter().flat_map(|p| &p.rates);
        for (i, w) in state.worn_area.iter().chain(rates).enumerate() {
            let own = &self.worn_area[i % 2].grid;
            if w.grid != *own {
                return Err(Error::Simulation(format!(
                    "a checkpoint's wear grid ({} nodes from {} m) is not the trajectory's ({} from {} m)",
                    w.grid.n, w.grid.y0, own.n, own.y0
                )));
            }
        }
        let predicted = match state.predicted {
            Some(p) => {
                let predicted = predicted_profiles(&self.start, &state.worn_area, &p)?;
                Some((p, predicted))
            }
            None => None,
        };
        self.profiles = profiles;
        self.predicted = predicted;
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

impl Trajectory {
    pub(super) fn stop_with(&mut self, e: Error) {
        self.done = true;
        self.failure = Some(e);
    }

    /// The current profiles (left, right).
    pub fn profiles(&self) -> &[Profile; 2] {
        &self.profiles
    }

    /// The profiles the next step's passes run on: the predicted ones
    /// under the trapezoidal update, else the current ones.
    pub(super) fn pass_profiles(&self) -> &[Profile; 2] {
        self.predicted.as_ref().map_or(&self.profiles, |(_, p)| p)
    }

    /// Each section's rail wear summed over the distance run, left and
    /// right rail [m² per MGT × m]: divided by the distance, the mean rail
    /// wear per MGT of this trajectory's traffic.
    pub fn rail_sums(&self) -> &[[ProfileWear; 2]] {
        &self.rail_sum
    }
}
