//! `creep_forces`, the CPU twin of the kernel: every patch of a batch by
//! its law of `contact::creep`, in f64, in parallel.

use super::CreepBatch;
use crate::contact::CreepForces;
use rayon::prelude::*;

/// The creep forces of every problem of `batch`.
pub fn creep_forces(batch: &CreepBatch) -> Vec<CreepForces> {
    batch
        .problems
        .par_iter()
        .map(|(i, k)| batch.method.evaluate_with(i, k))
        .collect()
}
