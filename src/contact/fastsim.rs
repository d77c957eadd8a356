//! FASTSIM: Kalker's fast algorithm for the simplified theory of rolling
//! contact (J.J. Kalker, *A fast algorithm for the simplified theory of
//! rolling contact*, Vehicle System Dynamics 11 (1982) 1–13).
//!
//! The elliptic patch is cut into `ny` strips parallel to the rolling
//! direction, each into `nx` equal elements. Along a strip, from the
//! leading edge `x = a(y)`, the surface traction follows the rigid slip
//! `w = (ξ − φy, η + φx)` with one flexibility `L` (Kalker's weighted
//! `L = (|ξ|L1 + |η|L2 + |φ|√(ab) L3)/√(ξ² + η² + abφ²)`, with
//! `L1 = 8a/(3GC11)`, `L2 = 8a/(3GC22)`, `L3 = πa²/(4G√(ab)C23)`), so that
//! each pure creepage gives Kalker's linear Fx or Fy in the small-creepage
//! limit; where the traction would exceed the bound `μ p(x, y)` (parabolic
//! by default, the Hertzian ellipsoid as an option) the element slips and
//! the traction is cut back to the bound along its own direction.
//!
//! One flexibility keeps the simplified theory a consistent elastic model
//! (displacement = L · traction), so the local slip and the frictional
//! power are well defined and add up to the creep-force power, which the
//! wear model needs. The price: for lateral creepage combined with spin in
//! the linear regime, Fy falls short of Kalker's linear theory (by 22 % at
//! a/b = 0.5 with φ·√(ab) = η, a case of `datasets/creep_sweep.csv`);
//! three separate flexibilities would fix that limit but leave the slip
//! undefined.
//!
//! Tractions are evaluated at element centres (the first step from the
//! leading edge is half an element), so the stick solution integrates
//! exactly along x; the local slip `s = w + L Δp/Δx` is zero in stick and
//! opposite to the traction in slip, and `|p|·|s|·V` (with |p| averaged
//! over the element's step, and the elastic energy still stored at a
//! strip's last centre released there, which makes the elements'
//! dissipation add up to the creep-force power −V(Fx ξ + Fy η + Mz φ)) is
//! the frictional power density that the wear distribution uses.

use super::creep::{CreepForces, CreepInput};
use super::kalker::KalkerCoefficients;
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

/// Discretisation and bound of a FASTSIM solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimParameters {
    /// Elements per strip along the rolling direction.
    pub nx: usize,
    /// Strips across the patch.
    pub ny: usize,
    /// Shape of the traction bound.
    pub bound: TractionBound,
}

impl Default for FastsimParameters {
    /// 30 × 30: forces within 0.5 % of the converged grid for the cases in the tests.
    fn default() -> Self {
        Self {
            nx: 30,
            ny: 30,
            bound: TractionBound::Parabolic,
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

/// Kalker's weighted flexibility L [m/Pa] for the creepages of `input`, or `None` when all creepages vanish.
fn flexibility(input: &CreepInput, c: &KalkerCoefficients) -> Option<f64> {
    let (a, b, g) = (input.a, input.b, input.g);
    let sq = (a * b).sqrt();
    let l1 = 8.0 * a / (3.0 * g * c.c11);
    let l2 = 8.0 * a / (3.0 * g * c.c22);
    let l3 = PI * a * a / (4.0 * g * sq * c.c23);
    let norm = (input.cksi.powi(2) + input.ceta.powi(2) + (sq * input.cphi).powi(2)).sqrt();
    (norm > 0.0).then(|| {
        (input.cksi.abs() * l1 + input.ceta.abs() * l2 + (sq * input.cphi).abs() * l3) / norm
    })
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
    let Some(l) = flexibility(input, c) else {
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
    let (inv_l, inv_a2, inv_b2) = (1.0 / l, 1.0 / (a * a), 1.0 / (b * b));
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
        let wx: [f64; LANES] = std::array::from_fn(|k| input.cksi - input.cphi * y[k]);
        total_area += area[..active].iter().sum::<f64>() * nx as f64;
        let (mut px, mut py) = ([0.0; LANES], [0.0; LANES]);
        let mut x_prev = half;
        for i in 0..nx {
            for k in 0..LANES {
                let x = half[k] - (i as f64 + 0.5) * dx[k];
                let step = x_prev[k] - x;
                // The first step from the leading edge is half an element.
                let l_per_step = l * if i == 0 { 2.0 * inv_dx[k] } else { inv_dx[k] };
                let wy = input.ceta + input.cphi * 0.5 * (x + x_prev[k]);
                let hx = px[k] - step * wx[k] * inv_l;
                let hy = py[k] - step * wy * inv_l;
                let rho = 1.0 - x * x * inv_a2 - y[k] * y[k] * inv_b2;
                let bound = peak
                    * match params.bound {
                        TractionBound::Parabolic => rho.max(0.0),
                        TractionBound::Elliptic => rho.max(0.0).sqrt(),
                    };
                // Compare squares so the stick path needs no square root.
                let h2 = hx * hx + hy * hy;
                let slipping = h2 > bound * bound;
                // In slip the traction is cut back along itself to the bound;
                // the local slip s = L(p − p_H)/Δx then has the magnitude
                // L(|p_H| − bound)/Δx, opposite to the traction.
                let (nxt, nyt, sx, sy, mut dissipation) = if slipping {
                    let h = h2.sqrt();
                    let scale = bound / h;
                    let (nxt, nyt) = (hx * scale, hy * scale);
                    // Dissipation with the traction averaged over the step: the
                    // elastic energy ½L|p|² released in slip is then accounted
                    // exactly and the elements' power sums to the creep-force power.
                    let p_old = (px[k] * px[k] + py[k] * py[k]).sqrt();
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
                if i + 1 == nx {
                    // The traction left at the last centre drops to zero at the
                    // trailing edge: its elastic energy is dissipated there too.
                    dissipation += 0.5 * l_per_step * (nxt * nxt + nyt * nyt);
                }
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
