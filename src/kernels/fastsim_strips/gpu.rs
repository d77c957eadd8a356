//! Host side of the `fastsim_strips` kernel (`shaders/fastsim_strips.wgsl`): one
//! invocation per patch.

use super::records::FastsimTotals;
use super::{FastsimBatch, FastsimOutput};
use crate::contact::CreepForces;
use crate::error::Result;
use crate::kernels::context::{Binding, GpuContext};
use crate::kernels::patch::Patch;

/// Solves `batch` in dispatches that fit the adapter's limits.
pub fn run(gpu: &GpuContext, batch: &FastsimBatch) -> Result<FastsimOutput> {
    let ny = batch.params(0).ny as usize;
    let strip_bytes = ny * size_of::<f32>();
    let per_dispatch =
        gpu.per_dispatch(&[size_of::<Patch>(), size_of::<FastsimTotals>(), strip_bytes]);
    let n = batch.problems.len();
    let mut out = FastsimOutput {
        forces: Vec::with_capacity(n),
        power: Vec::with_capacity(n),
        strip_power: Vec::with_capacity(n * ny),
        strip_mass: Vec::with_capacity(n * ny),
    };
    for chunk in batch.problems.chunks(per_dispatch) {
        let records: Vec<Patch> = chunk
            .iter()
            .map(|p| Patch::new(&p.input, &p.kalker, p.speed))
            .collect();
        let m = records.len();
        let bytes = gpu.dispatch(
            super::NAME,
            bytemuck::bytes_of(&batch.params(m)),
            &[
                Binding::Input(bytemuck::cast_slice(&records)),
                Binding::Output(m * size_of::<FastsimTotals>()),
                Binding::Output(m * strip_bytes),
                Binding::Output(m * strip_bytes),
            ],
            m,
            1,
        )?;
        let totals: Vec<FastsimTotals> = bytemuck::pod_collect_to_vec(&bytes[0]);
        for t in totals {
            out.forces.push(CreepForces {
                fx: t.fx.into(),
                fy: t.fy.into(),
                mz: t.mz.into(),
                slip_fraction: t.slip_fraction.into(),
            });
            out.power.push(t.power.into());
        }
        let floats = |b: &[u8]| {
            bytemuck::pod_collect_to_vec::<u8, f32>(b)
                .into_iter()
                .map(f64::from)
        };
        out.strip_power.extend(floats(&bytes[1]));
        out.strip_mass.extend(floats(&bytes[2]));
    }
    Ok(out)
}
