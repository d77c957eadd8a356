//! FASTSIM's frictional power and worn mass across a patch, strip by
//! strip: what a wear sample carries to the distribution. [`strip_wear`]
//! solves one patch by the reference FASTSIM (`contact::fastsim`, f64);
//! the `fastsim_strips` kernel's CPU twin
//! (`kernels::fastsim_strips::cpu::fastsim_strips`) runs it on every patch
//! of a batch, as `shaders/fastsim_strips.wgsl` does one patch per invocation.

use crate::contact::fastsim::{FastsimParameters, fastsim_visit};
use crate::contact::kalker::KalkerCoefficients;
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
        strip_power[e.strip] += e.power_density * e.area;
        if law.is_local() {
            let rho = 1.0 - (e.x / a).powi(2) - (e.y / b).powi(2);
            let load = ElementLoad {
                power_density: e.power_density,
                pressure: p0 * rho.max(0.0).sqrt(),
                slip_speed: e.slip_vx.hypot(e.slip_vy),
                area: e.area,
            };
            strip_mass[e.strip] += law.element_mass_rate(&load, speed);
        }
    });
    let power: f64 = strip_power.iter().sum();
    if !law.is_local() && power > 0.0 {
        let m = law.patch_mass_rate(power / speed);
        for (mj, pj) in strip_mass.iter_mut().zip(strip_power.iter()) {
            *mj = m * pj / power;
        }
    }
    (forces, power)
}
