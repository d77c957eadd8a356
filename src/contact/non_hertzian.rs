//! Non-Hertzian contact patches: the normal problem of a wheel–rail contact
//! whose surfaces are not quadrics, by Kik & Piotrowski's virtual
//! penetration (W. Kik, J. Piotrowski, *A fast, approximate method to
//! calculate normal load at contact between wheel and rail and creep
//! forces during rolling*, 2nd Mini Conference on Contact Mechanics and
//! Wear of Rail/Wheel Systems, Budapest 1996; J. Piotrowski, W. Kik, *A
//! simplified model of wheel/rail contact mechanics for non-Hertzian
//! problems and its application in rail vehicle dynamic simulations*,
//! Vehicle System Dynamics 46 (2008) 27–48).
//!
//! In the contact plane of a rigid contact point (lateral coordinate `t`
//! along the common tangent, normal `n`), the undeformed gap between the
//! surfaces is `h(x, t) = g(t) + A(t)·x²`: `g(t)` from the two profiles
//! (each turned onto its own tangent at the point, so that a wheelset's
//! roll leaves them tangent), `A(t) = cos δ₀ / (2 r(t))` the wheel's
//! curvature in the rolling direction at the rolling radius `r(t)` of the
//! profile point at `t` (the rail is straight). The patch is where the
//! surfaces, brought together by a virtual penetration `ε δ` (δ the
//! elastic approach), interpenetrate; each strip `t` of it is
//! semi-elliptic in the rolling direction,
//! `p(x, t) = P √(X(t)² − x²)`, and `P` makes the surface displacement at
//! the deepest point equal the approach (Kik & Piotrowski's condition),
//! `δ = (1/(π E*)) ∫∫ p / ρ dA`; the normal force is `∫∫ p dA`.
//!
//! The virtual penetration: Kik & Piotrowski take one ε = 0.55 for both
//! directions, which on a quadric gap gives a patch up to ~10 % off
//! Hertz's. Here it is taken from the Hertz solution of the point's own
//! curvatures, one share laterally and one longitudinally
//! (`ε_y = B b²/δ`, `ε_x = A a²/δ` of that Hertz patch: 1/2 each on a
//! sphere), the idea of Sichani, Enblom & Berg's ANALYN (M.Sh. Sichani,
//! R. Enblom, M. Berg, *A novel method to model wheel–rail normal contact
//! in vehicle dynamics simulation*, Vehicle System Dynamics 52 (2014)
//! 1752–1764), so that a quadric gap gives Hertz's ellipse and pressure
//! exactly: the patch spans `g(t) < ε_y δ` and `X(t)² = (ε_x/ε_y)(ε_y δ −
//! g(t)) / A(t)`. On a conformal or worn profile the gap's own shape then
//! sets the patch's width and its pressure across.
//!
//! Where the gap is flatter than the point's quadric the load spreads and
//! the surfaces stay closed further out than that share says (on the
//! S1002/60E1 tread at 1 mm of shift the patch came out 16 % short of the
//! exact area). So Kik & Piotrowski's displacement condition is applied
//! at the patch's lateral edges too ([`VirtualPenetration::consistent`],
//! this engine's addition): the lateral share is the one at which the
//! displacement there is (1 − ε_y) of that at the deepest point, as in
//! Hertz's solution, where it leaves the share as it is. It is found once
//! per patch at Hertz's approach and kept while the approach is fitted to
//! the force.

use super::geometry::ContactPoint;
use super::hertz::hertz;
use crate::error::{Error, Result};
use crate::profile::Profile;
use std::f64::consts::PI;

/// Spacing of the gap's samples along the contact plane, and the strips' width [m].
pub const STRIP_WIDTH: f64 = 0.1e-3;
/// Widest reach of a patch from its contact point along the plane [m].
pub const REACH: f64 = 25e-3;
/// Elements per strip along the rolling direction, for the displacement integral.
const ELEMENTS: usize = 24;

/// The undeformed gap between a wheel and its rail across the contact
/// plane of one contact point.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneGap {
    /// Gap normal to the plane [m] at `t = (k − centre)·STRIP_WIDTH`.
    pub gap: Vec<f64>,
    /// Wheel's rolling radius at the same samples [m].
    pub radius: Vec<f64>,
    /// Index of `t = 0` (the contact point).
    pub centre: usize,
    /// cos of the contact angle at the point [-].
    pub cos_angle: f64,
    /// The gap at the ridge towards the wheel's other point, where it was cut there [m].
    pub ridge: Option<f64>,
}

/// A profile around one of its points turned onto its tangent there: the
/// height above the tangent [m] at distances along it, with the profile's
/// own height change [m] (for the wheel's rolling radius) and its lateral
/// offset from the point [m] at each sample.
type Turned = (Vec<(f64, f64)>, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn turned(profile: &Profile, y0: f64, up: f64) -> Option<Turned> {
    // Height of the surface, upwards, relative to the point.
    let z0 = profile.z_at(y0)?;
    let h = |y: f64| profile.z_at(y).map(|z| up * (z - z0));
    let dy = 1e-5;
    let slope = (h(y0 + dy)? - h(y0 - dy)?) / (2.0 * dy);
    let angle = slope.atan();
    let (s, c) = angle.sin_cos();
    // Sample finely enough that consecutive tangent positions are at most a
    // quarter of a strip apart on the steepest flank (linear between them:
    // on a 0.3 m radius 3e-10 m off the curve, 1e-5 of an approach).
    let step = 0.25 * STRIP_WIDTH * c.abs().max(0.05);
    let n = (REACH / step).ceil() as usize;
    let mut curve = Vec::with_capacity(2 * n + 1);
    let mut height = Vec::with_capacity(2 * n + 1);
    let mut offset = Vec::with_capacity(2 * n + 1);
    for k in -(n as i64)..=(n as i64) {
        let d = k as f64 * step;
        let Some(v) = h(y0 + d) else { continue };
        let t = d * c + v * s;
        curve.push((t, -d * s + v * c));
        height.push((t, v));
        offset.push((d, t));
    }
    Some((curve, height, offset))
}

/// Linear interpolation of `(t, v)` samples (ascending t) at `t`; `None` outside.
fn at(samples: &[(f64, f64)], t: f64) -> Option<f64> {
    let k = samples.partition_point(|p| p.0 < t);
    if k == 0 || k == samples.len() {
        return (samples.first()?.0 == t).then(|| samples[0].1);
    }
    let ((t0, v0), (t1, v1)) = (samples[k - 1], samples[k]);
    Some(v0 + (v1 - v0) * (t - t0) / (t1 - t0))
}

impl PlaneGap {
    /// The gap across the contact plane of `point` between `wheel` and
    /// `rail` (profile frames, as the contact search gives the point); with
    /// the wheel's `other` point in contact, cut at the gap's ridge between
    /// the two, so that each point's patch keeps to its own side.
    pub fn new(
        wheel: &Profile,
        rail: &Profile,
        point: &ContactPoint,
        other: Option<&ContactPoint>,
    ) -> Result<Self> {
        let none = || {
            Error::NoContact(format!(
                "the contact point at {:.2} mm on the wheel, {:.2} mm on the rail lies outside a profile",
                point.y_wheel * 1e3,
                point.y_rail * 1e3
            ))
        };
        // A larger wheel z is a lower wheel surface; the wheel's surface
        // lies above the plane (n > 0), the rail's below.
        let (w, wz, offsets) = turned(wheel, point.y_wheel, -1.0).ok_or_else(none)?;
        let (r, _, _) = turned(rail, point.y_rail, 1.0).ok_or_else(none)?;
        let n = (REACH / STRIP_WIDTH) as usize;
        let (mut gap, mut radius) = (Vec::new(), Vec::new());
        let mut centre = 0;
        for k in -(n as i64)..=(n as i64) {
            let t = k as f64 * STRIP_WIDTH;
            let (Some(nw), Some(nr), Some(v)) = (at(&w, t), at(&r, t), at(&wz, t)) else {
                if k < 0 {
                    continue;
                }
                break;
            };
            if k == 0 {
                centre = gap.len();
            }
            gap.push((nw - nr).max(0.0));
            radius.push(point.rolling_radius - v);
        }
        if gap.is_empty() {
            return Err(none());
        }
        let mut out = Self {
            gap,
            radius,
            centre,
            cos_angle: point.contact_angle.cos().abs(),
            ridge: None,
        };
        if let Some(t) = other.and_then(|o| at(&offsets, o.y_wheel - point.y_wheel)) {
            out.cut_towards(t);
        }
        Ok(out)
    }

    /// Drops the samples beyond the gap's highest point between the contact
    /// point and `t` [m] along the plane (the ridge to another point).
    fn cut_towards(&mut self, t: f64) {
        let c = self.centre;
        let k = ((t / STRIP_WIDTH).round() as i64 + c as i64).clamp(0, self.gap.len() as i64 - 1)
            as usize;
        let (lo, hi) = if k > c { (c, k) } else { (k, c) };
        let Some(ridge) = (lo..=hi).max_by(|&i, &j| self.gap[i].total_cmp(&self.gap[j])) else {
            return;
        };
        self.ridge = Some(self.gap[ridge]);
        // A ridge at the point itself (a signed zero above the gaps beside it) cuts nothing.
        if ridge > c {
            self.gap.truncate(ridge);
            self.radius.truncate(ridge);
        } else if ridge < c {
            self.gap.drain(..=ridge);
            self.radius.drain(..=ridge);
            self.centre -= ridge + 1;
        }
    }

    /// The gap [m] and the wheel's rolling radius [m] at `t` [m] along the
    /// plane, linear between samples; beyond them (the profiles' ends, or a
    /// ridge to another point) the surfaces are taken apart by 1 m.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let u = t / STRIP_WIDTH + self.centre as f64;
        let last = self.gap.len() - 1;
        if !(0.0..=last as f64).contains(&u) {
            let k = if u < 0.0 { 0 } else { last };
            return (1.0, self.radius[k]);
        }
        let k = (u as usize).min(last.saturating_sub(1));
        let f = u - k as f64;
        let lerp = |v: &[f64]| match v.get(k + 1) {
            Some(next) => v[k] + f * (next - v[k]),
            None => v[k],
        };
        (lerp(&self.gap), lerp(&self.radius))
    }

    /// The longitudinal curvature coefficient A [1/m] of sample `k`.
    fn big_a(&self, k: usize) -> f64 {
        0.5 * self.cos_angle / self.radius[k]
    }
}

/// The shares of the elastic approach that bound a patch laterally and
/// longitudinally (see the module's text).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirtualPenetration {
    /// ε_y = B b²/δ of the Hertz patch of the point's curvatures [-].
    pub lateral: f64,
    /// ε_x = A a²/δ [-].
    pub longitudinal: f64,
}

impl VirtualPenetration {
    /// The lateral share made consistent with the patch at elastic approach
    /// `approach` [m] on `gap`: the share whose patch has, at its lateral
    /// edges, the surface displacement (1 − ε_y) of that at its deepest
    /// point, as Hertz's has (on a quadric gap the share stays Hertz's);
    /// the fixed point of that condition by secant steps from `self` (the
    /// first a halved step; a halved step wherever a secant would leave
    /// 0.05…0.95 or cannot be taken), to 1e-4, at most twelve patches.
    pub fn consistent(self, gap: &PlaneGap, approach: f64) -> Self {
        // The share the patch at `lateral` asks for.
        let asked = |lateral: f64| -> Option<f64> {
            let region = Region::of(gap, lateral, self.longitudinal, approach)?;
            let centre = region.displacement(region.deepest);
            let edge =
                0.5 * (region.displacement(region.edges.0) + region.displacement(region.edges.1));
            Some((1.0 - edge / centre).clamp(0.05, 0.95))
        };
        let mut lateral = self.lateral;
        let mut last: Option<(f64, f64)> = None;
        for _ in 0..12 {
            let Some(next) = asked(lateral) else { break };
            let residual = next - lateral;
            if residual.abs() < 1e-4 {
                break;
            }
            let halved = 0.5 * (lateral + next);
            let step = match last {
                Some((l0, r0)) if (residual - r0).abs() > 1e-12 => {
                    let secant = lateral - residual * (lateral - l0) / (residual - r0);
                    if (0.05..=0.95).contains(&secant) {
                        secant
                    } else {
                        halved
                    }
                }
                _ => halved,
            };
            last = Some((lateral, residual));
            lateral = step;
        }
        Self { lateral, ..self }
    }

    /// The shares for Hertz's curvature coefficients `big_a` (rolling
    /// direction) and `big_b` (lateral) [1/m].
    pub fn of(big_a: f64, big_b: f64) -> Result<Self> {
        // The shares depend on A/B only: any load and modulus.
        let h = hertz(big_a, big_b, 1.0, 1e11)?;
        Ok(Self {
            lateral: big_b * h.b * h.b / h.approach,
            longitudinal: big_a * h.a * h.a / h.approach,
        })
    }
}

/// One strip of a patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchStrip {
    /// Lateral position along the contact plane from the contact point [m].
    pub t: f64,
    /// Half-length in the rolling direction [m].
    pub half_length: f64,
}

/// A non-Hertzian patch: its strips (contiguous, `width` wide) and
/// pressure `p(x, t) = P √(X(t)² − x²)`.
#[derive(Debug, Clone, PartialEq)]
pub struct NonHertzianPatch {
    /// The strips, by increasing t.
    pub strips: Vec<PatchStrip>,
    /// Width of every strip [m] (`STRIP_WIDTH` as solved).
    pub width: f64,
    /// Elastic approach along the contact normal [m].
    pub approach: f64,
    /// Normal force [N].
    pub normal_force: f64,
    /// The pressure's scale P [Pa/m].
    pub scale: f64,
}

impl NonHertzianPatch {
    /// Area [m²].
    pub fn area(&self) -> f64 {
        self.strips.iter().map(|s| 2.0 * s.half_length).sum::<f64>() * self.width
    }

    /// Largest half-length in the rolling direction [m].
    pub fn half_length(&self) -> f64 {
        self.strips
            .iter()
            .map(|s| s.half_length)
            .fold(0.0, f64::max)
    }

    /// Half the lateral extent along the contact plane [m].
    pub fn half_width(&self) -> f64 {
        match (self.strips.first(), self.strips.last()) {
            (Some(a), Some(b)) => 0.5 * (b.t - a.t + self.width),
            _ => 0.0,
        }
    }

    /// Peak pressure [Pa].
    pub fn pmax(&self) -> f64 {
        self.scale * self.half_length()
    }

    /// The patch's centre: its strips' mean position weighted by their load [m].
    pub fn centre(&self) -> f64 {
        let w: f64 = self.strips.iter().map(|s| s.half_length.powi(2)).sum();
        self.strips
            .iter()
            .map(|s| s.t * s.half_length.powi(2))
            .sum::<f64>()
            / w.max(f64::MIN_POSITIVE)
    }
}

/// ∫∫ 1/√(x² + y²) over the rectangle [x1, x2] × [y1, y2] (Love's
/// closed form of the Boussinesq kernel's integral).
pub(crate) fn kernel_integral(x1: f64, x2: f64, y1: f64, y2: f64) -> f64 {
    love_corner(x2, y2) - love_corner(x1, y2) - love_corner(x2, y1) + love_corner(x1, y1)
}

/// The primitive of the Boussinesq kernel at the corner (x, y):
/// x ln(y + ρ) + y ln(x + ρ), with ln(v + ρ) = ln(u²/(ρ − v)) for v < 0
/// (no cancellation), 0 on the axes.
fn love_corner(x: f64, y: f64) -> f64 {
    let r = (x * x + y * y).sqrt();
    let term = |u: f64, v: f64| {
        if u == 0.0 {
            0.0
        } else if v >= 0.0 {
            u * (v + r).ln()
        } else {
            u * (u * u / (r - v)).ln()
        }
    };
    term(x, y) + term(y, x)
}

/// The patch at elastic approach `approach` [m] on `gap` with the virtual
/// penetration `eps`, for contact modulus `e_star` [Pa]; `None` where no
/// strip interpenetrates.
pub fn patch_at(
    gap: &PlaneGap,
    eps: VirtualPenetration,
    approach: f64,
    e_star: f64,
) -> Option<NonHertzianPatch> {
    let region = Region::of(gap, eps.lateral, eps.longitudinal, approach)?;
    let displacement = region.displacement(region.deepest);
    let strips = region.strips;
    let load_per_scale: f64 = strips
        .iter()
        .map(|s| 0.5 * PI * s.half_length.powi(2))
        .sum::<f64>()
        * STRIP_WIDTH;
    let scale = PI * e_star * approach / displacement;
    Some(NonHertzianPatch {
        strips,
        width: STRIP_WIDTH,
        approach,
        normal_force: scale * load_per_scale,
        scale,
    })
}

/// The strips of a patch, its deepest point and its lateral edges [m].
struct Region {
    strips: Vec<PatchStrip>,
    deepest: f64,
    edges: (f64, f64),
}

impl Region {
    fn of(gap: &PlaneGap, lateral: f64, longitudinal: f64, approach: f64) -> Option<Self> {
        let bound = lateral * approach;
        let ratio = longitudinal / lateral;
        let half = |k: usize| -> Option<f64> {
            let g = gap.gap[k];
            (g < bound).then(|| (ratio * (bound - g) / gap.big_a(k)).sqrt())
        };
        let c = gap.centre;
        half(c)?;
        let mut lo = c;
        while lo > 0 && half(lo - 1).is_some() {
            lo -= 1;
        }
        let mut hi = c;
        while hi + 1 < gap.gap.len() && half(hi + 1).is_some() {
            hi += 1;
        }
        let deepest = (lo..=hi)
            .min_by(|&i, &j| gap.gap[i].total_cmp(&gap.gap[j]))
            .unwrap_or(c);
        let t = |k: usize| (k as f64 - c as f64) * STRIP_WIDTH;
        // Where the gap crosses the bound beyond each end strip (linear).
        let edge = |inside: usize, outside: Option<usize>| -> f64 {
            match outside {
                Some(o) => {
                    let (gi, go) = (gap.gap[inside], gap.gap[o]);
                    let f = ((bound - gi) / (go - gi)).clamp(0.0, 1.0);
                    t(inside) + f * (t(o) - t(inside))
                }
                None => t(inside),
            }
        };
        let edges = (
            edge(lo, lo.checked_sub(1)),
            edge(hi, (hi + 1 < gap.gap.len()).then_some(hi + 1)),
        );
        let strips = (lo..=hi)
            .map(|k| PatchStrip {
                t: t(k),
                half_length: half(k).unwrap_or(0.0),
            })
            .collect();
        Some(Self {
            strips,
            deepest: t(deepest),
            edges,
        })
    }

    /// The surface displacement at (0, `t0`) per unit P: Σ √(X² − x²) over
    /// each element times the kernel's integral over it.
    fn displacement(&self, t0: f64) -> f64 {
        let mut displacement = 0.0;
        for s in &self.strips {
            let h = s.half_length;
            let dx = 2.0 * h / ELEMENTS as f64;
            let (y1, y2) = (s.t - t0 - 0.5 * STRIP_WIDTH, s.t - t0 + 0.5 * STRIP_WIDTH);
            // Neighbouring elements share their corners: each primitive
            // once. The point lies on the strip's axis of symmetry (x = 0)
            // and the pressure is even in x: the elements of x > 0 mirror
            // those of x < 0, so the half x ≤ 0 counts twice.
            let corner = |i: usize| {
                let x = -h + i as f64 * dx;
                (
                    x,
                    love_corner(x, y1),
                    love_corner(x, y2),
                    half_ellipse_area(h, x),
                )
            };
            let mut last = corner(0);
            for i in 0..ELEMENTS / 2 {
                let next = corner(i + 1);
                // The pressure's mean over the element (exact for the half-ellipse's area).
                let p = (next.3 - last.3) / (next.0 - last.0);
                displacement += 2.0 * p * (next.2 - last.2 - next.1 + last.1);
                last = next;
            }
        }
        displacement
    }
}

/// ∫ √(X² − x²) dx from 0 to x, for x in [−X, X]: ½ (x √(X² − x²) + X² asin(x/X)).
fn half_ellipse_area(half: f64, x: f64) -> f64 {
    let u = (x / half).clamp(-1.0, 1.0);
    0.5 * (x * (half * half - x * x).max(0.0).sqrt() + half * half * u.asin())
}

/// The x ≥ 0 where the non-decreasing `f` (0 at 0) reaches `target`: the
/// bracket doubled from `hi` until it holds it, then bisected to 1e-12 of
/// its width; `what` names the target in the error.
pub(crate) fn reach(f: impl Fn(f64) -> f64, target: f64, mut hi: f64, what: &str) -> Result<f64> {
    let mut widen = 0;
    while f(hi) < target {
        hi *= 2.0;
        widen += 1;
        if widen > 40 {
            return Err(Error::NoContact(format!("no approach carries {what}")));
        }
    }
    let mut lo = 0.0;
    while hi - lo > 1e-12 * hi {
        let mid = 0.5 * (lo + hi);
        if f(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(hi)
}

/// The patch carrying normal force `normal` [N] with the shares `eps`
/// (see [`VirtualPenetration::consistent`]), from Hertz's approach
/// `hertz_approach` [m] at that force as the first bracket.
pub fn patch_for_force(
    gap: &PlaneGap,
    eps: VirtualPenetration,
    normal: f64,
    e_star: f64,
    hertz_approach: f64,
) -> Result<NonHertzianPatch> {
    let eps = eps.consistent(gap, hertz_approach);
    let force = |d: f64| patch_at(gap, eps, d, e_star).map_or(0.0, |p| p.normal_force);
    let what = format!("{normal:.0} N on the non-Hertzian patch");
    let approach = reach(force, normal, 2.0 * hertz_approach, &what)?;
    let mut p = patch_at(gap, eps, approach, e_star)
        .ok_or_else(|| Error::NoContact(format!("no approach carries {what}")))?;
    // Scale the pressure onto the force exactly (the approach is within 1e-12).
    let k = normal / p.normal_force;
    p.scale *= k;
    p.normal_force = normal;
    Ok(p)
}

/// Approaches of a [`PatchLaw`]'s table, as powers of √2 times its
/// reference approach: 0.35 to 2.8 times it (forces about 0.2 to 5 times).
const LAW_POWERS: std::ops::RangeInclusive<i32> = -3..=3;

/// One point's non-Hertzian force law, tabulated: the normal force at
/// approaches 0.35…2.8 times a reference (patches at `√2` steps), so that the
/// patch for any force in a pass costs one region and no displacement
/// integral. The approach for a force comes from the table, linear in
/// log force against log approach (a power law between neighbours, exact
/// for Hertz's δ ∝ N^⅔; beyond the table its end segment's power); the
/// patch at that approach is then scaled onto the force exactly.
#[derive(Debug, Clone)]
pub struct PatchLaw {
    gap: PlaneGap,
    eps: VirtualPenetration,
    /// (ln approach, ln force) by increasing approach.
    table: Vec<(f64, f64)>,
}

impl PatchLaw {
    /// The law on `gap` with the shares `eps` made consistent at
    /// `reference` [m] (see [`VirtualPenetration::consistent`]), for
    /// contact modulus `e_star` [Pa]; `None` where fewer than two of the
    /// table's approaches give a patch.
    pub fn new(
        gap: PlaneGap,
        eps: VirtualPenetration,
        e_star: f64,
        reference: f64,
    ) -> Option<Self> {
        let eps = eps.consistent(&gap, reference);
        let table: Vec<(f64, f64)> = LAW_POWERS
            .filter_map(|k| {
                let d = reference * 2f64.powf(0.5 * f64::from(k));
                let p = patch_at(&gap, eps, d, e_star)?;
                (p.normal_force > 0.0).then(|| (d.ln(), p.normal_force.ln()))
            })
            .collect();
        // The force grows with the approach; a table that does not is no law.
        let rising = table.windows(2).all(|w| w[1].1 > w[0].1);
        (table.len() >= 2 && rising).then_some(Self { gap, eps, table })
    }

    /// The approach [m] that carries `normal` [N], from the table.
    pub fn approach(&self, normal: f64) -> f64 {
        let f = normal.ln();
        let k = self
            .table
            .partition_point(|p| p.1 < f)
            .clamp(1, self.table.len() - 1);
        let ((d0, f0), (d1, f1)) = (self.table[k - 1], self.table[k]);
        (d0 + (f - f0) * (d1 - d0) / (f1 - f0)).exp()
    }

    /// The patch carrying `normal` [N]: at the table's approach, its
    /// pressure scaled onto the force; `None` where no strip interpenetrates.
    pub fn patch(&self, normal: f64) -> Option<NonHertzianPatch> {
        let approach = self.approach(normal);
        let region = Region::of(&self.gap, self.eps.lateral, self.eps.longitudinal, approach)?;
        let load_per_scale: f64 = region
            .strips
            .iter()
            .map(|s| 0.5 * PI * s.half_length.powi(2))
            .sum::<f64>()
            * STRIP_WIDTH;
        (load_per_scale > 0.0).then(|| NonHertzianPatch {
            strips: region.strips,
            width: STRIP_WIDTH,
            approach,
            normal_force: normal,
            scale: normal / load_per_scale,
        })
    }
}

impl NonHertzianPatch {
    /// The patch on `n` equal strips across the same span, each holding the
    /// area of the strips it covers (its half-length their overlap-weighted
    /// mean), the pressure's scale set again to carry the same normal
    /// force: the patch at the resolution of a FASTSIM grid of `n` strips.
    pub fn coarsened(&self, n: usize) -> Self {
        let (Some(first), Some(_)) = (self.strips.first(), self.strips.last()) else {
            return self.clone();
        };
        let n = n.max(1);
        let lo = first.t - 0.5 * self.width;
        let width = 2.0 * self.half_width() / n as f64;
        let mut half = vec![0.0; n];
        for s in &self.strips {
            let (a, b) = (s.t - 0.5 * self.width - lo, s.t + 0.5 * self.width - lo);
            let first = ((a / width).floor().max(0.0) as usize).min(n - 1);
            for (j, h) in half.iter_mut().enumerate().skip(first) {
                let (c, d) = (j as f64 * width, (j + 1) as f64 * width);
                if c >= b {
                    break;
                }
                let overlap = b.min(d) - a.max(c);
                if overlap > 0.0 {
                    *h += s.half_length * overlap / width;
                }
            }
        }
        let strips: Vec<PatchStrip> = half
            .iter()
            .enumerate()
            .map(|(j, &h)| PatchStrip {
                t: lo + (j as f64 + 0.5) * width,
                half_length: h,
            })
            .collect();
        let load_per_scale: f64 = strips
            .iter()
            .map(|s| 0.5 * PI * s.half_length.powi(2))
            .sum::<f64>()
            * width;
        Self {
            strips,
            width,
            approach: self.approach,
            normal_force: self.normal_force,
            scale: self.normal_force / load_per_scale.max(f64::MIN_POSITIVE),
        }
    }

    /// The patch seen with its lateral axis reversed (t → −t): a right
    /// wheel's patch in a frame whose lateral axis points to its flange.
    pub fn mirrored(&self) -> Self {
        Self {
            strips: self
                .strips
                .iter()
                .rev()
                .map(|s| PatchStrip { t: -s.t, ..*s })
                .collect(),
            ..self.clone()
        }
    }
}
