//! The wear samples' patches: where the dynamics' Hertzian ellipse is far
//! from the patch the profiles really make (a flange root, a worn tread),
//! the sample's strips are solved again on the non-Hertzian patch
//! (`contact::non_hertzian`, Kik & Piotrowski's virtual penetration) under
//! the dynamics' normal force, by FASTSIM on the patch's own strips
//! (`wear::strips::patch_strip_wear`), and laid as they are
//! (`pass::StripLayout::Patch`). The dynamics keep Hertz's ellipse (its
//! creep forces and load sharing): only where the wear goes changes.
//!
//! A pass's samples recur at the same contact points (the touching
//! patch's wear goes to the contact table's rows), so each point's force
//! law is tabulated once per step ([`PatchLaw`], from the first sample at
//! the point to [`PATCH_POINT`]) and every sample there takes its patch
//! from it. A touching point with a second one in contact has its gap cut
//! at the ridge between them (the first such sample's second point), so
//! that each patch keeps to its side; two points whose interpenetrations
//! meet stay two patches here (`railwear contact patches` merges them).

use crate::contact::Side;
use crate::contact::fastsim::FastsimParameters;
use crate::contact::geometry::ContactPoint;
use crate::contact::hertz::{Elastic, contact_modulus, hertz};
use crate::contact::non_hertzian::{NonHertzianPatch, PatchLaw, PlaneGap, VirtualPenetration};
use crate::contact::patches::curvatures;
use crate::pass::{PassResult, StripLayout, WearSample};
use crate::profile::Profile;
use crate::wear::law::WearLaw;
use crate::wear::strips::patch_strip_wear;
use rayon::prelude::*;
use std::collections::HashMap;
use std::f64::consts::PI;

/// Which normal model places the wear samples' strips.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WearPatches {
    /// Hertz's ellipse everywhere, stretched over the conformal band.
    Hertz,
    /// The non-Hertzian patch where it departs from Hertz's ellipse
    /// (area, half-width or centre), Hertz's where it does not, and a
    /// sample in between split by [`patch_share`] (the default).
    #[default]
    Auto,
    /// The non-Hertzian patch everywhere it gives one.
    NonHertzian,
}

/// The departure from Hertz's ellipse at which `auto` puts half a sample
/// on each [-]: a patch's area or half-width 10 % off the ellipse's, or
/// its centre 10 % of the ellipse's semi-axis b off the contact point.
pub const DEPARTURE: f64 = 0.10;

/// Width of the departures over which `auto` moves a sample from the
/// ellipse onto the patch [-]: from 5 % (all on the ellipse) to 15 % (all
/// on the patch), linearly, so that the wear stays continuous in the
/// profiles' shape as they wear through the threshold.
pub const DEPARTURE_BAND: f64 = 0.10;

/// Resolution at which two samples' contact points share one force law
/// [m]: two wear-grid cells, below the 1 mm smoothing of each step's wear.
pub const PATCH_POINT: f64 = 0.5e-3;

/// How far the non-Hertzian `patch` departs from Hertz's ellipse of
/// semi-axes `a`, `b` [m] [-]: the largest of its area's and half-width's
/// relative differences and its centre's distance from the contact point
/// over b.
pub fn departure(patch: &NonHertzianPatch, a: f64, b: f64) -> f64 {
    let off = |x: f64, reference: f64| (x / reference - 1.0).abs();
    off(patch.area(), PI * a * b)
        .max(off(patch.half_width(), b))
        .max(patch.centre().abs() / b)
}

/// The share of a sample that `auto` lays on the non-Hertzian patch at
/// `departure` [-] (0 to 1; the rest stays on the ellipse).
pub fn patch_share(departure: f64) -> f64 {
    ((departure - DEPARTURE) / DEPARTURE_BAND + 0.5).clamp(0.0, 1.0)
}

/// The key of a sample's force law: side, patch, both contact points to [`PATCH_POINT`].
type LawKey = (Side, usize, i64, i64);

fn law_key(s: &WearSample) -> LawKey {
    let at = |y: f64| (y / PATCH_POINT).round() as i64;
    (s.side, s.patch, at(s.y_wheel), at(s.y_rail))
}

/// The profiles a step's samples touch: the wheels the passes ran on and the track's rails.
struct Surfaces<'p> {
    wheels: &'p [Profile; 2],
    rails: [&'p Profile; 2],
}

impl Surfaces<'_> {
    /// The force law at `sample`'s point (cut towards `other`, the
    /// wheel's other point then), tabulated about Hertz's approach at its
    /// normal force; `None` where the profiles give no patch there.
    fn law(&self, sample: &WearSample, other: Option<&WearSample>) -> Option<PatchLaw> {
        let side = sample.side as usize;
        let (wheel, rail) = (&self.wheels[side], self.rails[side]);
        let point_of = |s: &WearSample| {
            ContactPoint::on_profiles(wheel, rail, s.y_wheel, s.y_rail, s.rolling_radius)
        };
        let point = point_of(sample)?;
        let other = other.and_then(point_of);
        let gap = PlaneGap::new(wheel, rail, &point, other.as_ref()).ok()?;
        let (big_a, big_b) = curvatures(&point);
        let input = &sample.problem.input;
        let elastic = Elastic {
            youngs_modulus: 2.0 * input.g * (1.0 + input.nu),
            poisson: input.nu,
        };
        let e_star = contact_modulus(elastic, elastic);
        let h = hertz(big_a, big_b, input.fn_, e_star).ok()?;
        let eps = VirtualPenetration::of(big_a, big_b).ok()?;
        PatchLaw::new(gap, eps, e_star, h.approach)
    }
}

/// Stage 3b of a wear step: the samples of `passes` (run on the wheels
/// `wheels` over the rails `rails`, left then right, their strips solved
/// on the ellipse) that `model` puts on the non-Hertzian patch, solved
/// again there with FASTSIM grid `grid` and wear law `law`. A sample
/// `auto` splits keeps its place with the ellipse's share; its patch
/// share follows the pass's samples, in their order.
pub fn reshape_samples(
    wheels: &[Profile; 2],
    rails: [&Profile; 2],
    passes: &mut [PassResult],
    model: WearPatches,
    grid: FastsimParameters,
    law: WearLaw,
) {
    if model == WearPatches::Hertz {
        return;
    }
    let surfaces = Surfaces { wheels, rails };
    let laws = force_laws(&surfaces, passes);
    passes.par_iter_mut().for_each(|p| {
        let split: Vec<WearSample> = p
            .wear_samples
            .par_iter_mut()
            .filter_map(|s| match laws.get(&law_key(s)) {
                Some(Some(l)) => reshape(s, l, model, &grid, &law),
                _ => None,
            })
            .collect();
        p.wear_samples.extend(split);
    });
}

/// Stage 3b's first part: each law key's force law, from the first
/// sample with that key (and that sample's other point on its wheel at
/// the same place, where one is in contact), in parallel.
fn force_laws(surfaces: &Surfaces, passes: &[PassResult]) -> HashMap<LawKey, Option<PatchLaw>> {
    let mut first: HashMap<LawKey, (&WearSample, Option<&WearSample>)> = HashMap::new();
    for p in passes {
        // The wheel's other patch at the same place and time, by (s, wheelset, side, patch).
        let mut at: HashMap<(u64, usize, Side, usize), &WearSample> = HashMap::new();
        for s in &p.wear_samples {
            at.entry((s.s.to_bits(), s.wheelset, s.side, s.patch))
                .or_insert(s);
        }
        for s in &p.wear_samples {
            first.entry(law_key(s)).or_insert_with(|| {
                let other = at.get(&(s.s.to_bits(), s.wheelset, s.side, 1 - s.patch.min(1)));
                (s, other.copied())
            });
        }
    }
    let keys: Vec<_> = first.into_iter().collect();
    keys.into_par_iter()
        .map(|(k, (s, other))| (k, surfaces.law(s, other)))
        .collect()
}

/// `sample` on its point's non-Hertzian patch (`law` at its normal
/// force) for the share `model` puts there: the strips solved again and
/// laid as the patch's own. Where that share is partial the sample keeps
/// the ellipse's share and the patch's is returned as a sample of its own.
fn reshape(
    sample: &mut WearSample,
    law: &PatchLaw,
    model: WearPatches,
    grid: &FastsimParameters,
    wear_law: &WearLaw,
) -> Option<WearSample> {
    let input = sample.problem.input;
    let patch = law.patch(input.fn_)?;
    let share = match model {
        WearPatches::Hertz => 0.0,
        WearPatches::Auto => patch_share(departure(&patch, input.a, input.b)),
        WearPatches::NonHertzian => 1.0,
    };
    if share == 0.0 {
        return None;
    }
    // The samples' lateral axis points to +y of the track: a left wheel's
    // field side (the patch's +t), a right wheel's flange.
    let patch = match sample.side {
        Side::Left => patch,
        Side::Right => patch.mirrored(),
    };
    let ny = grid.ny.max(1);
    let (mut power, mut mass) = (vec![0.0; ny], vec![0.0; ny]);
    let span = patch_strip_wear(
        &patch,
        &input,
        grid,
        wear_law,
        sample.problem.speed,
        &mut power,
        &mut mass,
    );
    let on_patch = |s: &mut WearSample, share: f64| {
        let w = s.weight * share;
        s.strip_power = power.iter().map(|x| x * w).collect();
        s.strip_mass = mass.iter().map(|x| x * w).collect();
        s.b = span.half_width;
        s.layout = StripLayout::Patch {
            offset: span.offset,
        };
        s.t_gamma *= share;
        s.weight *= share;
    };
    if share == 1.0 {
        on_patch(sample, 1.0);
        return None;
    }
    let mut part = sample.clone();
    on_patch(&mut part, share);
    let rest = 1.0 - share;
    for x in sample.strip_power.iter_mut().chain(&mut sample.strip_mass) {
        *x *= rest;
    }
    sample.t_gamma *= rest;
    sample.weight *= rest;
    Some(part)
}
