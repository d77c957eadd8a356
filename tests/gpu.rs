//! The GPU backend: every shader parses and validates (naga, no adapter
//! needed); every Pod record has the size and field offsets of its WGSL
//! struct; the pass, FASTSIM and creep-force kernels agree with the CPU
//! backend (passes, a sweep of Hertzian patches) and give bit-identical
//! results twice; the wear loop on either reaches the same limit. The tests that
//! need an adapter say so and pass where none exists, unless
//! `RAILWEAR_REQUIRE_GPU` is set (CI sets it and installs Mesa's software
//! Vulkan driver, llvmpipe, so they run there).

use railwear::backend::gpu::GpuBackend;
use railwear::backend::{Backend, CpuBackend, CreepBatch, FastsimBatch, FastsimOutput};
use railwear::contact::CreepInput;
use railwear::contact::creep::{CreepMethod, PolachParameters};
use railwear::contact::fastsim::{FastsimParameters, FastsimProblem, Flexibility, TractionBound};
use railwear::contact::hertz::{Elastic, contact_modulus, hertz};
use railwear::contact::kalker::KalkerCoefficients;
use railwear::kernels::{KERNELS, prelude};
use railwear::wear::law::{ArchardMap, WearLaw};

mod fleet_data;

fn module(name: &str, source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)))
}

/// Every `.wgsl` under `shaders/` is a kernel of the registry (`KERNELS`,
/// by its name), and each kernel's whole source parses and validates.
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
    for k in &kernels {
        assert!(
            KERNELS.iter().any(|r| format!("{}.wgsl", r.name) == *k),
            "shaders/{k} is not a kernel of the registry"
        );
    }
    for k in &KERNELS {
        let (name, source) = (k.name, k.wgsl());
        let m = module(name, &source);
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&m)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
    }
}

/// Each Pod record, as the Rust compiler lays it out, has the size, field
/// names and offsets of its WGSL struct in the generated prelude as naga
/// lays it out (the struct is generated from the same declaration, so this
/// checks WGSL's alignment rules against `#[repr(C)]`'s).
#[test]
fn records_match_their_wgsl_structs() {
    let source = prelude();
    let m = module("prelude", &source);
    let records = railwear::kernels::records();
    assert!(!records.is_empty());
    for r in records {
        let ty = m
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(r.name))
            .unwrap_or_else(|| panic!("no WGSL struct {}", r.name))
            .1;
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("{} is not a struct", r.name);
        };
        assert_eq!(*span as usize, r.size, "{}: size", r.name);
        let wgsl: Vec<(&str, usize)> = members
            .iter()
            .map(|f| (f.name.as_deref().unwrap_or(""), f.offset as usize))
            .collect();
        let rust: Vec<(&str, usize)> = r.fields.iter().map(|f| (f.name, f.offset)).collect();
        assert_eq!(wgsl, rust, "{}: fields and offsets", r.name);
    }
}

/// Each registry row names the kernel's three places: `shaders/NAME.wgsl`
/// with its entry point `NAME`, and its CPU twin, the function `NAME` of
/// `src/kernels/NAME/cpu.rs`.
#[test]
fn registry_rows_name_their_twins() {
    let root = [env!("CARGO_MANIFEST_DIR"), "."]
        .map(std::path::PathBuf::from)
        .into_iter()
        .find(|p| p.join("src/kernels").is_dir())
        .expect("the source tree");
    for k in &KERNELS {
        assert_eq!(
            k.cpu_twin,
            format!("railwear::kernels::{0}::cpu::{0}", k.name),
            "{}: its CPU twin",
            k.name
        );
        let cpu = std::fs::read_to_string(root.join(format!("src/kernels/{}/cpu.rs", k.name)))
            .unwrap_or_else(|e| panic!("{}: src/kernels/{0}/cpu.rs: {e}", k.name));
        assert!(
            cpu.contains(&format!("pub fn {}(", k.name)),
            "src/kernels/{0}/cpu.rs has no `pub fn {0}`",
            k.name
        );
        let wgsl = k.parts.last().expect("its own file");
        assert!(
            wgsl.contains(&format!(
                "@compute @workgroup_size(WORKGROUP_SIZE)\nfn {}(",
                k.name
            )),
            "shaders/{0}.wgsl has no entry point `{0}`",
            k.name
        );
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
    let flexibilities = [
        Flexibility::Separate,
        Flexibility::Kalker,
        Flexibility::Weighted,
    ];
    for (bound, law, flexibility) in [TractionBound::Parabolic, TractionBound::Elliptic]
        .into_iter()
        .flat_map(|b| laws.map(|l| (b, l)))
        .flat_map(|(b, l)| flexibilities.map(|f| (b, l, f)))
    {
        let batch = FastsimBatch {
            problems: sweep(),
            grid: FastsimParameters {
                nx: 20,
                ny: 20,
                bound,
                flexibility,
            },
            law,
        };
        let (c, g) = (
            CpuBackend.fastsim_strips(&batch).unwrap(),
            gpu.fastsim_strips(&batch).unwrap(),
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
                "{bound:?} {law:?} {flexibility:?} patch {k}: cpu {fc:?} {} gpu {fg:?} {}",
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
                        "{bound:?} {law:?} {flexibility:?} patch {k} strip {j} {what}: {x:e} vs {y:e}"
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
    let (one, two) = (
        gpu.fastsim_strips(&batch).unwrap(),
        gpu.fastsim_strips(&batch).unwrap(),
    );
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

/// The wear loop with its passes and wear samples on the GPU reaches a flange limit
/// (Sd 0.3 mm below the new wheel's) on the `mountain` route inside the
/// CPU's own spread: the range of the CPU at wear steps 0.1 % and 0.2 %
/// shorter and longer, widened by 2 % of its median (f32 inputs move a
/// trajectory as a slightly other step does). With the wear on Hertz's
/// ellipses the GPU was 1.3 % off (1 660 against 1 681 km) and a 0.1 %
/// step moved the CPU by 0.1 %; on the default non-Hertzian patches the
/// CPU's limit spans 1 474–1 677 km over those steps (the samples' share
/// on the patch follows the worn shape), and the GPU's lay at 1 568.
#[test]
fn wear_loop_on_the_gpu_matches_the_cpu() {
    use railwear::contact::geometry::Track;
    use railwear::fleet::limits::Limits;
    use railwear::fleet::route::Route;
    use railwear::fleet::wear_loop::{LoopParameters, WearLoop};
    use railwear::profile::rail::RailHead;
    use railwear::vehicle::Vehicle;
    use std::sync::Arc;
    let Some(gpu) = gpu() else { return };
    let route = Route::load("mountain").unwrap();
    let vehicle = Vehicle::built_in("two-axle-wagon").unwrap();
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
    let distance = |backend: Arc<dyn Backend>, step: f64| {
        let defaults = LoopParameters::default();
        let params = LoopParameters {
            limits: Limits {
                sd_min: vec![(0.0, 0.0322)],
                ..Limits::default()
            },
            max_step_depth: defaults.max_step_depth * step,
            ..defaults
        };
        WearLoop::new(&vehicle, &route, track.clone(), params)
            .unwrap()
            .run(backend.as_ref(), |_, _| Ok(()))
            .unwrap()
            .forecast
            .expect("the limit is reached")
            .distance
    };
    let on_gpu = distance(Arc::new(gpu), 1.0);
    let mut cpu: Vec<f64> = [0.998, 0.999, 1.0, 1.001, 1.002]
        .into_iter()
        .map(|step| distance(Arc::new(CpuBackend), step))
        .collect();
    cpu.sort_by(f64::total_cmp);
    let margin = 0.02 * cpu[2];
    println!("gpu {on_gpu:.0} m; cpu {cpu:.0?} m");
    assert!(
        cpu[0] - margin <= on_gpu && on_gpu <= cpu[4] + margin,
        "gpu {on_gpu:.0} m vs cpu {cpu:.0?} m"
    );
}

/// The rails' loop on the GPU: the mountain route's rails under the
/// two-axle wagon on new wheels, two steps of 0.5 mm on each backend. Each
/// section's first-step side and top wear per MGT of each rail within 2 %
/// of that section's largest rate on the CPU (the passes' and wear
/// kernels' f32 against f64, no feedback yet), and after the second step
/// (on the rails the first step wore) the traffic within 2 % and each
/// rail's side wear and head loss within 2 % of the section's largest gauge.
#[test]
fn rails_on_the_gpu_match_the_cpu() {
    use railwear::contact::geometry::Track;
    use railwear::fleet::rail_loop::{RailLoop, RailParameters, RailTraffic, run_rails};
    use railwear::fleet::route::Route;
    use railwear::fleet::wear_loop::{LoopParameters, WearLoop};
    use railwear::profile::rail::RailHead;
    use railwear::vehicle::Vehicle;
    let Some(gpu) = gpu() else { return };
    let route = Route::load("mountain").unwrap();
    let vehicle = Vehicle::built_in("two-axle-wagon").unwrap();
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
    let wl = WearLoop::new(&vehicle, &route, track, LoopParameters::default()).unwrap();
    let traffic = [RailTraffic::on_new_wheels(&wl)];
    let params = RailParameters {
        max_step_depth: 0.5e-3,
        max_steps: 2,
        ..RailParameters::default()
    };
    let loops: Vec<RailLoop> = (0..route.sections.len())
        .map(|s| RailLoop::new(s, &traffic, params.clone()).unwrap())
        .collect();
    let cpu = run_rails(&loops, &CpuBackend, |_, _, _| Ok(())).unwrap();
    let on_gpu = run_rails(&loops, &gpu, |_, _, _| Ok(())).unwrap();
    for (c, g) in cpu.iter().zip(&on_gpu) {
        let (rc, rg) = (
            c.steps[1].rate.as_ref().unwrap(),
            g.steps[1].rate.as_ref().unwrap(),
        );
        let largest = rc
            .side_wear_per_mgt
            .iter()
            .chain(&rc.top_wear_per_mgt)
            .fold(0.0f64, |m, &v| m.max(v));
        for s in 0..2 {
            for (a, b, what) in [
                (rc.side_wear_per_mgt[s], rg.side_wear_per_mgt[s], "side"),
                (rc.top_wear_per_mgt[s], rg.top_wear_per_mgt[s], "top"),
            ] {
                println!("{} rail {s} {what}: cpu {a:.4e} gpu {b:.4e} m/MGT", c.name);
                assert!(
                    (a - b).abs() <= 0.02 * largest,
                    "{} rail {s} {what} wear: gpu {b:e} against cpu {a:e} m/MGT",
                    c.name
                );
            }
        }
        let (sc, sg) = (&c.steps[2], &g.steps[2]);
        println!(
            "{} after two steps: cpu {:.3} MGT, gpu {:.3} MGT",
            c.name, sc.mgt, sg.mgt
        );
        assert!(
            (sc.mgt / sg.mgt - 1.0).abs() < 0.02,
            "{}: the traffic",
            c.name
        );
        let gauge = sc
            .side_wear
            .iter()
            .chain(&sc.head_loss)
            .fold(0.0f64, |m, &v| m.max(v));
        for s in 0..2 {
            assert!(
                (sc.side_wear[s] - sg.side_wear[s]).abs() <= 0.02 * gauge
                    && (sc.head_loss[s] - sg.head_loss[s]).abs() <= 0.02 * gauge,
                "{} rail {s}: side wear {:e} / {:e}, head loss {:e} / {:e} m (cpu / gpu)",
                c.name,
                sc.side_wear[s],
                sg.side_wear[s],
                sc.head_loss[s],
                sg.head_loss[s]
            );
        }
    }
}

/// The fleet forecast of the small test fleet (three routes, one batch per
/// wear step) with the GPU backend: the same trajectories, and each one's
/// first limit within 2 % of the CPU's distance (the loop's f32 spread on
/// a limit this close to the new wheel, as in the wear-loop test above),
/// or within twice the CPU's own spread where that is larger: the CPU
/// forecast again with the wear step 1e-6 longer. The lubricated route's
/// trajectory (Sh reached after 3.7 million km in 20 steps, its worn
/// shape wandering) moves by 4.7 % under that perturbation on the CPU
/// alone (2.8 % at 1e-7), so no backend can hold it to 2 %; measured on an
/// AVX-512 machine, llvmpipe gave −5.1 % there, −0.0 % and −0.2 % on the others.
#[test]
fn forecast_on_the_gpu_matches_the_cpu() {
    use railwear::fleet::forecast::{ForecastParameters, forecast};
    use railwear::fleet::inputs::Fleet;
    let Some(gpu) = gpu() else { return };
    let dir = std::env::temp_dir().join(format!("railwear-gpu-fleet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fleet = Fleet::from_file(&fleet_data::write_fleet(&dir)).unwrap();
    let run = |b: &dyn Backend, p: &ForecastParameters| forecast(&fleet, p, b, |_| {}).unwrap();
    let params = ForecastParameters::default();
    let mut nudged = params.clone();
    nudged.loop_params.max_step_depth *= 1.0 + 1e-6;
    let (cpu, on_gpu, cpu_nudged) = (
        run(&CpuBackend, &params),
        run(&gpu, &params),
        run(&CpuBackend, &nudged),
    );
    assert_eq!(cpu.trajectories.len(), on_gpu.trajectories.len());
    let limit =
        |t: &railwear::fleet::forecast::TrajectoryOutcome| t.forecast.as_ref().unwrap().distance;
    for ((c, g), n) in cpu
        .trajectories
        .iter()
        .zip(&on_gpu.trajectories)
        .zip(&cpu_nudged.trajectories)
    {
        assert_eq!(c.id, g.id);
        let (kc, kg, kn) = (limit(c), limit(g), limit(n));
        let tolerance = f64::max(0.02, 2.0 * (kn / kc - 1.0).abs());
        assert!(
            (kg / kc - 1.0).abs() < tolerance,
            "{}: gpu {kg:.0} m vs cpu {kc:.0} m (tolerance {:.1} %)",
            c.id,
            tolerance * 100.0
        );
    }
}

/// Members filling the GPU's batch (issue 23): the test fleet's dry
/// R 150 m trajectory at the fast settings, five members on each backend
/// in one lockstep batch. The GPU's members are judged as a faster setting
/// is, against the CPU's (`SpreadCheck`): its member 0 within the CPU
/// members' range widened by 3 % of their median and on the same limit,
/// its spread no wider than 1.5 × the CPU's + 2 % of the median. f32
/// inputs move a trajectory as a 0.1 % longer step does, so parity is the
/// loop's own spread, not a tolerance of its own.
#[test]
fn members_on_the_gpu_lie_inside_the_cpus_spread() {
    use railwear::fleet::forecast::standard_track;
    use railwear::fleet::wear_loop::{Members, Settings, SpreadCheck};
    let Some(gpu) = gpu() else { return };
    let (fleet, params) = fleet_data::r150(&fleet_data::scratch("gpu", "members"));
    let v = &fleet.vehicle_types[0].vehicle;
    let route = &fleet.routes[0].route;
    let track = standard_track().unwrap();
    let fast = Settings::Fast.applied(params);
    let members = Members::checked(5, false).unwrap();
    let first_limits = |b: &dyn Backend| members.first_limits(v, route, &track, &fast, b).unwrap();
    let check = SpreadCheck::of(&first_limits(&CpuBackend), &first_limits(&gpu))
        .expect("every member reaches a limit");
    println!("{check:?}");
    assert!(check.passes(), "{check:?}");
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
            CpuBackend.creep_forces(&batch).unwrap(),
            gpu.creep_forces(&batch).unwrap(),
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

/// The pass kernel (f32) against the CPU backend (f64) on one batch: the
/// standard pass (two-axle wagon, R 300 m, welded rail with medium
/// irregularities, SHE) and a loaded Y25 bogie wagon (7 bodies, 4
/// wheelsets) through R 250 m on jointed track (joints 4 mm down and 2 mm
/// out) with Polach's law and melnik-2020's friction switch. Per wheel the
/// wear number, largest Y/Q, its 2 m mean and the flange contact share, per
/// wheelset the largest lateral displacement and |ΣY|, each within 1e-3 of
/// itself, and the wear samples' worn mass (each backend solving its own
/// FASTSIM) binned by 1 mm of wheel profile within 1e-3 of the wheel's
/// peak bin. f32 resolves the state (~mm) to 1e-7 m and the kernel sums in
/// two levels; the summaries agree to ~1e-4, the bins to ~5e-4 (a sample
/// lands one step later where f32 puts s 1e-5 m off). Two GPU runs are
/// bit-identical. (The swing-bolster Y25 is no test case: its bogies' yaw
/// is restrained by 144 N m s/rad of damping only, and a 1e-7 m kick moves
/// its trailing wheelsets' |ΣY| by 5 % on the CPU alone.)
#[test]
fn pass_kernel_matches_the_cpu() {
    use railwear::backend::{PassBatch, solve_wear_samples};
    use railwear::contact::friction::Friction;
    use railwear::pass::standard::StandardPass;
    use railwear::pass::{PassParameters, PassResult, PassSetup};
    use railwear::track::{Direction, JointDips, Layout};
    use railwear::vehicle::Vehicle;
    let Some(gpu) = gpu() else { return };
    let standard = StandardPass::new().unwrap();
    let wagon = standard.setup().unwrap();
    let mut wagon_params = standard.params;
    wagon_params.defer_wear = true;
    let bogie = Vehicle::built_in("y25-no-swing-bolster-loaded").unwrap();
    let curve = Layout::curve(250.0, 0.08, 60.0, 20.0, 30.0, Direction::Left).unwrap();
    let bogie_setup = PassSetup::new(&bogie, &curve, &standard.track).unwrap();
    let mut bogie_params = PassParameters::new(
        50.0 / 3.6,
        Friction::new(0.35, 0.25).unwrap().switched_by_shift(),
    );
    bogie_params.creep = CreepMethod::Polach(PolachParameters { ka: 0.6, ks: 0.8 });
    bogie_params.joints = Some(JointDips::jointed_track(4e-3, 2e-3).unwrap());
    bogie_params.defer_wear = true;
    // The Lenoir and side-block friction leaves the wagon's curving
    // bistable: from rest its trailing bogie settles on one of two
    // branches (wear numbers 2–7 % apart), and a 1e-7 m kick moves the CPU
    // from one to the other. A 1 µm kick on both backends picks the branch.
    bogie_params.initial_shift = 1e-6;
    // The bogie's samples every 0.5 m from 0.3 m on (the wear loop's
    // staggered samples): both backends place them there.
    bogie_params.wear_interval = 0.5;
    bogie_params.sample_offset = 0.3;
    let batch = PassBatch {
        passes: vec![(&wagon, wagon_params), (&bogie_setup, bogie_params)],
    };
    let solved = |backend: &dyn Backend| -> Vec<PassResult> {
        let mut r = backend.integrate_pass(&batch).unwrap();
        solve_wear_samples(
            backend,
            &mut r,
            wagon_params.wear_grid,
            wagon_params.wear_law,
            wagon_params.fastsim_reuse,
        )
        .unwrap();
        r
    };
    let (cpu, on_gpu) = (solved(&CpuBackend), solved(&gpu));
    let failures = std::cell::RefCell::new(Vec::new());
    let worst = std::cell::Cell::new(0.0f64);
    let close = |what: &str, c: f64, g: f64, scale: f64| {
        let d = (g - c).abs() / scale.max(f64::MIN_POSITIVE);
        worst.set(worst.get().max(d));
        if d > 1e-3 {
            failures
                .borrow_mut()
                .push(format!("{what}: gpu {g} vs cpu {c}"));
        }
    };
    for ((c, g), (setup, params)) in cpu.iter().zip(&on_gpu).zip(&batch.passes) {
        let s0 = setup.plan(params).unwrap().s0 + params.sample_offset;
        for r in [c, g] {
            let first = r
                .wear_samples
                .iter()
                .map(|s| s.s)
                .fold(f64::INFINITY, f64::min);
            let step = params.speed * setup.plan(params).unwrap().time_step;
            assert!(
                (s0 - 1e-4..s0 + step + 1e-4).contains(&first),
                "first wear sample at {first} m, expected within a time step after {s0} m (f32: ±0.1 mm)"
            );
        }
        let (sc, sg) = (c.summary(), g.summary());
        assert_eq!(sc.derailment, sg.derailment, "{:?}", sg.derailment_reason);
        close("distance", sc.distance_m, sg.distance_m, sc.distance_m);
        for (wc, wg) in sc.wheels.iter().zip(&sg.wheels) {
            let wheel = format!("{} wheelset {} {}", sc.vehicle, wc.wheelset, wc.side);
            let each = |what: &str, f: fn(&railwear::pass::results::WheelReport) -> f64| {
                close(&format!("{wheel}: {what}"), f(wc), f(wg), f(wc).abs());
            };
            each("wear number", |w| w.wear_number_j_per_m);
            each("Y/Q max", |w| w.y_over_q_max);
            each("Y/Q 2 m", |w| w.y_over_q_2m_max);
            let f = wc.flange_contact_share;
            close(
                &format!("{wheel}: flange share"),
                f,
                wg.flange_contact_share,
                1.0,
            );
        }
        for (ac, ag) in sc.axles.iter().zip(&sg.axles) {
            let axle = format!("{} wheelset {}", sc.vehicle, ac.wheelset);
            let each = |what: &str, f: fn(&railwear::pass::results::AxleReport) -> f64| {
                close(&format!("{axle}: {what}"), f(ac), f(ag), f(ac).abs());
            };
            each("lateral", |a| a.lateral_displacement_max_mm);
            each("ΣY", |a| a.sum_y_max_kn);
            each("Weinstock", |a| a.weinstock_2m_max);
        }
        // Worn mass per wheel and 1 mm of wheel profile [kg/m].
        type Bins = std::collections::BTreeMap<(usize, usize, i64), f64>;
        let bins = |r: &PassResult| {
            let mut b = Bins::new();
            for s in &r.wear_samples {
                let key = (
                    s.wheelset,
                    s.side as usize,
                    (s.y_wheel * 1e3).floor() as i64,
                );
                *b.entry(key).or_insert(0.0) += s.strip_mass.iter().sum::<f64>();
            }
            b
        };
        let (bc, bg) = (bins(c), bins(g));
        for key in bc.keys().chain(bg.keys()) {
            let wheel_peak = bc
                .iter()
                .filter(|(k, _)| (k.0, k.1) == (key.0, key.1))
                .fold(0.0f64, |a, (_, &v)| a.max(v));
            let (vc, vg) = (
                bc.get(key).copied().unwrap_or(0.0),
                bg.get(key).copied().unwrap_or(0.0),
            );
            close(
                &format!("{} wear at {key:?}", sc.vehicle),
                vc,
                vg,
                wheel_peak,
            );
        }
    }
    assert!(failures.borrow().is_empty(), "{:#?}", failures.borrow());
    eprintln!(
        "largest GPU–CPU difference: {:.1e} of its scale",
        worst.get()
    );
    let again = gpu.integrate_pass(&batch).unwrap();
    let key = |r: &[PassResult]| -> Vec<String> {
        r.iter()
            .map(|p| {
                let samples: Vec<u64> = p
                    .wear_samples
                    .iter()
                    .flat_map(|s| [s.s, s.y_wheel, s.problem.input.fn_, s.problem.input.cksi])
                    .map(f64::to_bits)
                    .collect();
                format!("{:?} {samples:?}", p.summary())
            })
            .collect()
    };
    let first = gpu.integrate_pass(&batch).unwrap();
    assert_eq!(key(&first), key(&again), "two GPU runs differ");
}

/// The wear-distribution kernel (f32 geometry, fixed-point cells) against
/// its CPU twin (f64) on the standard pass's wear samples (solved once, on
/// the CPU), two passes in one batch: every 0.25 mm cell of both wheels'
/// and both rails' grids within 1e-3 of its grid's peak cell (measured:
/// 2e-5), each grid's total within 1e-4 (the cells keep what the strips
/// bring to 1e-11; the strips' places are f32); two GPU runs bit-identical.
/// The same with the samples on Hertz's ellipses and on the profiles'
/// non-Hertzian patches (`--wear-patches auto`: about half of them).
#[test]
fn wear_distribution_matches_the_cpu() {
    use railwear::fleet::wear_loop::{WearPatches, reshape_samples};
    use railwear::pass::standard::StandardPass;
    use railwear::profile::s1002::s1002;
    let Some(gpu) = gpu() else { return };
    let standard = StandardPass::new().unwrap();
    let result = standard.setup().unwrap().run(&standard.params).unwrap();
    let wheel = s1002();
    let track = &standard.track;
    for model in [WearPatches::Hertz, WearPatches::Auto] {
        let mut passes = vec![result.clone()];
        reshape_samples(
            &[wheel.clone(), wheel.clone()],
            [&track.left, &track.right],
            &mut passes,
            model,
            standard.params.wear_grid,
            WearLaw::Brr,
        );
        eprintln!("{model:?}:");
        distribution_matches_the_cpu(&gpu, &passes[0], &wheel, track);
    }
}

/// [`wear_distribution_matches_the_cpu`] on the samples of `result`.
fn distribution_matches_the_cpu(
    gpu: &GpuBackend,
    result: &railwear::pass::PassResult,
    wheel: &railwear::profile::Profile,
    track: &railwear::contact::geometry::Track,
) {
    use railwear::kernels::distribute_wear::{WearBatch, WearSurfaces};
    use railwear::wear::distribute::{GRID_STEP, Heights, LateralGrid};
    let surfaces = WearSurfaces {
        wheel_heights: [Heights::new(wheel), Heights::new(wheel)],
        rail_heights: [Heights::new(&track.left), Heights::new(&track.right)],
        wheel_grid: LateralGrid::covering(wheel, GRID_STEP),
        rail_grids: [
            LateralGrid::covering(&track.left, GRID_STEP),
            LateralGrid::covering(&track.right, GRID_STEP),
        ],
    };
    let samples: Vec<_> = result.wear_samples.iter().collect();
    let half = samples.len() / 2;
    let batch = WearBatch {
        surfaces: &surfaces,
        passes: vec![(samples.clone(), 0.1), (samples[..half].to_vec(), 0.2)],
    };
    let (cpu, on_gpu) = (
        CpuBackend.distribute_wear(&batch).unwrap(),
        gpu.distribute_wear(&batch).unwrap(),
    );
    assert_eq!(cpu.len(), 2);
    let mut largest = 0.0f64;
    for (c, g) in cpu.iter().zip(&on_gpu) {
        let grids = [
            ("left wheel", &c.wheels[0], &g.wheels[0]),
            ("right wheel", &c.wheels[1], &g.wheels[1]),
            ("left rail", &c.rails[0], &g.rails[0]),
            ("right rail", &c.rails[1], &g.rails[1]),
        ];
        for (name, wc, wg) in grids {
            let (tc, tg) = (wc.total(), wg.total());
            let peak = wc.area.iter().fold(0.0f64, |a, &v| a.max(v));
            assert!(peak > 0.0, "{name}: no wear");
            let worst = wc
                .area
                .iter()
                .zip(&wg.area)
                .map(|(a, b)| (a - b).abs() / peak)
                .fold(0.0, f64::max);
            largest = largest.max(worst);
            assert!(
                worst < 1e-3,
                "{name}: a cell differs by {worst:.2e} of the peak"
            );
            assert!(
                (tg / tc - 1.0).abs() < 1e-4,
                "{name}: total {tg:e} vs {tc:e}"
            );
        }
    }
    eprintln!("largest GPU–CPU difference: {largest:.1e} of the peak");
    let again = gpu.distribute_wear(&batch).unwrap();
    assert_eq!(on_gpu, again, "two GPU runs differ");
}

/// lubricants-2022's hunting procedure as one batch on both backends: the loaded
/// Y25 without swing bolster, 50 to 30 m/s in 5 m/s steps, kicks of 1 and
/// 7 mm. Every run ends the same way on both (limit cycle or decay), the
/// limit cycles' amplitudes agree within 2 % (a cycle of ~6 mm on the
/// flanges, resolved to 1e-7 m in f32), and so does the critical speed.
#[test]
fn hunting_batch_on_the_gpu_matches_the_cpu() {
    use railwear::backend::PassBatch;
    use railwear::contact::geometry::{Track, Wheelset};
    use railwear::pass::PassContact;
    use railwear::profile::rail::RailHead;
    use railwear::stability::nonlinear::{Hunting, HuntingParameters, Outcome};
    use railwear::vehicle::Vehicle;
    let Some(gpu) = gpu() else { return };
    let v = Vehicle::built_in("y25-no-swing-bolster-loaded").unwrap();
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
    let ws = Wheelset::symmetric(
        railwear::profile::s1002::s1002(),
        v.flange_back_spacing,
        v.wheel_radius,
    );
    let contact = PassContact::build(&ws, &track).unwrap();
    let hunting = Hunting::new(HuntingParameters {
        top_speed: 50.0,
        lowest_speed: 30.0,
        speed_step: 5.0,
        kicks: vec![1e-3, 7e-3],
        ..HuntingParameters::default()
    })
    .unwrap();
    let setups = hunting.setups(&v, &contact);
    let table = |backend: &dyn Backend| {
        let passes = hunting.jobs(&setups, &v).unwrap();
        hunting
            .table(&backend.integrate_pass(&PassBatch { passes }).unwrap())
            .unwrap()
    };
    let (cpu, on_gpu) = (table(&CpuBackend), table(&gpu));
    eprintln!("CPU:\n{}GPU:\n{}", cpu.csv(), on_gpu.csv());
    for (rc, rg) in cpu.outcomes.iter().zip(&on_gpu.outcomes) {
        for (c, g) in rc.iter().zip(rg) {
            match (c, g) {
                (Outcome::LimitCycle(a), Outcome::LimitCycle(b)) => {
                    assert!((a / b - 1.0).abs() < 0.02, "cycles {a} vs {b}")
                }
                (Outcome::Decayed(_), Outcome::Decayed(_)) => {}
                _ => panic!("cpu {c:?} gpu {g:?}"),
            }
        }
    }
    assert!(cpu.critical_speed().is_some());
    assert_eq!(cpu.critical_speed(), on_gpu.critical_speed());
}

/// A GPU fault during a run: after the device is lost (as a driver reset
/// loses it), a batch on the GPU backend is an error naming the device,
/// not a panic and not an answer; under `--backend auto`'s fallback the
/// same batch comes back from the CPU, bit for bit the CPU backend's, and
/// so does every later one, with the failure recorded.
#[test]
fn lost_device_is_an_error_or_a_cpu_fallback() {
    use railwear::backend::FallbackBackend;
    let Some(gpu) = gpu() else { return };
    let problems: Vec<_> = sweep().into_iter().map(|p| (p.input, p.kalker)).collect();
    let batch = CreepBatch {
        problems,
        method: CreepMethod::ShenHedrickElkins,
    };
    let cpu = CpuBackend.creep_forces(&batch).unwrap();
    let gpu = std::sync::Arc::new(gpu);
    let auto = FallbackBackend::new(gpu.clone());
    let before = auto.creep_forces(&batch).unwrap();
    assert!(auto.failure().is_none());
    assert_eq!(before.len(), cpu.len());
    gpu.lose_device();
    match gpu.creep_forces(&batch) {
        Err(railwear::Error::Gpu(e)) => assert!(e.contains("device"), "{e}"),
        other => panic!("a batch on a lost device gave {other:?}"),
    }
    let after = auto.creep_forces(&batch).unwrap();
    assert!(auto.failure().is_some());
    assert!(auto.name().starts_with("cpu"), "{}", auto.name());
    assert!(
        after == cpu,
        "the fallback's answer is not the CPU backend's"
    );
    assert!(auto.creep_forces(&batch).unwrap() == cpu);
}
