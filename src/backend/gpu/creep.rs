//! Host side of the `creep_forces` kernel (`shaders/creep_forces.wgsl`):
//! one invocation per patch.

use super::{Binding, GpuBackend};
use crate::backend::CreepBatch;
use crate::backend::records::{
    CREEP_LAWS_WGSL, CREEP_RECORDS_WGSL, CREEP_WGSL, CreepOutput, PATCH_WGSL, Patch,
};
use crate::contact::creep::CreepForces;
use crate::error::Result;

/// The compiled kernel.
pub(super) fn pipeline(device: &wgpu::Device) -> Result<wgpu::ComputePipeline> {
    super::pipeline(
        device,
        format!("{PATCH_WGSL}\n{CREEP_RECORDS_WGSL}\n{CREEP_LAWS_WGSL}\n{CREEP_WGSL}"),
        "creep_forces",
    )
}

/// Solves `batch` (an analytic law) in dispatches that fit the adapter's limits.
pub(super) fn run(gpu: &GpuBackend, batch: &CreepBatch) -> Result<Vec<CreepForces>> {
    let per_dispatch = gpu.per_dispatch(&[size_of::<Patch>(), size_of::<CreepOutput>()]);
    let mut out = Vec::with_capacity(batch.problems.len());
    for chunk in batch.problems.chunks(per_dispatch) {
        let records: Vec<Patch> = chunk.iter().map(|(i, k)| Patch::new(i, k, 1.0)).collect();
        let m = records.len();
        let bytes = gpu.dispatch(
            &gpu.creep,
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
