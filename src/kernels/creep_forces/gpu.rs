//! Host side of the `creep_forces` kernel (`shaders/creep_forces.wgsl`):
//! one invocation per patch.

use super::CreepBatch;
use super::records::CreepOutput;
use crate::contact::CreepForces;
use crate::error::Result;
use crate::kernels::context::{Binding, GpuContext};
use crate::kernels::patch::Patch;

/// Solves `batch` (an analytic law) in dispatches that fit the adapter's limits.
pub fn run(gpu: &GpuContext, batch: &CreepBatch) -> Result<Vec<CreepForces>> {
    let per_dispatch = gpu.per_dispatch(&[size_of::<Patch>(), size_of::<CreepOutput>()]);
    let mut out = Vec::with_capacity(batch.problems.len());
    for chunk in batch.problems.chunks(per_dispatch) {
        let records: Vec<Patch> = chunk.iter().map(|(i, k)| Patch::new(i, k, 1.0)).collect();
        let m = records.len();
        let bytes = gpu.dispatch(
            super::NAME,
            bytemuck::bytes_of(&batch.params(m)),
            &[
                Binding::Input(bytemuck::cast_slice(&records)),
                Binding::Output(m * size_of::<CreepOutput>()),
            ],
            m,
            1,
        )?;
        let forces: Vec<CreepOutput> = bytemuck::pod_collect_to_vec(&bytes[0]);
        out.extend(forces.into_iter().map(|f| CreepForces {
            fx: f.fx.into(),
            fy: f.fy.into(),
            mz: f.mz.into(),
            slip_fraction: f.slip_fraction.into(),
        }));
    }
    Ok(out)
}
