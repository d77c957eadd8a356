//! The wear loop's numerical settings as presets: `reference` (the
//! settings every result up to issue 22 was computed with and validated
//! against, [`LoopParameters::default`]'s) and `fast` (the same physics
//! with fewer wear samples, to lie inside the reference's own numerical
//! spread: [`SpreadCheck`](super::SpreadCheck); docs/performance.md gives
//! the measurements).

use super::LoopParameters;

/// A preset of the loop's numerical settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Settings {
    /// Steps of 0.1 mm, FASTSIM wear samples every 0.1 m of every pass.
    Reference,
    /// Steps of 0.1 mm, wear samples every [`FAST_WEAR_INTERVAL`].
    Fast,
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

    /// `params` with this preset's largest step [m] and wear-sample spacing [m].
    pub fn applied(self, params: LoopParameters) -> LoopParameters {
        let (max_step_depth, wear_interval) = match self {
            Settings::Reference => (0.1e-3, 0.1),
            Settings::Fast => (0.1e-3, FAST_WEAR_INTERVAL),
        };
        LoopParameters {
            max_step_depth,
            wear_interval,
            ..params
        }
    }
}
