//! `fastsim_strips`, the CPU twin of the kernel: every patch of a batch by
//! the reference FASTSIM (f64), in parallel.

use super::{FastsimBatch, FastsimOutput};
use rayon::prelude::*;

/// Solves every patch of `batch`.
pub fn fastsim_strips(batch: &FastsimBatch) -> FastsimOutput {
    let ny = batch.grid.ny.max(1);
    let n = batch.problems.len();
    let (mut strip_power, mut strip_mass) = (vec![0.0; n * ny], vec![0.0; n * ny]);
    let (forces, power) = batch
        .problems
        .par_iter()
        .zip(strip_power.par_chunks_mut(ny))
        .zip(strip_mass.par_chunks_mut(ny))
        .map(|((p, sp), sm)| {
            crate::wear::strips::strip_wear(
                &p.input,
                &p.kalker,
                &batch.grid,
                &batch.law,
                p.speed,
                sp,
                sm,
            )
        })
        .unzip();
    FastsimOutput {
        forces,
        power,
        strip_power,
        strip_mass,
    }
}
