//! The GPU context below the kernels: one wgpu device and queue, the
//! kernels' pipelines (compiled once from the WGSL they are given, and
//! reused for every batch), the adapter's binding limits that batches are
//! split to fit (storage-binding size, workgroups per dimension), one
//! dispatch path and the single readback path ([`GpuContext::download`]).
//! It knows no kernel: `kernels` above it brings their sources.

use crate::error::{Error, Result};

/// One buffer of a dispatch, bound in order after the uniform.
pub enum Binding<'b> {
    /// Records the kernel reads.
    Input(&'b [u8]),
    /// Records the kernel reads and writes, read back after the last dispatch.
    State(&'b [u8]),
    /// A zeroed buffer of this many bytes the kernel writes, read back.
    Output(usize),
    /// A zeroed buffer of this many bytes the kernel works in, not read back.
    Scratch(usize),
}

/// Invocations per workgroup of every kernel on a hardware adapter (their
/// `@workgroup_size(WORKGROUP_SIZE)`, a pipeline override).
pub const WORKGROUP: u32 = 64;
/// ... and on a software one: llvmpipe runs a workgroup on one thread in
/// 8-lane vectors (256-bit f32), so 8 a workgroup spreads a batch of a few
/// dozen passes over every core (64 left all but one idle: the standard
/// pass ran 1.8× faster at 8).
pub const SOFTWARE_WORKGROUP: u32 = 8;

/// Compiles `source` and its compute entry point `entry` with `workgroup`
/// invocations per workgroup.
fn pipeline(
    device: &wgpu::Device,
    source: String,
    entry: &str,
    workgroup: u32,
) -> Result<wgpu::ComputePipeline> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(entry),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module: &module,
        entry_point: Some(entry),
        compilation_options: wgpu::PipelineCompilationOptions {
            constants: &[("WORKGROUP_SIZE", workgroup as f64)],
            ..Default::default()
        },
        cache: None,
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(Error::Gpu(format!("building the kernel `{entry}`: {e}")));
    }
    Ok(pipeline)
}

/// wgpu's device, queue and the compiled kernels.
pub struct GpuContext {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    limits: wgpu::Limits,
    /// Each kernel's entry point and pipeline.
    pipelines: Vec<(&'static str, wgpu::ComputePipeline)>,
    /// Invocations per workgroup of every pipeline.
    workgroup: u32,
    /// The first fault the device reported outside an error scope (an
    /// allocation out of memory, the device lost): every later dispatch
    /// fails with it, never a result from a broken device.
    fault: std::sync::Arc<std::sync::Mutex<Option<String>>>,
}

impl GpuContext {
    /// The first high-performance adapter with compute shaders, its
    /// device and the pipelines of `kernels` (entry point, whole WGSL
    /// source); `None` where no such adapter exists, or where it is a
    /// software one (Mesa's llvmpipe) and `software` is false.
    pub fn new(software: bool, kernels: &[(&'static str, String)]) -> Result<Option<Self>> {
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
        // Faults become errors of the next dispatch instead of wgpu's default panic.
        let fault = std::sync::Arc::new(std::sync::Mutex::new(None::<String>));
        let record = |fault: &std::sync::Arc<std::sync::Mutex<Option<String>>>, what: String| {
            if let Ok(mut f) = fault.lock() {
                f.get_or_insert(what);
            }
        };
        {
            let fault = fault.clone();
            device.on_uncaptured_error(std::sync::Arc::new(move |e: wgpu::Error| {
                record(&fault, e.to_string())
            }));
        }
        {
            let fault = fault.clone();
            device.set_device_lost_callback(move |reason, message| {
                record(&fault, format!("device lost ({reason:?}): {message}"))
            });
        }
        let workgroup = if is_software {
            SOFTWARE_WORKGROUP
        } else {
            WORKGROUP
        };
        let pipelines = kernels
            .iter()
            .map(|(entry, source)| {
                Ok((*entry, pipeline(&device, source.clone(), entry, workgroup)?))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Some(Self {
            pipelines,
            workgroup,
            fault,
            device,
            queue,
            info: adapter.get_info(),
            limits,
        }))
    }

    /// The device's fault, if it reported one: an error naming it.
    pub fn check(&self) -> Result<()> {
        match self.fault.lock().ok().and_then(|f| f.clone()) {
            Some(f) => Err(Error::Gpu(format!("the device failed: {f}"))),
            None => Ok(()),
        }
    }

    /// Loses the device on purpose, as a driver reset would (the fault
    /// tests: every later dispatch must fail with an error, not answer).
    pub fn lose_device(&self) {
        self.device.destroy();
    }

    /// The adapter's name and graphics API, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)`.
    pub fn adapter(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }

    /// The pipeline of the kernel with entry point `entry`.
    pub fn pipeline(&self, entry: &str) -> Result<&wgpu::ComputePipeline> {
        self.pipelines
            .iter()
            .find(|p| p.0 == entry)
            .map(|p| &p.1)
            .ok_or_else(|| Error::Gpu(format!("no kernel `{entry}` was compiled")))
    }

    /// Bytes one storage binding may hold on this adapter.
    pub fn binding_limit(&self) -> usize {
        self.limits
            .max_storage_buffer_binding_size
            .min(self.limits.max_buffer_size) as usize
    }

    /// Items of `item_bytes` per item (each input and output record) that
    /// one dispatch may take: every binding within the adapter's
    /// storage-binding size, the workgroups within its count per dimension.
    pub fn per_dispatch(&self, item_bytes: &[usize]) -> usize {
        let binding = self.binding_limit();
        item_bytes
            .iter()
            .map(|b| binding / b.max(&1))
            .chain([
                self.limits.max_compute_workgroups_per_dimension as usize * self.workgroup as usize
            ])
            .min()
            .unwrap_or(1)
            .max(1)
    }

    /// `repeat` dispatches of the kernel `entry` over `n` items in one submission:
    /// binding 0 the uniform `params`, then `bindings` in order; returns
    /// the bytes of every [`Binding::State`] and [`Binding::Output`] in
    /// order, after the last dispatch.
    pub fn dispatch(
        &self,
        entry: &str,
        params: &[u8],
        bindings: &[Binding],
        n: usize,
        repeat: usize,
    ) -> Result<Vec<Vec<u8>>> {
        self.check()?;
        let pipeline = self.pipeline(entry)?;
        let device = &self.device;
        let storage = wgpu::BufferUsages::STORAGE;
        let read_back = storage | wgpu::BufferUsages::COPY_SRC;
        // Written through the queue, not mapped at creation: on a lost
        // device a mapping panics inside wgpu, a write only reports the fault.
        let init = |contents: &[u8], usage: wgpu::BufferUsages| {
            // The size `create_buffer_init` gives: the contents, padded to the copy alignment.
            let size = contents
                .len()
                .next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT as usize);
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: size as u64,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut padded = contents.to_vec();
            padded.resize(size, 0);
            self.queue.write_buffer(&buffer, 0, &padded);
            buffer
        };
        // A binding may not be empty: 16 bytes at least.
        let fresh = |size: usize, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: size.max(16) as u64,
                usage,
                mapped_at_creation: false,
            })
        };
        let uniform = init(params, wgpu::BufferUsages::UNIFORM);
        // Each binding's buffer and, where it is read back, its size.
        let buffers: Vec<(wgpu::Buffer, Option<usize>)> = bindings
            .iter()
            .map(|b| match *b {
                Binding::Input(bytes) => (init(bytes, storage), None),
                Binding::State(bytes) => (init(bytes, read_back), Some(bytes.len())),
                Binding::Output(size) => (fresh(size, read_back), Some(size)),
                Binding::Scratch(size) => (fresh(size, storage), None),
            })
            .collect();
        let entries: Vec<wgpu::BindGroupEntry> = std::iter::once(&uniform)
            .chain(buffers.iter().map(|b| &b.0))
            .enumerate()
            .map(|(k, b)| wgpu::BindGroupEntry {
                binding: k as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            // WebGPU orders the dispatches of a pass and makes each one's
            // storage writes visible to the next.
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &bind, &[]);
            for _ in 0..repeat {
                pass.dispatch_workgroups((n as u32).div_ceil(self.workgroup), 1, 1);
            }
        }
        let sources: Vec<(&wgpu::Buffer, u64)> = buffers
            .iter()
            .filter_map(|(b, size)| size.map(|s| (b, s.max(16) as u64)))
            .collect();
        let mut bytes = self.download(encoder, &sources)?;
        let sizes = buffers.iter().filter_map(|b| b.1);
        for (b, size) in bytes.iter_mut().zip(sizes) {
            b.truncate(size);
        }
        Ok(bytes)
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
        self.check()?;
        let memory = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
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
        if let Some(e) = pollster::block_on(memory.pop()) {
            return Err(Error::Gpu(format!("out of GPU memory: {e}")));
        }
        self.check()?;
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
