//! The patches of one wheel on its rail under a vertical wheel load, by a
//! chosen normal-contact model: Hertz's ellipse of each point's
//! curvatures, the non-Hertzian patch of the profiles' interpenetration
//! ([`super::non_hertzian`]), or the exact half-space solution on the same
//! gap ([`super::half_space`]). The wheel is in vertical equilibrium: its
//! patches share the load `Q = Σ N cos δ` (frictionless) through one
//! vertical approach `d` of wheel and rail, each patch approaching by
//! `(d − gap) cos δ` along its normal (its gap: the vertical one of its
//! point before loading).

use super::geometry::{ContactPoint, WheelContact};
use super::half_space;
use super::hertz::{Elastic, MIN_CURVATURE_RATIO, contact_modulus, hertz};
use super::non_hertzian::{PlaneGap, VirtualPenetration, patch_at, patch_for_force, reach};
use crate::error::{Error, Result};
use crate::profile::Profile;
use std::f64::consts::PI;

/// The normal-contact model of a patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalModel {
    /// Hertz's ellipse of the point's curvatures (the lateral sum kept
    /// above 1/30 of the longitudinal, as the dynamics keep it).
    Hertz,
    /// Kik & Piotrowski's patch with the virtual penetration of the
    /// point's Hertz solution ([`super::non_hertzian`]).
    NonHertzian,
    /// The exact half-space solution on the patch's undeformed gap (the
    /// non-Hertzian model's load sharing; a reference, ~0.3 s a patch).
    Exact,
}

/// One patch's normal problem solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchSummary {
    /// The rigid contact point.
    pub point: ContactPoint,
    /// Normal force [N].
    pub normal_force: f64,
    /// Area [m²].
    pub area: f64,
    /// Half-length in the rolling direction [m].
    pub half_length: f64,
    /// Half-width across, along the contact plane [m].
    pub half_width: f64,
    /// Peak pressure [Pa].
    pub pmax: f64,
}

/// Hertz's curvature coefficients (A, B) [1/m] of a point.
pub fn curvatures(p: &ContactPoint) -> (f64, f64) {
    let big_a = 0.5 * (p.curv_wheel_long + p.curv_rail_long);
    let big_b = (0.5 * (p.curv_wheel_lat + p.curv_rail_lat)).max(MIN_CURVATURE_RATIO * big_a);
    (big_a, big_b)
}

/// Largest difference of two points' contact angles that one contact
/// plane still describes [rad] (3°: the normal gap's cosine error 0.1 %).
pub const ONE_PLANE: f64 = 0.05;

/// One point's normal-force law: the force [N] at normal approach δ [m].
struct ForceLaw {
    point: ContactPoint,
    /// Hertz's approach at 1 N [m].
    approach1: f64,
    /// The non-Hertzian models' gap and virtual penetration.
    plane: Option<(PlaneGap, VirtualPenetration)>,
    e_star: f64,
}

impl ForceLaw {
    fn force(&self, approach: f64) -> f64 {
        if approach <= 0.0 {
            return 0.0;
        }
        match &self.plane {
            None => (approach / self.approach1).powf(1.5),
            Some((gap, eps)) => {
                patch_at(gap, *eps, approach, self.e_star).map_or(0.0, |p| p.normal_force)
            }
        }
    }
}

/// The patches of `contact` (its touching point and a second one) of a
/// wheel with profile `wheel` on `rail` under vertical load `q` [N], by `model`.
pub fn wheel_patches(
    wheel: &Profile,
    rail: &Profile,
    contact: &WheelContact,
    q: f64,
    model: NormalModel,
    elastic: Elastic,
) -> Result<Vec<PatchSummary>> {
    if !(q > 0.0 && q.is_finite()) {
        return Err(Error::Parameter {
            name: "vertical wheel load [N]",
            value: q,
            expected: "a positive load",
        });
    }
    let e_star = contact_modulus(elastic, elastic);
    let laws = force_laws(wheel, rail, contact, q, model, e_star)?;
    let forces = share_vertical_load(&laws, q)?;
    laws.iter()
        .zip(forces)
        .map(|(law, n)| solve_patch(law, n, model, e_star))
        .collect()
}

/// Stage 1: each point's force law (the non-Hertzian shares made
/// consistent at Hertz's approach under the whole load `q` [N]). Where the
/// touching point's patch at that approach would reach over the ridge to
/// the second point and their contact angles differ by less than
/// [`ONE_PLANE`], the two are one patch: the touching point's, uncut.
fn force_laws(
    wheel: &Profile,
    rail: &Profile,
    contact: &WheelContact,
    q: f64,
    model: NormalModel,
    e_star: f64,
) -> Result<Vec<ForceLaw>> {
    let points: Vec<ContactPoint> = std::iter::once(contact.primary)
        .chain(contact.secondary)
        .collect();
    let mut laws = Vec::with_capacity(points.len());
    for (k, &point) in points.iter().enumerate() {
        let other = points.get(1 - k.min(1)).filter(|_| points.len() == 2);
        let (big_a, big_b) = curvatures(&point);
        let approach1 = hertz(big_a, big_b, 1.0, e_star)?.approach;
        let plane = match model {
            NormalModel::Hertz => None,
            NormalModel::NonHertzian | NormalModel::Exact => {
                let cos = point.contact_angle.cos();
                let approach = approach1 * (q / cos).powf(2.0 / 3.0);
                let shares = |gap: &PlaneGap| -> Result<VirtualPenetration> {
                    Ok(VirtualPenetration::of(big_a, big_b)?.consistent(gap, approach))
                };
                let gap = PlaneGap::new(wheel, rail, &point, other)?;
                let eps = shares(&gap)?;
                let merged = k == 0
                    && gap.ridge.is_some_and(|r| r < eps.lateral * approach)
                    && other
                        .is_some_and(|o| (o.contact_angle - point.contact_angle).abs() < ONE_PLANE);
                if merged {
                    let whole = PlaneGap::new(wheel, rail, &point, None)?;
                    let eps = shares(&whole)?;
                    laws.push(ForceLaw {
                        point,
                        approach1,
                        plane: Some((whole, eps)),
                        e_star,
                    });
                    break;
                }
                Some((gap, eps))
            }
        };
        laws.push(ForceLaw {
            point,
            approach1,
            plane,
            e_star,
        });
    }
    Ok(laws)
}

/// Stage 2: the normal forces [N] of the points sharing vertical load `q`
/// [N] through one vertical approach (bisection: the load grows with it).
fn share_vertical_load(laws: &[ForceLaw], q: f64) -> Result<Vec<f64>> {
    let cos = |l: &ForceLaw| l.point.contact_angle.cos();
    if laws.len() == 1 {
        return Ok(vec![q / cos(&laws[0])]);
    }
    let forces = |d: f64| -> Vec<f64> {
        laws.iter()
            .map(|l| l.force((d - l.point.gap) * cos(l)))
            .collect()
    };
    let load = |d: f64| -> f64 { forces(d).iter().zip(laws).map(|(n, l)| n * cos(l)).sum() };
    // From the primary alone at twice Hertz's approach for the whole load.
    let first = &laws[0];
    let start = 2.0 * first.approach1 * (q / cos(first)).powf(2.0 / 3.0) / cos(first);
    let hi = reach(load, q, start, &format!("the wheel load {q:.0} N"))?;
    let f = forces(hi);
    let scale = q / load(hi);
    Ok(f.into_iter().map(|n| n * scale).collect())
}

/// Stage 3: one point's patch at normal force `normal` [N].
fn solve_patch(
    law: &ForceLaw,
    normal: f64,
    model: NormalModel,
    e_star: f64,
) -> Result<PatchSummary> {
    let (big_a, big_b) = curvatures(&law.point);
    let h = hertz(big_a, big_b, normal, e_star)?;
    let summary = |area, half_length, half_width, pmax| PatchSummary {
        point: law.point,
        normal_force: normal,
        area,
        half_length,
        half_width,
        pmax,
    };
    let Some((gap, eps)) = &law.plane else {
        return Ok(summary(PI * h.a * h.b, h.a, h.b, h.p0));
    };
    let kp = patch_for_force(gap, *eps, normal, e_star, h.approach)?;
    if model == NormalModel::Exact {
        let exact = half_space::solve_on_gap(gap, &kp, normal, e_star)?;
        return Ok(summary(
            exact.area(),
            exact.half_length(),
            exact.half_width(),
            exact.pmax(),
        ));
    }
    Ok(summary(
        kp.area(),
        kp.half_length(),
        kp.half_width(),
        kp.pmax(),
    ))
}
