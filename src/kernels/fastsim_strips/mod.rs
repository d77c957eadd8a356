//! The `fastsim_strips` kernel (`shaders/fastsim_strips.wgsl`): FASTSIM on
//! a batch of patches, one invocation per patch, with per strip the
//! frictional power and the mass worn by a wear law. CPU twin:
//! [`cpu::fastsim_strips`] (each patch by [`crate::wear::strips::strip_wear`]).

pub mod cpu;
pub mod gpu;
pub mod records;

use crate::contact::fastsim::{FastsimParameters, FastsimProblem};
use crate::contact::kalker::KalkerCoefficients;
use crate::contact::{CreepForces, CreepInput};
use crate::error::Result;
use crate::pass::PassResult;
use crate::wear::law::WearLaw;
use records::FastsimParams;

/// The kernel's name (its entry point).
pub const NAME: &str = "fastsim_strips";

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
            bound: crate::kernels::code::bound(self.grid.bound),
            law: crate::kernels::code::law(&self.law),
            flexibility: crate::kernels::code::flexibility(self.grid.flexibility),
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
                ..FastsimParameters::default()
            },
            law: WearLaw::Brr,
        })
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

/// Solves the deferred wear samples of `results` (those with empty
/// strips, see [`crate::pass::PassParameters::defer_wear`]) by `solve` in
/// one batch, with FASTSIM grid `grid` and wear law `law`, and fills their
/// strips (scaled by each sample's weight); samples within `reuse` of an
/// earlier one of their patch take its strips (see [`crate::pass::StripReuse`]).
pub fn solve_wear_samples<'r>(
    results: impl IntoIterator<Item = &'r mut PassResult>,
    grid: FastsimParameters,
    law: WearLaw,
    reuse: Option<f64>,
    solve: impl FnOnce(&FastsimBatch) -> Result<FastsimOutput>,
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
    let out = solve(&batch)?;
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
