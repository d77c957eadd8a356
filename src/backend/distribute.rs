//! CPU twin of the `distribute_wear` kernel (`shaders/distribute_wear.wgsl`):
//! each wear sample's conformal band and its strips laid onto the wheel's
//! and the rail's grid of its pass (the model in `crate::wear::distribute`).
//! Deliberate differences: f64, and the cells summed in floating point.
//! A pass's samples whose contact points agree to 0.01 mm share the band
//! of the first of them (the same points recur; the search is the costly
//! part): here by a cache, in the kernel by the first sample's point and
//! angle, which the host finds ([`band_sources`]).

use crate::contact::Side;
use crate::pass::WearSample;
use crate::wear::distribute::{
    Heights, LateralGrid, Placement, ProfileWear, conformal_band, rail_area_per_passage, side_gaps,
    wheel_area_per_metre,
};
use std::collections::HashMap;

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

/// For each of a pass's `samples`, the index of the first sample with its
/// band-search key: the one whose point and angle its band is searched from.
pub fn band_sources(samples: &[&WearSample]) -> Vec<usize> {
    let mut first = HashMap::new();
    (0..samples.len())
        .map(|k| *first.entry(band_key(samples[k])).or_insert(k))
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

/// Lays `samples` (each standing for `dx` [m]) onto fresh grids of `surfaces`.
pub fn distribute_wear(surfaces: &WearSurfaces, samples: &[&WearSample], dx: f64) -> PassWearGrids {
    let wheel = || ProfileWear::new(surfaces.wheel_grid.clone());
    let mut out = PassWearGrids {
        wheels: [wheel(), wheel()],
        rails: surfaces.rail_grids.clone().map(ProfileWear::new),
    };
    // The gaps beside each contact point, searched from the first sample at it.
    let mut gaps: HashMap<(Side, i64, i64), [Vec<f64>; 2]> = HashMap::new();
    for s in samples {
        // The strips run towards +y of the profile on the left wheel, −y on the right.
        let (side, direction) = match s.side {
            Side::Left => (0, 1.0),
            Side::Right => (1, -1.0),
        };
        let (wheel, rail) = (&surfaces.wheel_heights[side], &surfaces.rail_heights[side]);
        let [below, above] = gaps.entry(band_key(s)).or_insert_with(|| {
            [-1.0, 1.0].map(|sign| {
                side_gaps(
                    wheel,
                    rail,
                    s.y_wheel,
                    s.y_rail,
                    s.contact_angle,
                    sign,
                    GAP_SEARCH,
                )
            })
        });
        let band = conformal_band(below, above, s.approach);
        let at = |y_centre, surface| Placement {
            y_centre,
            b: s.b,
            angle: s.contact_angle,
            direction,
            band,
            surface,
        };
        // Wheel: area per metre travelled, over the circumference; rail: per wheel passing.
        out.wheels[side].add_patch(&at(s.y_wheel, (wheel, -1.0)), &s.strip_mass, |m| {
            wheel_area_per_metre(m, s.rolling_radius) * dx
        });
        out.rails[side].add_patch(&at(s.y_rail, (rail, 1.0)), &s.strip_mass, |m| {
            rail_area_per_passage(m) * dx
        });
    }
    out
}
