//! FASTSIM's frictional power and worn mass across a patch, strip by
//! strip: what a wear sample carries to the distribution. [`strip_wear`]
//! solves one patch by the reference FASTSIM (`contact::fastsim`, f64);
//! the `fastsim_strips` kernel's CPU twin
//! (`kernels::fastsim_strips::cpu::fastsim_strips`) runs it on every patch
//! of a batch, as `shaders/fastsim_strips.wgsl` does one patch per invocation.
//! [`patch_strip_wear`] does the same on a non-Hertzian patch (FASTSIM on
//! its own strips, `contact::fastsim::fastsim_on_patch`), on the host.

use crate::contact::fastsim::{FastsimElement, FastsimParameters, fastsim_on_patch, fastsim_visit};
use crate::contact::kalker::KalkerCoefficients;
use crate::contact::non_hertzian::NonHertzianPatch;
use crate::contact::{CreepForces, CreepInput};
use crate::wear::law::{ElementLoad, WearLaw};
use std::f64::consts::PI;

/// Solves one patch (its Kalker coefficients `kalker`, rolling speed
/// `speed` [m/s]) on `grid`, writing per strip (`grid.ny`, from y = −b)
/// the frictional power [W] into `strip_power` and the mass worn per metre
/// rolled by `law` [kg/m] into `strip_mass`: a local law (USFD, Archard)
/// element by element, BRR on the patch's T-gamma (power / speed) shared
/// by the strips' power. Returns the creep forces and the patch's power [W].
pub fn strip_wear(
    input: &CreepInput,
    kalker: &KalkerCoefficients,
    grid: &FastsimParameters,
    law: &WearLaw,
    speed: f64,
    strip_power: &mut [f64],
    strip_mass: &mut [f64],
) -> (CreepForces, f64) {
    strip_power.fill(0.0);
    strip_mass.fill(0.0);
    let (a, b) = (input.a, input.b);
    let p0 = 1.5 * input.fn_ / (PI * a * b);
    let forces = fastsim_visit(input, kalker, grid, speed, |e| {
        let pressure = || {
            p0 * (1.0 - (e.x / a).powi(2) - (e.y / b).powi(2))
                .max(0.0)
                .sqrt()
        };
        add_element(e, pressure, law, speed, strip_power, strip_mass);
    });
    let power = share_patch_mass(law, speed, strip_power, strip_mass);
    (forces, power)
}

/// One element's frictional power [W] onto its strip, and under a local
/// law its worn mass per metre [kg/m] at the element's `pressure` [Pa].
fn add_element(
    e: &FastsimElement,
    pressure: impl Fn() -> f64,
    law: &WearLaw,
    speed: f64,
    strip_power: &mut [f64],
    strip_mass: &mut [f64],
) {
    strip_power[e.strip] += e.power_density * e.area;
    if law.is_local() {
        let load = ElementLoad {
            power_density: e.power_density,
            pressure: pressure(),
            slip_speed: e.slip_vx.hypot(e.slip_vy),
            area: e.area,
        };
        strip_mass[e.strip] += law.element_mass_rate(&load, speed);
    }
}

/// Under a patch law (BRR) the patch's worn mass shared by the strips'
/// power; returns the patch's power [W].
fn share_patch_mass(law: &WearLaw, speed: f64, strip_power: &[f64], strip_mass: &mut [f64]) -> f64 {
    let power: f64 = strip_power.iter().sum();
    if !law.is_local() && power > 0.0 {
        let m = law.patch_mass_rate(power / speed);
        for (mj, pj) in strip_mass.iter_mut().zip(strip_power.iter()) {
            *mj = m * pj / power;
        }
    }
    power
}

/// Where a non-Hertzian patch's strips lie across it: the centre of their
/// span from the contact point and its half-width, along the contact
/// plane's lateral axis [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripSpan {
    /// Centre of the span from the contact point [m].
    pub offset: f64,
    /// Half-width of the span [m].
    pub half_width: f64,
}

/// [`strip_wear`] on a non-Hertzian patch: the patch coarsened onto
/// `strip_power.len()` equal strips across its span
/// ([`NonHertzianPatch::coarsened`], the resolution of the ellipse's
/// FASTSIM grid), FASTSIM on those strips (`patch`'s lateral axis the
/// creepages'), the local laws with the patch's own pressure
/// `P √(X² − x²)`; returns the strips' span. `input` gives the creepages,
/// friction and elastic constants (its a, b, N unused).
pub fn patch_strip_wear(
    patch: &NonHertzianPatch,
    input: &CreepInput,
    grid: &FastsimParameters,
    law: &WearLaw,
    speed: f64,
    strip_power: &mut [f64],
    strip_mass: &mut [f64],
) -> StripSpan {
    strip_power.fill(0.0);
    strip_mass.fill(0.0);
    let coarse = patch.coarsened(strip_power.len());
    fastsim_on_patch(
        &coarse,
        [input.cksi, input.ceta, input.cphi],
        input.mu,
        input.g,
        input.nu,
        grid,
        speed,
        |e| {
            let h = coarse.strips[e.strip].half_length;
            let pressure = || coarse.scale * (h * h - e.x * e.x).max(0.0).sqrt();
            add_element(e, pressure, law, speed, strip_power, strip_mass);
        },
    );
    share_patch_mass(law, speed, strip_power, strip_mass);
    match (coarse.strips.first(), coarse.strips.last()) {
        (Some(a), Some(b)) => StripSpan {
            offset: 0.5 * (a.t + b.t),
            half_width: coarse.half_width(),
        },
        _ => StripSpan {
            offset: 0.0,
            half_width: 0.0,
        },
    }
}
