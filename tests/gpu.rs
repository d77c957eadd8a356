//! The GPU backend: every shader parses and validates (naga, no adapter
//! needed); every Pod record has the size and field offsets of its WGSL
//! struct; the FASTSIM kernel agrees with the CPU backend on a sweep of
//! Hertzian patches and gives bit-identical results twice. The tests that
//! need an adapter say so and pass where none exists, unless
//! `RAILWEAR_REQUIRE_GPU` is set (CI sets it and installs Mesa's software
//! Vulkan driver, llvmpipe, so they run there).

use railwear::backend::gpu::GpuBackend;
use railwear::backend::records::{
    CREEP_RECORDS_WGSL, CREEP_WGSL, CreepOutput, CreepParams, FASTSIM_RECORDS_WGSL, FASTSIM_WGSL,
    FastsimParams, FastsimTotals, PATCH_WGSL, Patch,
};
use railwear::backend::{
    Backend, CpuBackend, CreepBatch, FastsimBatch, FastsimOutput, FastsimProblem,
};
use railwear::contact::creep::{CreepInput, CreepMethod, PolachParameters};
use railwear::contact::fastsim::{FastsimParameters, TractionBound};
use railwear::contact::hertz::{Elastic, contact_modulus, hertz};
use railwear::contact::kalker::KalkerCoefficients;
use railwear::wear::law::{ArchardMap, WearLaw};
use std::mem::offset_of;

/// Each kernel with the shared records it is compiled with.
fn shaders() -> Vec<(&'static str, String)> {
    vec![
        (
            "fastsim.wgsl",
            format!("{PATCH_WGSL}\n{FASTSIM_RECORDS_WGSL}\n{FASTSIM_WGSL}"),
        ),
        (
            "creep_forces.wgsl",
            format!("{PATCH_WGSL}\n{CREEP_RECORDS_WGSL}\n{CREEP_WGSL}"),
        ),
    ]
}

fn module(name: &str, source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)))
}

/// Every `.wgsl` under `shaders/` is covered by `shaders()`, and each parses and validates.
#[test]
fn shaders_parse_and_validate() {
    // The checkout it was built in, or the current directory (a test
    // binary brought to another machine, run from the repository root).
    let dir = [env!("CARGO_MANIFEST_DIR"), "."]
        .map(|d| std::path::Path::new(d).join("shaders"))
        .into_iter()
        .find(|p| p.is_dir())
        .expect("the shaders/ folder");
    let kernels: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    let known: Vec<&str> = shaders().iter().map(|s| s.0).collect();
    for k in &kernels {
        assert!(
            known.contains(&k.as_str()),
            "shaders/{k} is not in the tests' list"
        );
    }
    for (name, source) in shaders() {
        let m = module(name, &source);
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&m)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
    }
}

/// (name, offset) of each field of a Rust record.
macro_rules! fields {
    ($t:ty; $($f:ident),* $(,)?) => {
        (std::mem::size_of::<$t>(), vec![$((stringify!($f), offset_of!($t, $f))),*])
    };
}

/// Size and every field offset of each Pod record match its WGSL struct
/// (naga's layout), and both sides have the same fields.
#[test]
fn records_match_their_wgsl_structs() {
    let kernels = shaders();
    let fastsim = module("fastsim.wgsl", &kernels[0].1);
    let creep = module("creep_forces.wgsl", &kernels[1].1);
    let records = [
        (
            &fastsim,
            "Patch",
            fields!(Patch; a, b, fn_, mu, cksi, ceta, cphi, g, c11, c22, c23, c33, speed, pad0, pad1, pad2),
        ),
        (
            &fastsim,
            "FastsimTotals",
            fields!(FastsimTotals; fx, fy, mz, power, slip_fraction, pad0, pad1, pad2),
        ),
        (
            &fastsim,
            "FastsimParams",
            fields!(FastsimParams; n_patches, nx, ny, bound, law, pad0, pad1, pad2, hardness, k_low, k_mid, k_high, k_seizure, pad3, pad4, pad5),
        ),
        (
            &creep,
            "Patch",
            fields!(Patch; a, b, fn_, mu, cksi, ceta, cphi, g, c11, c22, c23, c33, speed, pad0, pad1, pad2),
        ),
        (
            &creep,
            "CreepOutput",
            fields!(CreepOutput; fx, fy, mz, slip_fraction),
        ),
        (
            &creep,
            "CreepParams",
            fields!(CreepParams; n_patches, method, ka, ks),
        ),
    ];
    for (m, name, (size, rust)) in records {
        let ty = m
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no WGSL struct {name}"))
            .1;
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("{name} is not a struct");
        };
        assert_eq!(*span as usize, size, "{name}: size");
        let wgsl: Vec<(&str, usize)> = members
            .iter()
            .map(|f| (f.name.as_deref().unwrap_or(""), f.offset as usize))
            .collect();
        assert_eq!(wgsl, rust, "{name}: fields and offsets");
    }
}

/// A sweep of Hertzian patches: axis ratios 0.2–5, from the linear regime
/// to full slip, with and without spin, a loaded and a light wheel.
fn sweep() -> Vec<FastsimProblem> {
    let e = contact_modulus(Elastic::STEEL, Elastic::STEEL);
    let mut out = Vec::new();
    for ratio in [0.2f64, 0.5, 1.0, 2.0, 5.0] {
        for load in [20e3, 100e3] {
            // Curvature sum 5 /m, split to give roughly that axis ratio.
            let h = hertz(2.5 / ratio.sqrt(), 2.5 * ratio.sqrt(), load, e).unwrap();
            for (cksi, ceta, cphi) in [
                (1e-5, 0.0, 0.0),
                (0.0, 1e-4, 0.0),
                (1e-3, -2e-3, 0.0),
                (0.0, 0.0, 0.5),
                (-4e-3, 3e-3, 1.5),
                (0.02, 0.01, -3.0),
            ] {
                out.push(FastsimProblem {
                    input: CreepInput {
                        a: h.a,
                        b: h.b,
                        fn_: load,
                        mu: 0.4,
                        cksi,
                        ceta,
                        cphi,
                        g: Elastic::STEEL.shear_modulus(),
                        nu: Elastic::STEEL.poisson,
                    },
                    kalker: KalkerCoefficients::new(h.a, h.b, Elastic::STEEL.poisson),
                    speed: 20.0,
                });
            }
        }
    }
    out
}

/// The GPU backend, or `None` (the test then passes with a printed
/// reason) where no adapter exists and `RAILWEAR_REQUIRE_GPU` is not set
/// (`.ci/run` sets it, so CI cannot skip them).
fn gpu() -> Option<GpuBackend> {
    let g = GpuBackend::new().expect("the GPU backend starts or finds no adapter");
    if g.is_none() {
        assert!(
            std::env::var_os("RAILWEAR_REQUIRE_GPU").is_none(),
            "RAILWEAR_REQUIRE_GPU is set but no GPU adapter was found"
        );
        eprintln!(
            "skipped: no GPU adapter (apt-get install mesa-vulkan-drivers libvulkan1 gives llvmpipe)"
        );
    }
    g
}

/// FASTSIM on the GPU (f32) against the CPU backend (f64) on the sweep,
/// both bounds and the three wear laws: forces within 1e-4 of the patch's
/// force magnitude |F| (the moment within 1e-4 of |F|·√(ab)), the power
/// within 1e-4 of itself, the slip share within 1e-4, each strip's power
/// and worn mass within 1e-3 of the patch's peak strip. f32 resolves
/// 6e-8; the 20 traction steps of a strip keep the error near 1e-6.
#[test]
fn fastsim_kernel_matches_the_cpu() {
    let Some(gpu) = gpu() else { return };
    let laws = [
        WearLaw::Usfd,
        WearLaw::Brr,
        WearLaw::Archard(ArchardMap::default()),
    ];
    for (bound, law) in [TractionBound::Parabolic, TractionBound::Elliptic]
        .into_iter()
        .flat_map(|b| laws.map(|l| (b, l)))
    {
        let batch = FastsimBatch {
            problems: sweep(),
            grid: FastsimParameters {
                nx: 20,
                ny: 20,
                bound,
            },
            law,
        };
        let (c, g) = (
            CpuBackend.fastsim(&batch).unwrap(),
            gpu.fastsim(&batch).unwrap(),
        );
        assert_eq!(g.forces.len(), batch.problems.len());
        for (k, p) in batch.problems.iter().enumerate() {
            let (fc, fg) = (&c.forces[k], &g.forces[k]);
            let force = fc.fx.hypot(fc.fy).max(1e-3);
            let arm = (p.input.a * p.input.b).sqrt();
            let close = |x: f64, y: f64, scale: f64| (x - y).abs() <= 1e-4 * scale;
            assert!(
                close(fc.fx, fg.fx, force)
                    && close(fc.fy, fg.fy, force)
                    && close(fc.mz, fg.mz, force * arm)
                    && close(c.power[k], g.power[k], c.power[k].abs().max(1e-6))
                    && (fc.slip_fraction - fg.slip_fraction).abs() < 1e-4,
                "{bound:?} {law:?} patch {k}: cpu {fc:?} {} gpu {fg:?} {}",
                c.power[k],
                g.power[k]
            );
            for (what, cs, gs) in [
                ("power", &c.strip_power, &g.strip_power),
                ("mass", &c.strip_mass, &g.strip_mass),
            ] {
                let (sc, sg) = (&cs[k * 20..(k + 1) * 20], &gs[k * 20..(k + 1) * 20]);
                let peak = sc.iter().cloned().fold(0.0, f64::max);
                for (j, (x, y)) in sc.iter().zip(sg).enumerate() {
                    assert!(
                        (x - y).abs() <= 1e-3 * peak.max(1e-300),
                        "{bound:?} {law:?} patch {k} strip {j} {what}: {x:e} vs {y:e}"
                    );
                }
            }
        }
    }
}

/// Two GPU runs of the same batch are bit-identical.
#[test]
fn fastsim_kernel_is_deterministic() {
    let Some(gpu) = gpu() else { return };
    let batch = FastsimBatch {
        problems: sweep(),
        grid: FastsimParameters::default(),
        law: WearLaw::Usfd,
    };
    let (one, two) = (gpu.fastsim(&batch).unwrap(), gpu.fastsim(&batch).unwrap());
    let bits = |o: &FastsimOutput| -> Vec<u64> {
        o.forces
            .iter()
            .flat_map(|f| [f.fx, f.fy, f.mz, f.slip_fraction])
            .chain(o.power.iter().copied())
            .chain(o.strip_power.iter().copied())
            .chain(o.strip_mass.iter().copied())
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&one), bits(&two));
}

/// The wear loop with its wear samples on the GPU reaches a flange limit
/// (Sd 0.3 mm below the new wheel's) on the `mountain` route within 1 %
/// of the distance the CPU backend gives.
#[test]
fn wear_loop_on_the_gpu_matches_the_cpu() {
    use railwear::contact::geometry::Track;
    use railwear::profile::rail::RailHead;
    use railwear::vehicle::Vehicle;
    use railwear::wear::limits::Limits;
    use railwear::wear::route::Route;
    use railwear::wear::wear_loop::{LoopParameters, WearLoop};
    use std::sync::Arc;
    let Some(gpu) = gpu() else { return };
    let route = Route::load("mountain").unwrap();
    let vehicle = Vehicle::built_in("two-axle-wagon").unwrap();
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
    let distance = |backend: Arc<dyn Backend>| {
        let params = LoopParameters {
            limits: Limits {
                sd_min: vec![(0.0, 0.0322)],
                ..Limits::default()
            },
            ..LoopParameters::default()
        };
        WearLoop::new(&vehicle, &route, track.clone(), params)
            .unwrap()
            .with_backend(backend)
            .run(|_, _| Ok(()))
            .unwrap()
            .forecast
            .expect("the limit is reached")
            .distance
    };
    let (cpu, gpu) = (distance(Arc::new(CpuBackend)), distance(Arc::new(gpu)));
    assert!(
        (gpu / cpu - 1.0).abs() < 0.01,
        "gpu {gpu:.0} m vs cpu {cpu:.0} m"
    );
}

/// The creep-force kernel (f32) against the CPU backend (f64) on the sweep
/// for Kalker's linear theory, Shen–Hedrick–Elkins, Polach (kA 1 and 0.4,
/// kS 1 and 0.6) and the root law: forces within 1e-4 of the patch's |F|,
/// the moment within 1e-4 of |F|·√(ab), the slip share within 1e-4.
#[test]
fn creep_kernel_matches_the_cpu() {
    let Some(gpu) = gpu() else { return };
    let problems: Vec<_> = sweep().into_iter().map(|p| (p.input, p.kalker)).collect();
    for method in [
        CreepMethod::Linear,
        CreepMethod::ShenHedrickElkins,
        CreepMethod::Polach(PolachParameters::default()),
        CreepMethod::Polach(PolachParameters { ka: 0.4, ks: 0.6 }),
        CreepMethod::RootLaw,
    ] {
        let batch = CreepBatch {
            problems: problems.clone(),
            method,
        };
        let (c, g) = (
            CpuBackend.creep(&batch).unwrap(),
            gpu.creep(&batch).unwrap(),
        );
        assert_eq!(c.len(), g.len());
        for (k, ((fc, fg), (input, _))) in c.iter().zip(&g).zip(&problems).enumerate() {
            let force = fc.fx.hypot(fc.fy).max(1e-3);
            let arm = (input.a * input.b).sqrt();
            let close = |x: f64, y: f64, scale: f64| (x - y).abs() <= 1e-4 * scale;
            assert!(
                close(fc.fx, fg.fx, force)
                    && close(fc.fy, fg.fy, force)
                    && close(fc.mz, fg.mz, force * arm)
                    && (fc.slip_fraction - fg.slip_fraction).abs() < 1e-4,
                "{method:?} patch {k}: cpu {fc:?} gpu {fg:?}"
            );
        }
    }
}
