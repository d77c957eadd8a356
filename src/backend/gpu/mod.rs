//! The GPU backend: one wgpu device and queue, and the kernels' pipelines,
//! built once and reused for every batch. Batches are split to fit the
//! adapter's limits (storage-binding size, workgroups per dimension);
//! every readback goes through [`GpuBackend::download`].

mod fastsim;

use super::{Backend, FastsimBatch, FastsimOutput};
use crate::error::{Error, Result};

/// wgpu's device, queue and the compiled kernels.
pub struct GpuBackend {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    limits: wgpu::Limits,
    fastsim: fastsim::FastsimKernel,
}

impl GpuBackend {
    /// The first high-performance adapter with compute shaders, its
    /// device and the kernels; `None` where no such adapter exists.
    /// Software adapters (Mesa's llvmpipe) count.
    pub fn new() -> Result<Option<Self>> {
        Self::with_software(true)
    }

    /// As [`GpuBackend::new`], software adapters counted only where `software`.
    pub fn with_software(software: bool) -> Result<Option<Self>> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
        let Ok(adapter) =
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                ..Default::default()
            }))
        else {
            return Ok(None);
        };
        let caps = adapter.get_downlevel_capabilities();
        let is_software = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        if !caps.flags.contains(wgpu::DownlevelFlags::COMPUTE_SHADERS) || (is_software && !software)
        {
            return Ok(None);
        }
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("railwear"),
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| Error::Gpu(format!("no device on the adapter: {e}")))?;
        let fastsim = fastsim::FastsimKernel::new(&device)?;
        Ok(Some(Self {
            device,
            queue,
            info: adapter.get_info(),
            limits,
            fastsim,
        }))
    }

    /// The adapter's name and graphics API, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)`.
    pub fn adapter(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }

    /// Submits `encoder` after copying each `(buffer, bytes)` to a mapped
    /// staging buffer, waits for the device, and returns the bytes of each.
    fn download(
        &self,
        mut encoder: wgpu::CommandEncoder,
        sources: &[(&wgpu::Buffer, u64)],
    ) -> Result<Vec<Vec<u8>>> {
        let staging: Vec<wgpu::Buffer> = sources
            .iter()
            .map(|&(buffer, size)| {
                let s = self.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("readback"),
                    size,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                encoder.copy_buffer_to_buffer(buffer, 0, &s, 0, size);
                s
            })
            .collect();
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        self.queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        for (k, s) in staging.iter().enumerate() {
            let tx = tx.clone();
            s.map_async(wgpu::MapMode::Read, .., move |r| {
                let _ = tx.send((k, r));
            });
        }
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| Error::Gpu(format!("waiting for the device: {e}")))?;
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(Error::Gpu(format!("the kernel's dispatch failed: {e}")));
        }
        drop(tx);
        for (k, r) in rx.iter() {
            r.map_err(|e| Error::Gpu(format!("reading back buffer {k}: {e}")))?;
        }
        staging
            .iter()
            .map(|s| {
                let view = s
                    .get_mapped_range(..)
                    .map_err(|e| Error::Gpu(format!("reading back: {e}")))?;
                Ok(view.to_vec())
            })
            .collect()
    }
}

impl Backend for GpuBackend {
    fn name(&self) -> String {
        format!("gpu: {}", self.adapter())
    }

    fn fastsim(&self, batch: &FastsimBatch) -> Result<FastsimOutput> {
        self.fastsim.run(self, batch)
    }
}
