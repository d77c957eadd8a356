//! `creep_forces`, the CPU twin of the `creep_forces` kernel
//! (`shaders/creep_forces.wgsl`): one patch's creep forces by a law of
//! `contact::creep`, in f64.

use crate::contact::creep::{CreepForces, CreepInput, CreepMethod};
use crate::contact::kalker::KalkerCoefficients;

/// The creep forces of one patch (its Kalker coefficients `kalker`) by `method`.
pub fn creep_forces(
    input: &CreepInput,
    kalker: &KalkerCoefficients,
    method: &CreepMethod,
) -> CreepForces {
    method.evaluate_with(input, kalker)
}
