//! The `creep_forces` kernel (`shaders/creep_forces.wgsl`): the creep
//! forces of a batch of Hertzian patches by a saturated creep law, one
//! invocation per patch. CPU twin: [`cpu::creep_forces`].

pub mod cpu;
pub mod gpu;
pub mod records;

use crate::contact::CreepInput;
use crate::contact::creep::CreepMethod;
use crate::contact::fastsim::{FastsimParameters, FastsimProblem};
use crate::contact::kalker::KalkerCoefficients;
use crate::kernels::fastsim_strips::FastsimBatch;
use crate::wear::law::WearLaw;
use records::CreepParams;

/// The kernel's name (its entry point).
pub const NAME: &str = "creep_forces";

/// A batch of tangential problems for one creep law.
#[derive(Debug, Clone)]
pub struct CreepBatch {
    /// Each problem with its patch's Kalker coefficients.
    pub problems: Vec<(CreepInput, KalkerCoefficients)>,
    /// The law.
    pub method: CreepMethod,
}

impl CreepBatch {
    /// The creep-force kernel's dispatch record for `n` patches (an analytic law).
    pub fn params(&self, n: usize) -> CreepParams {
        let method = crate::kernels::code::creep(&self.method);
        let p = match self.method {
            CreepMethod::Polach(p) => p,
            _ => Default::default(),
        };
        CreepParams {
            n_patches: n as u32,
            method,
            ka: p.ka as f32,
            ks: p.ks as f32,
        }
    }

    /// The batch as FASTSIM problems on `grid` (speed 1 m/s, no wear asked for).
    pub fn as_fastsim(&self, grid: FastsimParameters) -> FastsimBatch {
        FastsimBatch {
            problems: self
                .problems
                .iter()
                .map(|&(input, kalker)| FastsimProblem {
                    input,
                    kalker,
                    speed: 1.0,
                })
                .collect(),
            grid,
            law: WearLaw::Brr,
        }
    }
}
