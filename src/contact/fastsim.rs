//! FASTSIM: Kalker's fast algorithm for the simplified theory of rolling
//! contact (J.J. Kalker, *A fast algorithm for the simplified theory of
//! rolling contact*, Vehicle System Dynamics 11 (1982) 1–13).
//!
//! The elliptic patch is cut into `ny` strips parallel to the rolling
//! direction, each into `nx` equal elements. Along a strip, from the
//! leading edge `x = a(y)`, the surface traction builds up with the rigid
//! slip `w = (ξ − φy, η + φx)` through the elastic flexibility of the
//! contact; where it would exceed the bound `μ p(x, y)` (parabolic by
//! default, the Hertzian ellipsoid as an option) the element slips and the
//! traction is cut back to the bound along its own direction.
//!
//! The flexibility ([`Flexibility`]): by default one per creepage term,
//! `∂p/∂x = (ξ/L1 − φy/L4, η/L2 + φx/L3)` in stick, with Kalker's
//! `L1 = 8a/(3GC11)`, `L2 = 8a/(3GC22)`, `L3 = πa²/(4G√(ab)C23)` and
//! `L4 = 8b/(15GC33)`: each of them makes the small-creepage limit give one
//! of Kalker's linear coefficients (Fx from ξ, Fy from η and from φ, the
//! spin moment from φ), for every combination of creepages. Kalker's three
//! flexibilities (L3 in both components) and his single weighted one
//! (`L = (|ξ|L1 + |η|L2 + |φ|√(ab) L3)/√(ξ² + η² + abφ²)`, FASTSIM of
//! 1982) are options for comparison. With one flexibility, lateral
//! creepage combined with spin falls short of Kalker's Fy (22 % in the
//! linear regime at a/b = 0.5 with φ·√(ab) = η; 18 % on his published case
//! of a/b = 2 near saturation, `tests/fastsim.rs`), which is every flange
//! contact; separate flexibilities meet the linear limit and that case.
//!
//! Tractions are evaluated at element centres (the first step from the
//! leading edge is half an element), so the stick solution integrates
//! exactly along x; the local slip `s = L Δp/Δx` (the traction's cut-back
//! to the bound over the step) is zero in stick and opposite to the
//! traction in slip, and `|p|·|s|·V` (with |p| averaged over the element's
//! step, and the elastic energy ½L|p|² still stored at a strip's last
//! centre released there) is the frictional power density that the wear
//! distribution uses. With one flexibility, L is it, and the elements'
//! dissipation adds up exactly to the creep-force power −V(Fx ξ + Fy η +
//! Mz φ). With separate ones, an element's L is the ratio of the rigid
//! slip to the stick traction's gradient, |w|/|∂p/∂x| (kept within the
//! flexibilities' range), so that in full slip the slip is the rigid slip
//! and the slip still starts from zero at the stick–slip boundary; the sum
//! then departs from the creep-force power where spin acts (within 8 % in
//! full slip; on Kalker's published case it is 2.9 % below the exact
//! theory's dissipation, while the creep-force power of our forces is 24 %
//! below it).
//!
//! [`fastsim_on_patch`] runs the same element steps on a non-Hertzian
//! patch's own strips.

use super::kalker::KalkerCoefficients;
use super::non_hertzian::NonHertzianPatch;
use super::{CreepForces, CreepInput};
use std::f64::consts::PI;

/// One patch's tangential problem as FASTSIM solves it for the wear: the
/// patch, load, friction and creepages, its Kalker coefficients and the
/// rolling speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimProblem {
    /// Patch, load, friction and creepages.
    pub input: CreepInput,
    /// Kalker's coefficients of the patch.
    pub kalker: KalkerCoefficients,
    /// Rolling speed [m/s].
    pub speed: f64,
}

impl FastsimProblem {
    /// Whether `self` is within `tolerance` of `other`: normal force, semi-axes
    /// and friction within that share of `other`'s, and each creepage's
    /// linear-theory force (G·ab·C11·ξ, G·ab·C22·η, G·ab·C23·√(ab)·φ)
    /// within that share of `other`'s saturation force μN, which bounds the
    /// change of the slip zone; the same speed and material. Identical
    /// problems are within any tolerance.
    pub fn within(&self, other: &Self, tolerance: f64) -> bool {
        let (x, y) = (&self.input, &other.input);
        let close = |p: f64, q: f64| (p - q).abs() <= tolerance * q.abs();
        let creep = |p: &Self| {
            let (i, k) = (&p.input, &p.kalker);
            [
                k.c11 * i.cksi,
                k.c22 * i.ceta,
                k.c23 * (i.a * i.b).sqrt() * i.cphi,
            ]
        };
        let (u, v) = (creep(self), creep(other));
        // Creepage per unit of the saturation force μN, in linear theory.
        let per_force = y.g * y.a * y.b / (y.mu * y.fn_);
        self.speed == other.speed
            && x.g == y.g
            && x.nu == y.nu
            && close(x.fn_, y.fn_)
            && close(x.a, y.a)
            && close(x.b, y.b)
            && close(x.mu, y.mu)
            && (0..3).all(|j| ((u[j] - v[j]) * per_force).abs() <= tolerance)
    }
}

/// The traction bound's shape over the patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TractionBound {
    /// `μ · 2N/(πab) · (1 − x²/a² − y²/b²)`: Kalker's choice for FASTSIM,
    /// which makes the simplified theory's force–creepage curve closest to
    /// the exact theory's.
    Parabolic,
    /// `μ · 3N/(2πab) · √(1 − x²/a² − y²/b²)`: the Hertzian pressure.
    Elliptic,
}

/// How the elastic flexibility of the simplified theory follows the creepages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flexibility {
    /// One flexibility per creepage term: L1 for ξ, L2 for η, L3 for φ in
    /// the lateral traction, L4 = 8b/(15GC33) for φ in the longitudinal
    /// traction (Kalker's linear theory in the small-creepage limit, spin
    /// moment included).
    Separate,
    /// Kalker's three flexibilities: L1 for ξ, L2 for η, L3 for φ in both components.
    Kalker,
    /// Kalker's single weighted flexibility (FASTSIM of 1982).
    Weighted,
}

/// Discretisation, bound and flexibility of a FASTSIM solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimParameters {
    /// Elements per strip along the rolling direction.
    pub nx: usize,
    /// Strips across the patch.
    pub ny: usize,
    /// Shape of the traction bound.
    pub bound: TractionBound,
    /// How the flexibility follows the creepages.
    pub flexibility: Flexibility,
}

impl Default for FastsimParameters {
    /// 30 × 30: forces within 0.5 % of the converged grid for the cases in the tests.
    fn default() -> Self {
        Self {
            nx: 30,
            ny: 30,
            bound: TractionBound::Parabolic,
            flexibility: Flexibility::Separate,
        }
    }
}

/// Strips solved side by side (see `fastsim_visit`).
const LANES: usize = 4;

/// The state of one element after the solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimElement {
    /// Index of its strip, 0 at y = −b.
    pub strip: usize,
    /// Element centre in the rolling direction [m] (leading edge at +a).
    pub x: f64,
    /// Element centre laterally [m].
    pub y: f64,
    /// Element area [m²].
    pub area: f64,
    /// Longitudinal surface traction on the wheel [Pa].
    pub px: f64,
    /// Lateral surface traction on the wheel [Pa].
    pub py: f64,
    /// Longitudinal slip velocity [m/s].
    pub slip_vx: f64,
    /// Lateral slip velocity [m/s].
    pub slip_vy: f64,
    /// Frictional power density |p|·|ṡ| [W/m²], |p| averaged over the element's step.
    pub power_density: f64,
    /// Whether the element slips.
    pub slipping: bool,
}

/// The flexibilities of one solve: the reciprocal flexibilities [Pa/m] of
/// the stick traction's gradient,
/// `∂p_x/∂x = ξ·kx[0] − φy·kx[1]`, `∂p_y/∂x = η·ky[0] + φx·ky[1]`, and
/// the range [m/Pa] an element's own flexibility is kept in (Kalker's
/// weighted one and those in use).
struct Flexibilities {
    kx: [f64; 2],
    ky: [f64; 2],
    /// The smallest and largest flexibility in use [m/Pa].
    range: [f64; 2],
}

/// The flexibilities for the creepages of `input` by `kind`, or `None` when all creepages vanish.
fn flexibilities(
    input: &CreepInput,
    c: &KalkerCoefficients,
    kind: Flexibility,
) -> Option<Flexibilities> {
    let (a, b, g) = (input.a, input.b, input.g);
    let sq = (a * b).sqrt();
    let l1 = 8.0 * a / (3.0 * g * c.c11);
    let l2 = 8.0 * a / (3.0 * g * c.c22);
    let l3 = PI * a * a / (4.0 * g * sq * c.c23);
    let norm = (input.cksi.powi(2) + input.ceta.powi(2) + (sq * input.cphi).powi(2)).sqrt();
    (norm > 0.0).then(|| {
        let weighted =
            (input.cksi.abs() * l1 + input.ceta.abs() * l2 + (sq * input.cphi).abs() * l3) / norm;
        let span = |ls: &[f64]| {
            let lo = ls.iter().copied().fold(weighted, f64::min);
            [lo, ls.iter().copied().fold(weighted, f64::max)]
        };
        let (kx, ky, range) = match kind {
            Flexibility::Separate => {
                // The spin moment of the stick traction −φy(a(y) − x)/L4 is
                // −(8a²b³/15)φ/L4; Kalker's is −G(ab)²C33 φ.
                let l4 = 8.0 * b / (15.0 * g * c.c33);
                (
                    [1.0 / l1, 1.0 / l4],
                    [1.0 / l2, 1.0 / l3],
                    span(&[l1, l2, l3, l4]),
                )
            }
            Flexibility::Kalker => (
                [1.0 / l1, 1.0 / l3],
                [1.0 / l2, 1.0 / l3],
                span(&[l1, l2, l3]),
            ),
            Flexibility::Weighted => ([1.0 / weighted; 2], [1.0 / weighted; 2], [weighted; 2]),
        };
        Flexibilities { kx, ky, range }
    })
}

/// One element's traction, slip and dissipation after its step along the strip.
pub(crate) struct ElementStep {
    /// Traction [Pa].
    pub(crate) px: f64,
    pub(crate) py: f64,
    /// Local slip [-].
    pub(crate) sx: f64,
    pub(crate) sy: f64,
    /// Frictional power density over the rolling speed [Pa] (× V: W/m²).
    pub(crate) dissipation: f64,
    /// Whether the element slips.
    pub(crate) slipping: bool,
}

/// One element's step: from the previous element's traction `p` and the
/// stick traction `h` it would reach, with the stick gradient `g`, the
/// rigid slip `w`, the traction bound `bound` [Pa] and the steps per
/// element length `per_step` [1/m]; `last`: the strip's last element
/// (its stored elastic energy released); `range`: the flexibilities' range.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn element_step(
    (px, py): (f64, f64),
    (hx, hy): (f64, f64),
    (gx, gy): (f64, f64),
    (wx, wy): (f64, f64),
    bound: f64,
    per_step: f64,
    last: bool,
    range: [f64; 2],
) -> ElementStep {
    // Compare squares so the stick path needs no square root.
    let h2 = hx * hx + hy * hy;
    let slipping = h2 > bound * bound;
    // The element's flexibility where it slips or releases its
    // energy: |w|/|∂p/∂x| of the stick gradient, within the
    // flexibilities' range (the weighted L with one flexibility).
    let l_per_step = if slipping || last {
        let (g2, w2) = (gx * gx + gy * gy, wx * wx + wy * wy);
        let (lo, hi) = (range[0], range[1]);
        let le = if w2 >= hi * hi * g2 {
            hi
        } else if w2 <= lo * lo * g2 {
            lo
        } else {
            (w2 / g2).sqrt()
        };
        le * per_step
    } else {
        0.0
    };
    // In slip the traction is cut back along itself to the bound;
    // the local slip s = L(p − p_H)/Δx then has the magnitude
    // L(|p_H| − bound)/Δx, opposite to the traction (in full
    // slip, where p_H − p ≈ Δx ∂p/∂x, the rigid slip's).
    let (nxt, nyt, sx, sy, mut dissipation) = if slipping {
        let h = h2.sqrt();
        let scale = bound / h;
        let (nxt, nyt) = (hx * scale, hy * scale);
        // Dissipation with the traction averaged over the step: with
        // one flexibility the elastic energy ½L|p|² released in slip
        // is then accounted exactly and the elements' power sums to
        // the creep-force power.
        let p_old = (px * px + py * py).sqrt();
        (
            nxt,
            nyt,
            l_per_step * (nxt - hx),
            l_per_step * (nyt - hy),
            0.5 * (p_old + bound) * l_per_step * (h - bound),
        )
    } else {
        (hx, hy, 0.0, 0.0, 0.0)
    };
    if last {
        // The traction left at the last centre drops to zero at the
        // trailing edge: its elastic energy is dissipated there too.
        dissipation += 0.5 * l_per_step * (nxt * nxt + nyt * nyt);
    }
    ElementStep {
        px: nxt,
        py: nyt,
        sx,
        sy,
        dissipation,
        slipping,
    }
}

/// The solve with the patch's Kalker coefficients `c` given, at rolling
/// speed `speed` [m/s], calling `visit` for each element: strips in groups
/// of LANES, and within a group element by element from the leading edge.
pub fn fastsim_visit(
    input: &CreepInput,
    c: &KalkerCoefficients,
    params: &FastsimParameters,
    speed: f64,
    mut visit: impl FnMut(&FastsimElement),
) -> CreepForces {
    let Some(flex) = flexibilities(input, c, params.flexibility) else {
        return CreepForces::default();
    };
    let (a, b) = (input.a, input.b);
    let (nx, ny) = (params.nx.max(1), params.ny.max(1));
    let dy = 2.0 * b / ny as f64;
    // Scale the bound so the discrete pressure carries exactly N: then
    // |F| ≤ μN holds on every grid, not only in the limit.
    let strip_half = |j: usize| a * (1.0 - ((-b + (j as f64 + 0.5) * dy) / b).powi(2)).sqrt();
    let shape_integral: f64 = match params.bound {
        // Midpoint rule of 1 − x²/a² − y²/b² along a strip of half-length h, in closed form.
        TractionBound::Parabolic => (0..ny)
            .map(|j| {
                strip_half(j).powi(3) * 2.0 / (a * a)
                    * (2.0 / 3.0 + 1.0 / (3.0 * (nx * nx) as f64))
                    * dy
            })
            .sum(),
        TractionBound::Elliptic => (0..ny)
            .map(|j| {
                let (y, h) = (-b + (j as f64 + 0.5) * dy, strip_half(j));
                let dx = 2.0 * h / nx as f64;
                (0..nx)
                    .map(|i| {
                        (1.0 - ((h - (i as f64 + 0.5) * dx) / a).powi(2) - (y / b).powi(2))
                            .max(0.0)
                            .sqrt()
                    })
                    .sum::<f64>()
                    * dx
                    * dy
            })
            .sum(),
    };
    let peak = input.mu * input.fn_ / shape_integral;
    let (inv_a2, inv_b2) = (1.0 / (a * a), 1.0 / (b * b));
    let (kx, ky) = (flex.kx, flex.ky);
    let (mut fx, mut fy, mut mz, mut slip_area, mut total_area) = (0.0, 0.0, 0.0, 0.0, 0.0);
    // LANES strips advance side by side: each strip's traction recursion is
    // a chain of dependent operations, and independent chains overlap.
    for first in (0..ny).step_by(LANES) {
        let active = (ny - first).min(LANES);
        // Lanes past the last strip repeat it and are not reported.
        let strip = |k: usize| (first + k).min(ny - 1);
        let y: [f64; LANES] = std::array::from_fn(|k| -b + (strip(k) as f64 + 0.5) * dy);
        let half: [f64; LANES] = std::array::from_fn(|k| a * (1.0 - (y[k] / b).powi(2)).sqrt());
        let dx: [f64; LANES] = std::array::from_fn(|k| 2.0 * half[k] / nx as f64);
        let inv_dx: [f64; LANES] = std::array::from_fn(|k| 1.0 / dx[k]);
        let area: [f64; LANES] = std::array::from_fn(|k| dx[k] * dy);
        // The rigid slip's longitudinal part, and the stick traction's gradient.
        let wx: [f64; LANES] = std::array::from_fn(|k| input.cksi - input.cphi * y[k]);
        let gx: [f64; LANES] =
            std::array::from_fn(|k| input.cksi * kx[0] - input.cphi * y[k] * kx[1]);
        total_area += area[..active].iter().sum::<f64>() * nx as f64;
        let (mut px, mut py) = ([0.0; LANES], [0.0; LANES]);
        let mut x_prev = half;
        for i in 0..nx {
            for k in 0..LANES {
                let x = half[k] - (i as f64 + 0.5) * dx[k];
                let step = x_prev[k] - x;
                // The first step from the leading edge is half an element.
                let per_step = if i == 0 { 2.0 * inv_dx[k] } else { inv_dx[k] };
                let x_mid = 0.5 * (x + x_prev[k]);
                let wy = input.ceta + input.cphi * x_mid;
                let gy = input.ceta * ky[0] + input.cphi * x_mid * ky[1];
                let hx = px[k] - step * gx[k];
                let hy = py[k] - step * gy;
                let rho = 1.0 - x * x * inv_a2 - y[k] * y[k] * inv_b2;
                let bound = peak
                    * match params.bound {
                        TractionBound::Parabolic => rho.max(0.0),
                        TractionBound::Elliptic => rho.max(0.0).sqrt(),
                    };
                let e = element_step(
                    (px[k], py[k]),
                    (hx, hy),
                    (gx[k], gy),
                    (wx[k], wy),
                    bound,
                    per_step,
                    i + 1 == nx,
                    flex.range,
                );
                let (nxt, nyt, sx, sy, dissipation, slipping) =
                    (e.px, e.py, e.sx, e.sy, e.dissipation, e.slipping);
                px[k] = nxt;
                py[k] = nyt;
                x_prev[k] = x;
                if k >= active {
                    continue;
                }
                fx += nxt * area[k];
                fy += nyt * area[k];
                mz += (x * nyt - y[k] * nxt) * area[k];
                if slipping {
                    slip_area += area[k];
                }
                visit(&FastsimElement {
                    strip: first + k,
                    x,
                    y: y[k],
                    area: area[k],
                    px: nxt,
                    py: nyt,
                    slip_vx: sx * speed,
                    slip_vy: sy * speed,
                    power_density: dissipation * speed,
                    slipping,
                });
            }
        }
    }
    CreepForces {
        fx,
        fy,
        mz,
        slip_fraction: slip_area / total_area,
    }
}

/// Resultant forces by FASTSIM.
pub fn fastsim(input: &CreepInput, params: &FastsimParameters) -> CreepForces {
    fastsim_with(input, &input.kalker(), params)
}

/// Resultant forces by FASTSIM with the patch's Kalker coefficients given.
pub fn fastsim_with(
    input: &CreepInput,
    c: &KalkerCoefficients,
    params: &FastsimParameters,
) -> CreepForces {
    fastsim_visit(input, c, params, 0.0, |_| {})
}

/// Resultant forces and the per-element tractions, slip velocities and
/// frictional power densities at rolling speed `speed` [m/s].
pub fn fastsim_field(
    input: &CreepInput,
    params: &FastsimParameters,
    speed: f64,
) -> (CreepForces, Vec<FastsimElement>) {
    let mut elements = Vec::with_capacity(params.nx.max(1) * params.ny.max(1));
    let forces = fastsim_visit(input, &input.kalker(), params, speed, |e| elements.push(*e));
    (forces, elements)
}

/// FASTSIM on a non-Hertzian patch ([`NonHertzianPatch`]): its own strips
/// (their positions `t` from the contact point, where the spin's lateral
/// arm is measured, and half-lengths), `params.nx` elements each, the
/// traction bound μ times the patch's semi-elliptic pressure per strip
/// (`Elliptic`) or its parabolic counterpart ∝ X(t)² − x² (`Parabolic`),
/// scaled so the discrete pressure carries exactly its normal force; the
/// flexibilities those of the ellipse of the same area and length-to-width
/// ratio (Kik & Piotrowski's equivalent ellipse; a Hertzian patch is its
/// own). `creepages` ξ, η [-], φ [1/m]; friction `mu`, shear modulus `g`
/// [Pa], Poisson's ratio `nu`, rolling speed `speed` [m/s]; `visit` sees
/// every element (its `strip` the patch's strip index).
#[allow(clippy::too_many_arguments)]
pub fn fastsim_on_patch(
    patch: &NonHertzianPatch,
    creepages: [f64; 3],
    mu: f64,
    g: f64,
    nu: f64,
    params: &FastsimParameters,
    speed: f64,
    mut visit: impl FnMut(&FastsimElement),
) -> CreepForces {
    let (area, ratio) = (
        patch.area(),
        patch.half_length() / patch.half_width().max(1e-12),
    );
    if !(area > 0.0 && ratio > 0.0) {
        return CreepForces::default();
    }
    let a = (area * ratio / PI).sqrt();
    let [cksi, ceta, cphi] = creepages;
    let equivalent = CreepInput {
        a,
        b: a / ratio,
        fn_: patch.normal_force,
        mu,
        cksi,
        ceta,
        cphi,
        g,
        nu,
    };
    let c = equivalent.kalker();
    let Some(flex) = flexibilities(&equivalent, &c, params.flexibility) else {
        return CreepForces::default();
    };
    let nx = params.nx.max(1);
    let dy = patch.width;
    let shape = |h: f64, x: f64| match params.bound {
        TractionBound::Parabolic => (h * h - x * x).max(0.0),
        TractionBound::Elliptic => (h * h - x * x).max(0.0).sqrt(),
    };
    let centre = |h: f64, i: usize| h - (i as f64 + 0.5) * 2.0 * h / nx as f64;
    let shape_integral: f64 = patch
        .strips
        .iter()
        .map(|s| {
            let dx = 2.0 * s.half_length / nx as f64;
            (0..nx)
                .map(|i| shape(s.half_length, centre(s.half_length, i)))
                .sum::<f64>()
                * dx
                * dy
        })
        .sum();
    let peak = mu * patch.normal_force / shape_integral.max(f64::MIN_POSITIVE);
    let (kx, ky) = (flex.kx, flex.ky);
    let (mut fx, mut fy, mut mz, mut slip_area, mut total_area) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (j, s) in patch.strips.iter().enumerate() {
        let (y, h) = (s.t, s.half_length);
        if h <= 0.0 {
            continue;
        }
        let dx = 2.0 * h / nx as f64;
        let element_area = dx * dy;
        total_area += element_area * nx as f64;
        let wx = cksi - cphi * y;
        let gx = cksi * kx[0] - cphi * y * kx[1];
        let (mut px, mut py, mut x_prev) = (0.0, 0.0, h);
        for i in 0..nx {
            let x = centre(h, i);
            let step = x_prev - x;
            let per_step = if i == 0 { 2.0 / dx } else { 1.0 / dx };
            let x_mid = 0.5 * (x + x_prev);
            let wy = ceta + cphi * x_mid;
            let gy = ceta * ky[0] + cphi * x_mid * ky[1];
            let e = element_step(
                (px, py),
                (px - step * gx, py - step * gy),
                (gx, gy),
                (wx, wy),
                peak * shape(h, x),
                per_step,
                i + 1 == nx,
                flex.range,
            );
            (px, py, x_prev) = (e.px, e.py, x);
            fx += e.px * element_area;
            fy += e.py * element_area;
            mz += (x * e.py - y * e.px) * element_area;
            if e.slipping {
                slip_area += element_area;
            }
            visit(&FastsimElement {
                strip: j,
                x,
                y,
                area: element_area,
                px: e.px,
                py: e.py,
                slip_vx: e.sx * speed,
                slip_vy: e.sy * speed,
                power_density: e.dissipation * speed,
                slipping: e.slipping,
            });
        }
    }
    CreepForces {
        fx,
        fy,
        mz,
        slip_fraction: slip_area / total_area.max(f64::MIN_POSITIVE),
    }
}
