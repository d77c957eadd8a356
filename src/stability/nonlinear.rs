//! The nonlinear critical speed by lubricants-2022's procedure (§5.1): the vehicle
//! runs at constant speed on straight track; after 30 m a lateral kick —
//! one 1 m sine wave of both rails, 1 to 7 mm — disturbs it; the run is
//! stable when the leading wheelset's oscillation dies away, unstable when
//! it settles on a limit cycle. Speeds go down from 50 m/s in 1 m/s steps;
//! the nonlinear critical speed is the lowest speed at which some kick
//! still ends on a limit cycle (the turning point of the subcritical Hopf
//! bifurcation). Every (speed × kick) run is one pass of one batch, which
//! a backend integrates at once: this module builds the batch and reads
//! its results, the caller runs it.

use crate::contact::friction::Friction;
use crate::error::{Result, check_range};
use crate::pass::{PassContact, PassParameters, PassResult, PassSetup, WearWindow};
use crate::track::{Alignment, Layout};
use crate::vehicle::Vehicle;

/// The procedure's settings; the defaults are lubricants-2022's.
#[derive(Debug, Clone, PartialEq)]
pub struct HuntingParameters {
    /// Highest speed [m/s] (50).
    pub top_speed: f64,
    /// Lowest speed [m/s] run (10).
    pub lowest_speed: f64,
    /// Speed step [m/s] (1).
    pub speed_step: f64,
    /// Kick amplitudes [m] (1 to 7 mm).
    pub kicks: Vec<f64>,
    /// Where the kick's wave starts [m] (30).
    pub kick_at: f64,
    /// The kick's wavelength [m] (1).
    pub kick_wavelength: f64,
    /// Straight track run after the kick [m] (300): the last 200 m, in
    /// two halves, tell a decaying oscillation from a limit cycle.
    pub run_after_kick: f64,
    /// Wheel–rail friction [-] (0.4).
    pub friction: f64,
    /// Least half peak-to-peak lateral displacement [m] of a limit cycle
    /// over the last 100 m (0.5 mm): smaller ones have died away.
    pub cycle_threshold: f64,
}

impl Default for HuntingParameters {
    fn default() -> Self {
        Self {
            top_speed: 50.0,
            lowest_speed: 10.0,
            speed_step: 1.0,
            kicks: (1..=7).map(|k| k as f64 * 1e-3).collect(),
            kick_at: 30.0,
            kick_wavelength: 1.0,
            run_after_kick: 300.0,
            friction: 0.4,
            cycle_threshold: 5e-4,
        }
    }
}

/// How one run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// The oscillation died away; its half peak-to-peak over the last 100 m [m].
    Decayed(f64),
    /// A limit cycle of this half peak-to-peak amplitude [m].
    LimitCycle(f64),
    /// The wheelset left the rail before the settling stretch (counted as unstable).
    Derailed,
}

impl Outcome {
    /// Whether the run is unstable.
    pub fn unstable(self) -> bool {
        !matches!(self, Outcome::Decayed(_))
    }
}

/// The bifurcation table: every run's outcome, speeds highest first.
#[derive(Debug, Clone, PartialEq)]
pub struct Bifurcation {
    /// Speeds [m/s], highest first.
    pub speeds: Vec<f64>,
    /// Kick amplitudes [m].
    pub kicks: Vec<f64>,
    /// Outcomes, speed-major.
    pub outcomes: Vec<Vec<Outcome>>,
}

impl Bifurcation {
    /// The nonlinear critical speed [m/s]: going down from the top speed,
    /// the last speed at which some kick ends unstable before a speed at
    /// which none does; `None` if the top speed is already stable for
    /// every kick.
    pub fn critical_speed(&self) -> Option<f64> {
        let mut last = None;
        for (v, row) in self.speeds.iter().zip(&self.outcomes) {
            if row.iter().any(|o| o.unstable()) {
                last = Some(*v);
            } else {
                break;
            }
        }
        last
    }

    /// The table as CSV: `speed_m_per_s`, then per kick the limit cycle's
    /// amplitude in mm (empty where the run died away, `derailed` where it derailed).
    pub fn csv(&self) -> String {
        let mut out = String::from("speed_m_per_s");
        for k in &self.kicks {
            out.push_str(&format!(",kick_{:.1}_mm_cycle_mm", k * 1e3));
        }
        out.push('\n');
        for (v, row) in self.speeds.iter().zip(&self.outcomes) {
            out.push_str(&format!("{v}"));
            for o in row {
                match o {
                    Outcome::Decayed(_) => out.push(','),
                    Outcome::LimitCycle(a) => out.push_str(&format!(",{:.3}", a * 1e3)),
                    Outcome::Derailed => out.push_str(",derailed"),
                }
            }
            out.push('\n');
        }
        out
    }
}

/// The straight track with one kick per amplitude, ready to run a vehicle.
pub struct Hunting {
    /// The settings.
    pub params: HuntingParameters,
    layout: Layout,
    kicks: Vec<Alignment>,
}

impl Hunting {
    /// The track of `params`.
    pub fn new(params: HuntingParameters) -> Result<Self> {
        check_range(
            "top speed [m/s]",
            params.top_speed,
            1.0,
            150.0,
            "1 to 150 m/s",
        )?;
        check_range(
            "lowest speed [m/s]",
            params.lowest_speed,
            1.0,
            params.top_speed,
            "1 m/s up to the top speed",
        )?;
        check_range(
            "speed step [m/s]",
            params.speed_step,
            0.1,
            50.0,
            "0.1 to 50 m/s",
        )?;
        check_range(
            "run after the kick [m]",
            params.run_after_kick,
            50.0,
            5000.0,
            "50 m to 5 km",
        )?;
        check_range(
            "limit-cycle threshold [m]",
            params.cycle_threshold,
            1e-5,
            0.01,
            "0.01 to 10 mm",
        )?;
        if params.kicks.is_empty() {
            return Err(crate::Error::Parameter {
                name: "kick amplitudes",
                value: 0.0,
                expected: "at least one",
            });
        }
        let length = params.kick_at + params.kick_wavelength + params.run_after_kick;
        let layout = Layout::straight(length)?;
        let kicks = params
            .kicks
            .iter()
            .map(|&a| {
                Alignment::single_wave(params.kick_at, params.kick_wavelength, a, length + 10.0)
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            params,
            layout,
            kicks,
        })
    }

    /// The speeds [m/s], highest first.
    pub fn speeds(&self) -> Vec<f64> {
        let p = &self.params;
        let n = ((p.top_speed - p.lowest_speed) / p.speed_step + 1e-9).floor() as usize;
        (0..=n)
            .map(|k| p.top_speed - k as f64 * p.speed_step)
            .collect()
    }

    /// One pass setup per kick: `vehicle` on the kicked track with `contact`.
    pub fn setups<'a>(&'a self, vehicle: &'a Vehicle, contact: &PassContact) -> Vec<PassSetup<'a>> {
        self.kicks
            .iter()
            .map(|k| {
                PassSetup::with_contact(vehicle, &self.layout, contact).with_alignment(k.clone())
            })
            .collect()
    }

    /// The batch: every speed (highest first) × every kick, with `setups` from [`Self::setups`].
    pub fn jobs<'s, 'a>(
        &self,
        setups: &'s [PassSetup<'a>],
        vehicle: &Vehicle,
    ) -> Result<Vec<(&'s PassSetup<'a>, PassParameters)>> {
        let friction = Friction::constant(self.params.friction)?;
        // The settling stretch: the last 200 m the vehicle's centre covers.
        let x_max = vehicle
            .bodies
            .iter()
            .map(|b| b.x)
            .fold(f64::NEG_INFINITY, f64::max);
        let settle_from = self.layout.length() - x_max - 200.0;
        let mut jobs = Vec::new();
        for v in self.speeds() {
            for setup in setups {
                let mut p = PassParameters::new(v, friction);
                p.settle_from = Some(settle_from);
                // No wear samples: a stability run needs none.
                p.wear_window = Some(WearWindow {
                    from: 0.0,
                    to: 0.0,
                    wheelsets: 0,
                });
                jobs.push((setup, p));
            }
        }
        Ok(jobs)
    }

    /// The bifurcation table from the batch's results (in [`Self::jobs`]' order).
    pub fn table(&self, results: &[PassResult]) -> Result<Bifurcation> {
        let speeds = self.speeds();
        let n = self.params.kicks.len();
        if results.len() != speeds.len() * n {
            return Err(crate::Error::Simulation(format!(
                "{} hunting runs came back, {} were asked",
                results.len(),
                speeds.len() * n
            )));
        }
        let outcomes = results
            .chunks(n)
            .map(|row| {
                row.iter()
                    // A criterion that fired in the kick's transient does not end the
                    // run; one that left no settling stretch did.
                    .map(|r| match r.settling(0) {
                        None => Outcome::Derailed,
                        Some((first, second)) => {
                            if second >= self.params.cycle_threshold && second >= 0.9 * first {
                                Outcome::LimitCycle(second)
                            } else {
                                Outcome::Decayed(second)
                            }
                        }
                    })
                    .collect()
            })
            .collect();
        Ok(Bifurcation {
            speeds,
            kicks: self.params.kicks.clone(),
            outcomes,
        })
    }
}
