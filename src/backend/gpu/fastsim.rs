//! Host side of the `fastsim_strips` kernel (`shaders/fastsim.wgsl`): one
//! invocation per patch, 64 per workgroup.

use super::GpuBackend;
use crate::backend::records::{FASTSIM_RECORDS_WGSL, FASTSIM_WGSL, FastsimPatch, FastsimTotals};
use crate::backend::{FastsimBatch, FastsimOutput};
use crate::contact::creep::CreepForces;
use crate::error::{Error, Result};
use wgpu::util::DeviceExt;

/// Invocations per workgroup (the kernel's `@workgroup_size`).
const WORKGROUP: u32 = 64;

/// The compiled kernel.
pub(super) struct FastsimKernel {
    pipeline: wgpu::ComputePipeline,
}

impl FastsimKernel {
    pub(super) fn new(device: &wgpu::Device) -> Result<Self> {
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("fastsim.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                format!("{FASTSIM_RECORDS_WGSL}\n{FASTSIM_WGSL}").into(),
            ),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("fastsim_strips"),
            layout: None,
            module: &module,
            entry_point: Some("fastsim_strips"),
            compilation_options: Default::default(),
            cache: None,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(Error::Gpu(format!("building the FASTSIM kernel: {e}")));
        }
        Ok(Self { pipeline })
    }

    /// Solves `batch` in dispatches that fit the adapter's limits.
    pub(super) fn run(&self, gpu: &GpuBackend, batch: &FastsimBatch) -> Result<FastsimOutput> {
        let params = batch.params(0);
        let ny = params.ny as usize;
        let binding = gpu.limits.max_storage_buffer_binding_size as usize;
        let per_dispatch = [
            binding / size_of::<FastsimPatch>(),
            binding / size_of::<FastsimTotals>(),
            binding / (ny * size_of::<f32>()),
            gpu.limits.max_compute_workgroups_per_dimension as usize * WORKGROUP as usize,
        ]
        .into_iter()
        .min()
        .unwrap_or(1)
        .max(1);
        let n = batch.problems.len();
        let mut out = FastsimOutput {
            forces: Vec::with_capacity(n),
            power: Vec::with_capacity(n),
            strip_power: Vec::with_capacity(n * ny),
            strip_mass: Vec::with_capacity(n * ny),
        };
        for chunk in batch.problems.chunks(per_dispatch) {
            let records: Vec<FastsimPatch> = chunk.iter().map(|p| p.record()).collect();
            let (totals, power, mass) = self.dispatch(gpu, batch, &records)?;
            for t in totals {
                out.forces.push(CreepForces {
                    fx: t.fx.into(),
                    fy: t.fy.into(),
                    mz: t.mz.into(),
                    slip_fraction: t.slip_fraction.into(),
                });
                out.power.push(t.power.into());
            }
            out.strip_power.extend(power.into_iter().map(f64::from));
            out.strip_mass.extend(mass.into_iter().map(f64::from));
        }
        Ok(out)
    }

    /// One dispatch over `patches`.
    fn dispatch(
        &self,
        gpu: &GpuBackend,
        batch: &FastsimBatch,
        patches: &[FastsimPatch],
    ) -> Result<(Vec<FastsimTotals>, Vec<f32>, Vec<f32>)> {
        let device = &gpu.device;
        let params = batch.params(patches.len());
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("fastsim params"),
            contents: bytemuck::bytes_of(&params),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("fastsim patches"),
            contents: bytemuck::cast_slice(patches),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let output = |label, size: usize| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        };
        let totals_size = patches.len() * size_of::<FastsimTotals>();
        let strips_size = patches.len() * params.ny as usize * size_of::<f32>();
        let totals = output("fastsim totals", totals_size);
        let power = output("fastsim strip power", strips_size);
        let mass = output("fastsim strip mass", strips_size);
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fastsim"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: input.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: totals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: power.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: mass.as_entire_binding(),
                },
            ],
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups((patches.len() as u32).div_ceil(WORKGROUP), 1, 1);
        }
        let bytes = gpu.download(
            encoder,
            &[
                (&totals, totals_size as u64),
                (&power, strips_size as u64),
                (&mass, strips_size as u64),
            ],
        )?;
        Ok((
            bytemuck::pod_collect_to_vec(&bytes[0]),
            bytemuck::pod_collect_to_vec(&bytes[1]),
            bytemuck::pod_collect_to_vec(&bytes[2]),
        ))
    }
}
