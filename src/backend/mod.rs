//! Backends: where batches of contact problems are solved. [`CpuBackend`]
//! (rayon, f64 — the reference) and [`gpu::GpuBackend`] (wgpu compute
//! shaders, f32) implement one trait, [`Backend`], and are tested against
//! each other on the same batch (`tests/gpu.rs`). A batch is one of
//! passes (vehicles through track sections: their statistics and wear
//! samples), of solved wear samples to lay onto the wheel and rail grids,
//! of FASTSIM patches with a wear law (the wear samples, 40–60 % of a
//! pass's time on the CPU) or of patches for a saturated creep law. Each
//! is a kernel of [`crate::kernels`]: the CPU backend runs their CPU twins,
//! the GPU backend their host sides on one [`crate::kernels::context`] context.
//!
//! `--backend auto` takes a hardware GPU adapter when one with compute
//! exists and otherwise the CPU, saying so in one line; `--backend gpu`
//! takes any adapter (Mesa's software llvmpipe too) and is an error
//! without one.

pub mod gpu;

use crate::contact::CreepForces;
use crate::contact::fastsim::FastsimParameters;
use crate::error::{Error, Result};
pub use crate::kernels::creep_forces::CreepBatch;
pub use crate::kernels::distribute_wear::{PassWearGrids, WearBatch, WearSurfaces};
pub use crate::kernels::fastsim_strips::{FastsimBatch, FastsimOutput};
pub use crate::kernels::integrate_pass::PassBatch;
use crate::kernels::{creep_forces, distribute_wear, fastsim_strips, integrate_pass};
use crate::pass::PassResult;
use crate::wear::law::WearLaw;

/// A place where batches are solved: one method per kernel of
/// [`crate::kernels`], named after it.
pub trait Backend: Send + Sync {
    /// The backend and, for a GPU, its adapter and graphics API.
    fn name(&self) -> String;
    /// The `integrate_pass` kernel: runs every pass of `batch`, per pass its
    /// summary statistics and its wear samples (their strips empty where
    /// the pass defers its wear).
    fn integrate_pass(&self, batch: &PassBatch) -> Result<Vec<PassResult>>;
    /// The `distribute_wear` kernel: lays every pass's wear samples of
    /// `batch` onto its wheel and rail grids.
    fn distribute_wear(&self, batch: &WearBatch) -> Result<Vec<PassWearGrids>>;
    /// The `fastsim_strips` kernel: solves every patch of `batch`.
    fn fastsim_strips(&self, batch: &FastsimBatch) -> Result<FastsimOutput>;
    /// The `creep_forces` kernel: the creep forces of every problem of `batch`.
    fn creep_forces(&self, batch: &CreepBatch) -> Result<Vec<CreepForces>>;
    /// Whether passes had better solve their wear samples as they run, with
    /// the same function, than gather them into a batch (the CPU: gathering
    /// made the `mountain` wear run 14 % slower).
    fn solves_inline(&self) -> bool {
        false
    }
}

/// The reference backend: every kernel's CPU twin, in f64, in parallel (rayon).
#[derive(Debug, Clone, Copy, Default)]
pub struct CpuBackend;

impl Backend for CpuBackend {
    fn name(&self) -> String {
        format!("cpu ({} threads)", rayon::current_num_threads())
    }

    fn integrate_pass(&self, batch: &PassBatch) -> Result<Vec<PassResult>> {
        integrate_pass::cpu::integrate_pass(batch)
    }

    fn distribute_wear(&self, batch: &WearBatch) -> Result<Vec<PassWearGrids>> {
        Ok(distribute_wear::cpu::distribute_wear(batch))
    }

    fn fastsim_strips(&self, batch: &FastsimBatch) -> Result<FastsimOutput> {
        Ok(fastsim_strips::cpu::fastsim_strips(batch))
    }

    fn creep_forces(&self, batch: &CreepBatch) -> Result<Vec<CreepForces>> {
        Ok(creep_forces::cpu::creep_forces(batch))
    }

    fn solves_inline(&self) -> bool {
        true
    }
}

/// Solves the deferred wear samples of `results` (those with empty
/// strips, see [`crate::pass::PassParameters::defer_wear`]) on `backend` in
/// one batch, with FASTSIM grid `grid` and wear law `law`, and fills their
/// strips (scaled by each sample's weight); samples within `reuse` of an
/// earlier one of their patch take its strips (see [`crate::pass::StripReuse`]).
pub fn solve_wear_samples<'r>(
    backend: &dyn Backend,
    results: impl IntoIterator<Item = &'r mut PassResult>,
    grid: FastsimParameters,
    law: WearLaw,
    reuse: Option<f64>,
) -> Result<()> {
    fastsim_strips::solve_wear_samples(results, grid, law, reuse, |b| backend.fastsim_strips(b))
}

/// Which backend a command uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    /// A hardware GPU adapter when one exists, else the CPU.
    Auto,
    /// The CPU (rayon, f64).
    Cpu,
    /// A GPU adapter, software ones (llvmpipe) included; an error without one.
    Gpu,
}

/// `--backend auto` on a GPU: the GPU, and from its first error (the
/// device lost, out of memory) the CPU — for the batch that failed, run
/// again whole, and for every later one — with the error logged once on
/// standard error. An answer is never taken from a failed batch.
pub struct FallbackBackend {
    primary: std::sync::Arc<dyn Backend>,
    failure: std::sync::Mutex<Option<String>>,
}

impl FallbackBackend {
    /// `primary` (a GPU backend) with the CPU behind it.
    pub fn new(primary: std::sync::Arc<dyn Backend>) -> Self {
        Self {
            primary,
            failure: std::sync::Mutex::new(None),
        }
    }

    /// Why it fell back to the CPU, if it did.
    pub fn failure(&self) -> Option<String> {
        self.failure.lock().ok().and_then(|f| f.clone())
    }

    /// `run` on the primary backend while it works, else (and after its
    /// first GPU error) `fallback` on the CPU.
    fn either<T>(
        &self,
        run: impl FnOnce(&dyn Backend) -> Result<T>,
        fallback: impl FnOnce(&CpuBackend) -> Result<T>,
    ) -> Result<T> {
        if self.failure().is_none() {
            match run(self.primary.as_ref()) {
                Err(Error::Gpu(e)) => {
                    eprintln!(
                        "warning: {} failed ({e}); this batch and the rest run on the CPU",
                        self.primary.name()
                    );
                    if let Ok(mut f) = self.failure.lock() {
                        *f = Some(e);
                    }
                }
                other => return other,
            }
        }
        fallback(&CpuBackend)
    }
}

impl Backend for FallbackBackend {
    fn name(&self) -> String {
        match self.failure() {
            Some(_) => format!("{} after {} failed", CpuBackend.name(), self.primary.name()),
            None => self.primary.name(),
        }
    }

    fn integrate_pass(&self, batch: &PassBatch) -> Result<Vec<PassResult>> {
        self.either(|b| b.integrate_pass(batch), |c| c.integrate_pass(batch))
    }

    fn distribute_wear(&self, batch: &WearBatch) -> Result<Vec<PassWearGrids>> {
        self.either(|b| b.distribute_wear(batch), |c| c.distribute_wear(batch))
    }

    fn fastsim_strips(&self, batch: &FastsimBatch) -> Result<FastsimOutput> {
        self.either(|b| b.fastsim_strips(batch), |c| c.fastsim_strips(batch))
    }

    fn creep_forces(&self, batch: &CreepBatch) -> Result<Vec<CreepForces>> {
        self.either(|b| b.creep_forces(batch), |c| c.creep_forces(batch))
    }

    fn solves_inline(&self) -> bool {
        match self.failure() {
            Some(_) => CpuBackend.solves_inline(),
            None => self.primary.solves_inline(),
        }
    }
}

/// The backend for `choice`. `auto` takes a hardware adapter only (a
/// software one is slower than the CPU backend for whole runs), behind a
/// [`FallbackBackend`], and falls back to the CPU with a one-line message
/// on standard error where there is none.
pub fn select(choice: BackendChoice) -> Result<std::sync::Arc<dyn Backend>> {
    match choice {
        BackendChoice::Cpu => Ok(std::sync::Arc::new(CpuBackend)),
        BackendChoice::Gpu => Ok(std::sync::Arc::new(gpu::GpuBackend::new()?.ok_or_else(
            || {
                Error::Gpu(
                    "no GPU adapter with compute found (Mesa's software one: apt-get install mesa-vulkan-drivers libvulkan1)"
                        .into(),
                )
            },
        )?)),
        BackendChoice::Auto => match gpu::GpuBackend::with_software(false)? {
            Some(g) => Ok(std::sync::Arc::new(FallbackBackend::new(std::sync::Arc::new(g)))),
            None => {
                eprintln!("no hardware GPU adapter: running on the CPU");
                Ok(std::sync::Arc::new(CpuBackend))
            }
        },
    }
}
