//! A finished trajectory's stop replayed for another stopping distance or
//! limit diameter shift: the steps of a trajectory do not depend on where
//! it stops, only how many of them it takes does, so the loop's own
//! stopping rule run over the recorded steps says how far the same
//! trajectory goes under the other stop ([`WearLoop::replay`]). The
//! trajectory cache reads its entries this way ([`crate::fleet::cache`]).

use super::WearLoop;
use super::gauges::{Forecast, StepRecord};

/// Where a trajectory with given steps stops under a stopping distance
/// and limit diameter shift.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// The step it stops at (the start is step 0) and how; `None` where it
    /// goes on past the last step recorded.
    pub stop: Option<Stop>,
    /// The forecast the trajectory carries with `c` step records, before
    /// the wear step that adds the next (`carried[c]`, for `c` from 1 to
    /// the records' count; `carried[0]` is `None`).
    pub carried: Vec<Option<Forecast>>,
    /// The first limit crossed where it stops, or after every record and
    /// the last one's conicity and critical speed where it goes on.
    pub end: Option<Forecast>,
}

/// A replayed stop.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// The step it stops at.
    pub at: usize,
    /// Whether the stopping distance alone stops it there: the loop cuts
    /// that step to end at the distance, so the recorded step stands for
    /// it only where it ends there exactly.
    pub by_distance: bool,
}

impl WearLoop {
    /// Whether a trajectory stops after the step that brought it to
    /// `distance` [m] with `records` step records: its limit crossed
    /// (`crossed`; when the loop runs to its limits), its stopping
    /// distance `max_distance` [m] reached, or the step count used up.
    pub(super) fn ends(
        &self,
        crossed: bool,
        distance: f64,
        max_distance: f64,
        records: usize,
    ) -> bool {
        (crossed && self.params.until_limit)
            || distance >= max_distance
            || records > self.params.max_steps
    }

    /// The loop's stopping rule run over `steps` (a trajectory's records,
    /// the start first, as this loop took them), stopping at `max_distance`
    /// [m] with the limit diameter shift `shift` [m], in the order the
    /// loop applies it: each step's record is checked against the limits
    /// when it is added (its conicity and critical speed not yet known),
    /// and again when the next step's contact model records them.
    pub fn replay(&self, steps: &[StepRecord], shift: f64, max_distance: f64) -> Replay {
        let stability = self.params.limits.critical_speed_factor.is_some();
        let mut forecast: Option<Forecast> = None;
        let mut carried = vec![None];
        let mut seen: Vec<StepRecord> = steps.iter().take(1).cloned().collect();
        for i in 1..=steps.len() {
            carried.push(forecast.clone());
            // The next step's contact model records the last record's stability.
            let last = &steps[i - 1];
            let recorded = last.conicity.is_some() || last.critical_speed.is_some();
            if let Some(s) = seen.last_mut() {
                s.conicity = last.conicity;
                s.critical_speed = last.critical_speed;
            }
            if forecast.is_none() && stability && recorded {
                forecast = self.forecast(&seen, shift);
                if forecast.is_some() && self.params.until_limit {
                    return stopped(carried, i - 1, forecast, false);
                }
            }
            let Some(next) = steps.get(i) else { break };
            seen.push(StepRecord {
                conicity: None,
                critical_speed: None,
                ..next.clone()
            });
            if forecast.is_none() {
                forecast = self.forecast(&seen, shift);
            }
            if self.ends(forecast.is_some(), next.distance, max_distance, i + 1) {
                let by_distance = next.distance >= max_distance
                    && !(forecast.is_some() && self.params.until_limit)
                    && i < self.params.max_steps;
                return stopped(carried, i, forecast, by_distance);
            }
        }
        Replay {
            stop: None,
            carried,
            end: forecast,
        }
    }
}

fn stopped(
    carried: Vec<Option<Forecast>>,
    at: usize,
    forecast: Option<Forecast>,
    by_distance: bool,
) -> Replay {
    Replay {
        stop: Some(Stop { at, by_distance }),
        carried,
        end: forecast,
    }
}
