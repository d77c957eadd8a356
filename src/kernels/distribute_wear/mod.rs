//! The `distribute_wear` kernel (`shaders/distribute_wear.wgsl`): each
//! wear sample's conformal band and its strips laid onto the wheel's and
//! the rail's grid of its pass (the model in `crate::wear::distribute`),
//! one invocation per wear sample. CPU twin: [`cpu::distribute_wear`].
//! A pass's samples whose contact points agree to 0.01 mm share the band
//! of the first of them (the same points recur; the search is the costly
//! part): on the CPU by a cache, in the kernel by the first sample's point
//! and angle, which the host finds ([`band_sources`]).

pub mod cpu;
pub mod gpu;
pub mod records;

use crate::contact::Side;
use crate::pass::{StripLayout, WearSample};
use crate::wear::distribute::{Heights, LateralGrid, ProfileWear};
use std::collections::HashMap;

/// The kernel's name (its entry point).
pub const NAME: &str = "distribute_wear";

/// Gap up to which the surfaces beside a contact point are searched for
/// the contact band [m]: above ε times any wheel's elastic approach.
pub const GAP_SEARCH: f64 = 0.2e-3;

/// Resolution at which two samples' contact points count as one for the band search [m].
const BAND_POINT: f64 = 1e-5;

/// The band-search key of a sample: its side and contact points to [`BAND_POINT`].
fn band_key(s: &WearSample) -> (Side, i64, i64) {
    let at = |y: f64| (y / BAND_POINT).round() as i64;
    (s.side, at(s.y_wheel), at(s.y_rail))
}

/// For each of a pass's `samples`, the index of the first sample laid on
/// an ellipse with its band-search key: the one whose point and angle its
/// band is searched from (a non-Hertzian patch's sample, which has no
/// band, its own).
pub fn band_sources(samples: &[&WearSample]) -> Vec<usize> {
    let mut first = HashMap::new();
    (0..samples.len())
        .map(|k| match samples[k].layout {
            StripLayout::Ellipse => *first.entry(band_key(samples[k])).or_insert(k),
            StripLayout::Patch { .. } => k,
        })
        .collect()
}

/// The surfaces and grids a step's wear samples are laid onto: one
/// wheelset's wheels and the track's rails, left then right.
#[derive(Debug, Clone)]
pub struct WearSurfaces {
    /// The wheels' heights.
    pub wheel_heights: [Heights; 2],
    /// The rails' heights.
    pub rail_heights: [Heights; 2],
    /// The wheels' grid.
    pub wheel_grid: LateralGrid,
    /// The rails' grids.
    pub rail_grids: [LateralGrid; 2],
}

/// A batch of passes' wear samples (their strips solved) to lay onto the
/// grids of `surfaces`: per pass the samples that count and the distance
/// each stands for [m].
pub struct WearBatch<'s> {
    /// Where they go.
    pub surfaces: &'s WearSurfaces,
    /// Per pass: its samples and the distance each stands for [m].
    pub passes: Vec<(Vec<&'s WearSample>, f64)>,
}

/// One pass's wear on the grids: cross-section area removed from each
/// cell [m²], per metre travelled on the wheels (summed over the pass's
/// wheelsets), per wheel passing on the rails, over the pass's samples.
#[derive(Debug, Clone, PartialEq)]
pub struct PassWearGrids {
    /// Left and right wheel.
    pub wheels: [ProfileWear; 2],
    /// Left and right rail.
    pub rails: [ProfileWear; 2],
}
