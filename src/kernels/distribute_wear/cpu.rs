//! `distribute_wear`, the CPU twin of the kernel, in f64. Deliberate
//! differences: the cells summed in floating point, and the band search
//! shared through a cache.

use super::{GAP_SEARCH, PassWearGrids, WearBatch, WearSurfaces, band_key};
use crate::contact::Side;
use crate::pass::{StripLayout, WearSample};
use crate::wear::distribute::{
    GapSearch, Placement, ProfileWear, VIRTUAL_PENETRATION, conformal_band, rail_area_per_passage,
    wheel_area_per_metre,
};
use rayon::prelude::*;
use std::collections::HashMap;

/// Lays every pass of `batch` onto its grids.
pub fn distribute_wear(batch: &WearBatch) -> Vec<PassWearGrids> {
    batch
        .passes
        .par_iter()
        .map(|(samples, dx)| lay(batch.surfaces, samples, *dx))
        .collect()
}

/// Lays `samples` (each standing for `dx` [m]) onto fresh grids of `surfaces`.
fn lay(surfaces: &WearSurfaces, samples: &[&WearSample], dx: f64) -> PassWearGrids {
    let wheel = || ProfileWear::new(surfaces.wheel_grid.clone());
    let mut out = PassWearGrids {
        wheels: [wheel(), wheel()],
        rails: surfaces.rail_grids.clone().map(ProfileWear::new),
    };
    // The gaps beside each contact point, searched from the first sample at it.
    let mut gaps: HashMap<(Side, i64, i64), [GapSearch; 2]> = HashMap::new();
    for s in samples {
        // The strips run towards +y of the profile on the left wheel, −y on the right.
        let (side, direction) = match s.side {
            Side::Left => (0, 1.0),
            Side::Right => (1, -1.0),
        };
        let (wheel, rail) = (&surfaces.wheel_heights[side], &surfaces.rail_heights[side]);
        let (offset, band) = match s.layout {
            StripLayout::Patch { offset } => (offset, None),
            StripLayout::Ellipse => {
                let searches = gaps.entry(band_key(s)).or_insert_with(|| {
                    [-1.0, 1.0].map(|sign| {
                        GapSearch::new(wheel, rail, s.y_wheel, s.y_rail, s.contact_angle, sign)
                    })
                });
                // As far as this sample's band can reach: the band counts the gaps
                // below ε·approach, so a search to that gap (at most GAP_SEARCH)
                // gives the band that a search to GAP_SEARCH gives.
                let needed = (VIRTUAL_PENETRATION * s.approach).min(GAP_SEARCH);
                for search in searches.iter_mut() {
                    search.reach(needed);
                }
                let [below, above] = &*searches;
                (
                    0.0,
                    Some(conformal_band(below.gaps(), above.gaps(), s.approach)),
                )
            }
        };
        let at = |y_centre, surface| Placement {
            y_centre,
            offset,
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
