//! Backends: where batches of contact problems are solved. [`CpuBackend`]
//! (rayon, f64 — the reference) and [`gpu::GpuBackend`] (wgpu compute
//! shaders, f32) implement one trait, [`Backend`], and are tested against
//! each other on the same batch (`tests/gpu.rs`). A batch is one of
//! passes (vehicles through track sections: their statistics and wear
//! samples), of solved wear samples to lay onto the wheel and rail grids,
//! of FASTSIM patches with a wear law (the wear samples, 40–60 % of a
//! pass's time on the CPU) or of patches for a saturated creep law. Each
//! kernel has a CPU twin of its name: `pass::PassSetup::run` for
//! `integrate_pass`, `wear::strips::fastsim_strips`, and here
//! `distribute::distribute_wear` and `creep::creep_forces`.
//!
//! `--backend auto` takes a hardware GPU adapter when one with compute
//! exists and otherwise the CPU, saying so in one line; `--backend gpu`
//! takes any adapter (Mesa's software llvmpipe too) and is an error
//! without one.

pub mod creep;
pub mod distribute;
pub mod gpu;
pub mod records;

use crate::contact::creep::{CreepForces, CreepInput, CreepMethod};
use crate::contact::fastsim::{FastsimParameters, FastsimProblem, TractionBound};
use crate::contact::kalker::KalkerCoefficients;
use crate::error::{Error, Result};
use crate::pass::{PassParameters, PassResult, PassSetup};
use crate::wear::law::WearLaw;
use distribute::{PassWearGrids, WearBatch};
use rayon::prelude::*;
use records::{CreepParams, FastsimParams};

/// A batch of FASTSIM problems on one grid, worn by one law.
#[derive(Debug, Clone)]
pub struct FastsimBatch {
    /// The patches.
    pub problems: Vec<FastsimProblem>,
    /// Grid and traction bound of every patch.
    pub grid: FastsimParameters,
    /// The wear law of the strips' mass.
    pub law: WearLaw,
}

impl FastsimBatch {
    /// The kernel's dispatch record for `n` patches of this batch.
    pub fn params(&self, n: usize) -> FastsimParams {
        let map = match self.law {
            WearLaw::Archard(m) => m,
            _ => crate::wear::law::ArchardMap::default(),
        };
        FastsimParams {
            n_patches: n as u32,
            nx: self.grid.nx.max(1) as u32,
            ny: self.grid.ny.max(1) as u32,
            bound: match self.grid.bound {
                TractionBound::Parabolic => 0,
                TractionBound::Elliptic => 1,
            },
            law: match self.law {
                WearLaw::Usfd => 0,
                WearLaw::Brr => 1,
                WearLaw::Archard(_) => 2,
            },
            pad0: 0,
            pad1: 0,
            pad2: 0,
            hardness: map.hardness as f32,
            k_low: map.k_low as f32,
            k_mid: map.k_mid as f32,
            k_high: map.k_high as f32,
            k_seizure: map.k_seizure as f32,
            pad3: 0.0,
            pad4: 0.0,
            pad5: 0.0,
        }
    }

    /// `n` wheel–rail patches of a curving wagon, reproducible for `seed`,
    /// on a 20 × 20 grid with the BRR law: wheel loads 20–120 kN,
    /// Hertzian axis ratios a/b 0.3–3 (curvature sum 5 /m), μ 0.3–0.45,
    /// creepages ξ, η within ±5·10⁻³ and spin within ±2 /m, at 20 m/s —
    /// the benchmarks' batch.
    pub fn typical(n: usize, seed: u64) -> Result<Self> {
        use crate::contact::hertz::{Elastic, contact_modulus, hertz};
        use rand_chacha::rand_core::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut uniform = |lo: f64, hi: f64| {
            lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
        };
        let e = contact_modulus(Elastic::STEEL, Elastic::STEEL);
        let problems = (0..n)
            .map(|_| {
                let ratio = uniform(0.3f64.ln(), 3f64.ln()).exp();
                let load = uniform(20e3, 120e3);
                let h = hertz(2.5 / ratio.sqrt(), 2.5 * ratio.sqrt(), load, e)?;
                Ok(FastsimProblem {
                    input: CreepInput {
                        a: h.a,
                        b: h.b,
                        fn_: load,
                        mu: uniform(0.3, 0.45),
                        cksi: uniform(-5e-3, 5e-3),
                        ceta: uniform(-5e-3, 5e-3),
                        cphi: uniform(-2.0, 2.0),
                        g: Elastic::STEEL.shear_modulus(),
                        nu: Elastic::STEEL.poisson,
                    },
                    kalker: KalkerCoefficients::new(h.a, h.b, Elastic::STEEL.poisson),
                    speed: 20.0,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            problems,
            grid: FastsimParameters {
                nx: 20,
                ny: 20,
                bound: TractionBound::Parabolic,
            },
            law: WearLaw::Brr,
        })
    }
}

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
        let (method, polach) = match self.method {
            CreepMethod::Linear => (0, None),
            CreepMethod::ShenHedrickElkins => (1, None),
            CreepMethod::Polach(p) => (2, Some(p)),
            CreepMethod::RootLaw | CreepMethod::Fastsim(_) => (3, None),
        };
        let p = polach.unwrap_or_default();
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

/// What a backend returns for a [`FastsimBatch`].
#[derive(Debug, Clone, PartialEq)]
pub struct FastsimOutput {
    /// Per patch: creep forces on the wheel and slip share.
    pub forces: Vec<CreepForces>,
    /// Per patch: frictional power [W].
    pub power: Vec<f64>,
    /// Per patch, `grid.ny` strips from y = −b: frictional power [W].
    pub strip_power: Vec<f64>,
    /// The same strips: mass worn per metre rolled [kg/m].
    pub strip_mass: Vec<f64>,
}

/// A batch of passes: each a vehicle on a track section with the contact
/// model of its wheels (a [`PassSetup`]; several passes may share one),
/// and the pass's parameters (speed, friction, creep law, wear sampling).
pub struct PassBatch<'s, 'a> {
    /// The passes, in the order of the results.
    pub passes: Vec<(&'s PassSetup<'a>, PassParameters)>,
}

/// A place where batches are solved.
pub trait Backend: Send + Sync {
    /// The backend and, for a GPU, its adapter and graphics API.
    fn name(&self) -> String;
    /// Runs every pass of `batch`: per pass its summary statistics and its
    /// wear samples (their strips empty where the pass defers its wear).
    fn passes(&self, batch: &PassBatch) -> Result<Vec<PassResult>>;
    /// Lays every pass's wear samples of `batch` onto its wheel and rail grids.
    fn distribute(&self, batch: &WearBatch) -> Result<Vec<PassWearGrids>>;
    /// Solves every patch of `batch`.
    fn fastsim(&self, batch: &FastsimBatch) -> Result<FastsimOutput>;
    /// The creep forces of every problem of `batch`.
    fn creep(&self, batch: &CreepBatch) -> Result<Vec<CreepForces>>;
    /// Whether passes had better solve their wear samples as they run, with
    /// the same function, than gather them into a batch (the CPU: gathering
    /// made the `mountain` wear run 14 % slower).
    fn solves_inline(&self) -> bool {
        false
    }
}

/// The reference backend: every patch by `fastsim_strips` in f64, in parallel.
#[derive(Debug, Clone, Copy, Default)]
pub struct CpuBackend;

impl Backend for CpuBackend {
    fn name(&self) -> String {
        format!("cpu ({} threads)", rayon::current_num_threads())
    }

    fn passes(&self, batch: &PassBatch) -> Result<Vec<PassResult>> {
        batch
            .passes
            .par_iter()
            .map(|(setup, params)| setup.run(params))
            .collect()
    }

    fn distribute(&self, batch: &WearBatch) -> Result<Vec<PassWearGrids>> {
        Ok(batch
            .passes
            .par_iter()
            .map(|(samples, dx)| distribute::distribute_wear(batch.surfaces, samples, *dx))
            .collect())
    }

    fn fastsim(&self, batch: &FastsimBatch) -> Result<FastsimOutput> {
        let ny = batch.grid.ny.max(1);
        let n = batch.problems.len();
        let (mut strip_power, mut strip_mass) = (vec![0.0; n * ny], vec![0.0; n * ny]);
        let (forces, power) = batch
            .problems
            .par_iter()
            .zip(strip_power.par_chunks_mut(ny))
            .zip(strip_mass.par_chunks_mut(ny))
            .map(|((p, sp), sm)| {
                crate::wear::strips::fastsim_strips(
                    &p.input,
                    &p.kalker,
                    &batch.grid,
                    &batch.law,
                    p.speed,
                    sp,
                    sm,
                )
            })
            .unzip();
        Ok(FastsimOutput {
            forces,
            power,
            strip_power,
            strip_mass,
        })
    }

    fn creep(&self, batch: &CreepBatch) -> Result<Vec<CreepForces>> {
        Ok(batch
            .problems
            .par_iter()
            .map(|(i, k)| creep::creep_forces(i, k, &batch.method))
            .collect())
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
    let mut results: Vec<&mut PassResult> = results.into_iter().collect();
    let plans: Vec<_> = results.iter().map(|r| r.strip_plan(reuse)).collect();
    let problems: Vec<FastsimProblem> = results
        .iter()
        .zip(&plans)
        .flat_map(|(r, plan)| {
            plan.iter()
                .zip(&r.wear_samples)
                .filter(|(p, _)| p.is_none())
                .map(|(_, s)| s.problem)
        })
        .collect();
    let batch = FastsimBatch {
        problems,
        grid,
        law,
    };
    let out = backend.fastsim(&batch)?;
    let ny = grid.ny.max(1);
    let mut first = 0;
    for (r, plan) in results.iter_mut().zip(&plans) {
        let n = plan.iter().filter(|p| p.is_none()).count();
        let rows = first * ny..(first + n) * ny;
        r.apply_strips(
            plan,
            ny,
            &out.strip_power[rows.clone()],
            &out.strip_mass[rows],
        );
        first += n;
    }
    Ok(())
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

/// The backend for `choice`. `auto` takes a hardware adapter only (a
/// software one is slower than the CPU backend for whole runs) and falls
/// back to the CPU with a one-line message on standard error.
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
            Some(g) => Ok(std::sync::Arc::new(g)),
            None => {
                eprintln!("no hardware GPU adapter: running on the CPU");
                Ok(std::sync::Arc::new(CpuBackend))
            }
        },
    }
}
