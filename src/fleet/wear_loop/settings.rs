//! The wear loop's numerical settings as presets: `reference` (the
//! settings every result up to issue 22 was computed with and validated
//! against, [`LoopParameters::default`]'s) and `fast` (the same physics
//! with fewer wear samples, staggered from step to step, and the
//! trapezoidal profile update, to lie inside the reference's own numerical
//! spread: [`SpreadCheck`](super::SpreadCheck); docs/performance.md gives
//! the measurements).

use super::LoopParameters;
use serde::{Deserialize, Serialize};

/// A preset of the loop's numerical settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Settings {
    /// Euler steps of 0.1 mm, FASTSIM wear samples every 0.1 m of every pass.
    Reference,
    /// Trapezoidal steps of 0.1 mm, wear samples every
    /// [`FAST_WEAR_INTERVAL`], staggered from step to step (Euler at
    /// 0.5 m with fixed samples spread too wide on `mountain`;
    /// docs/performance.md).
    Fast,
}

/// How one step's wear rate makes the next profile.
///
/// The loop integrates dA/dx = r(A): the worn area `A` on each wheel's
/// grid against the distance run `x`, with the wear rate per metre `r`
/// that one set of the route's passes gives on the profiles worn by `A`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ProfileUpdate {
    /// Forward Euler: A₁ = A₀ + h·r(A₀), h from the largest step. First
    /// order; every result up to issue 22.
    Euler,
    /// The trapezoidal rule with its end rate on a predicted profile, in
    /// predict–evaluate–correct form, one set of passes a step as Euler:
    /// the passes run on the predicted profiles A* = Aₙ + h·rₙ, and
    /// Aₙ₊₁ = Aₙ + h·(rₙ + r(A*))/2, where rₙ is the previous step's
    /// r(A*) (the first step is Euler's). Second order in h, and each step
    /// averages two sets of passes on profiles a step apart, against the
    /// step-to-step scatter of a rate that one realisation of the route's
    /// dynamics gives. Measured (docs/performance.md): at the same largest
    /// step it takes more steps than Euler (the rate's peak on a predicted
    /// profile is higher), at twice it 10–40 % fewer.
    Trapezoid,
}

impl ProfileUpdate {
    /// Its name on the command line and in the docs.
    pub fn name(self) -> &'static str {
        match self {
            ProfileUpdate::Euler => "euler",
            ProfileUpdate::Trapezoid => "trapezoid",
        }
    }
}

/// The fast settings' distance between wear samples [m]: a route-averaged
/// wear distribution does not need the 0.1 m that resolves a 10 mm patch
/// over a 1 m wave (the samples are summed over hundreds of metres of
/// each section, and the dynamics between them are integrated as before).
pub const FAST_WEAR_INTERVAL: f64 = 0.5;

impl Settings {
    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Settings::Reference => "reference",
            Settings::Fast => "fast",
        }
    }

    /// `params` with this preset's largest step [m], wear-sample spacing
    /// [m] and places, and profile update.
    pub fn applied(self, params: LoopParameters) -> LoopParameters {
        let (max_step_depth, wear_interval, update, staggered_samples) = match self {
            Settings::Reference => (0.1e-3, 0.1, ProfileUpdate::Euler, false),
            Settings::Fast => (0.1e-3, FAST_WEAR_INTERVAL, ProfileUpdate::Trapezoid, true),
        };
        LoopParameters {
            max_step_depth,
            wear_interval,
            update,
            staggered_samples,
            ..params
        }
    }
}
