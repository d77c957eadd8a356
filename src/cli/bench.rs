//! `railwear bench`: throughput of a named workload on a backend.

use super::settings::PatchesName;
use clap::{Args, ValueEnum};
use railwear::backend::gpu::GpuBackend;
use railwear::backend::{Backend as _, CpuBackend, FastsimBatch, PassBatch};
use railwear::fleet::wear_loop::{Members, Settings, WearPatches, reshape_samples};
use railwear::pass::PassResult;
use railwear::pass::standard::StandardPass;
use std::time::Instant;

/// Options of `railwear bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The workload.
    #[arg(long, value_enum, default_value = "standard-pass")]
    workload: Workload,
    /// The backend.
    #[arg(long, value_enum, default_value = "cpu")]
    backend: Backend,
    /// Number of passes (standard-pass).
    #[arg(long, default_value_t = 4)]
    passes: usize,
    /// Number of patches (fastsim).
    #[arg(long, default_value_t = 10_000)]
    patches: usize,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// FASTSIM reuse tolerance of the wear samples [-] (0: every sample solved).
    #[arg(long, default_value_t = 0.0)]
    fastsim_reuse: f64,
    /// Fleet file (forecast; default: the built-in demo fleet).
    #[arg(long)]
    fleet: Option<std::path::PathBuf>,
    /// Route of the wear workload (built-in name or file).
    #[arg(long, default_value = "mainline")]
    route: String,
    /// The wear loop's settings (forecast, wear): fast, reference, or both
    /// one after the other on the same backend with their ratio.
    #[arg(long, value_enum, default_value = "reference")]
    settings: SettingsChoice,
    /// Members of every trajectory (forecast, wear).
    #[arg(long, default_value_t = 1)]
    members: usize,
    /// Where the wear samples' strips lie (forecast, wear; standard-pass:
    /// the host's stage timed after the passes, per pass, unless `hertz`);
    /// `auto` as in a forecast.
    #[arg(long, value_enum, default_value = "auto")]
    wear_patches: PatchesName,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SettingsChoice {
    Fast,
    Reference,
    /// Reference, then fast, and the ratio of their times.
    Both,
}

impl SettingsChoice {
    fn list(self) -> Vec<Settings> {
        match self {
            SettingsChoice::Fast => vec![Settings::Fast],
            SettingsChoice::Reference => vec![Settings::Reference],
            SettingsChoice::Both => vec![Settings::Reference, Settings::Fast],
        }
    }
}

/// Prints the reference's time over the fast settings', where both ran.
fn print_ratio(times: &[(Settings, f64)]) {
    let of = |s: Settings| times.iter().find(|t| t.0 == s).map(|t| t.1);
    if let (Some(r), Some(f)) = (of(Settings::Reference), of(Settings::Fast)) {
        println!("reference_over_fast {:.3}", r / f);
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Workload {
    /// The standard pass (see `railwear::pass::standard`) with its FASTSIM wear samples.
    StandardPass,
    /// FASTSIM 20 × 20 on a batch of typical patches (`FastsimBatch::typical`).
    Fastsim,
    /// The fleet forecast of the demo fleet (or `--fleet`), exports left
    /// out, the cache off (a cold run).
    Forecast,
    /// `railwear wear` on `--route` to its first limit (the two-axle wagon, CPU).
    Wear,
    /// One wear step of `--route` under the two-axle wagon on new wheels
    /// (CPU): the wheels' on new rails, the rails' of every section, and
    /// the wheels' on each section's rails as that rail step wore them;
    /// seconds per pass of each and their ratios.
    Rails,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Backend {
    /// f64 on the CPU, in parallel (rayon).
    Cpu,
    /// f32 compute shaders on a GPU adapter (wgpu).
    Gpu,
    /// Both, on the same batch, with the GPU/CPU ratio.
    Both,
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        (1..=100_000).contains(&args.passes),
        "--passes must be between 1 and 100000 (got {})",
        args.passes
    );
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        anyhow::ensure!(
            (1..=1024).contains(&t),
            "--threads must be between 1 and 1024 (got {t})"
        );
        pool = pool.num_threads(t);
    }
    let pool = pool.build()?;
    match args.workload {
        Workload::Fastsim => fastsim(&args, &pool),
        Workload::StandardPass => standard_pass(&args, &pool),
        Workload::Forecast => forecast(&args, &pool),
        Workload::Wear => wear(&args, &pool),
        Workload::Rails => rails(&args, &pool),
    }
}

/// The `rails` workload: seconds per pass of a wheel step on new rails, a
/// rail step of every section (0.5 mm) and a wheel step on those worn
/// rails, and the latter two over the first.
fn rails(args: &BenchArgs, pool: &rayon::ThreadPool) -> anyhow::Result<()> {
    use railwear::fleet::rail_loop::{RailLoop, RailParameters, RailTraffic, run_rails};
    use railwear::fleet::route::Route;
    use railwear::fleet::wear_loop::{LoopParameters, WearLoop, route_wears};
    let vehicle = railwear::vehicle::Vehicle::built_in("two-axle-wagon")?;
    let route = Route::load(&args.route)?;
    let track = railwear::fleet::forecast::standard_track()?;
    let params = LoopParameters {
        patches: args.wear_patches.patches(),
        ..LoopParameters::default()
    };
    println!("workload rails, two-axle-wagon on `{}`", route.name);
    let wl = WearLoop::new(&vehicle, &route, track.clone(), params)?;
    let wheel_step = |wl: &WearLoop| -> anyhow::Result<(f64, usize)> {
        let mut t = wl.trajectory()?;
        let start = Instant::now();
        let wears = pool.install(|| route_wears(&mut [(wl, &mut t)], &CpuBackend))?;
        let s = start.elapsed().as_secs_f64();
        let passes = wears
            .into_iter()
            .map(|(_, w)| w.map(|w| w.passes))
            .sum::<railwear::Result<usize>>()?;
        Ok((s, passes))
    };
    let (s_new, n_new) = wheel_step(&wl)?;
    let traffic = [RailTraffic::on_new_wheels(&wl)];
    let step = RailParameters {
        max_step_depth: 0.5e-3,
        max_steps: 1,
        ..RailParameters::default()
    };
    let loops = (0..route.sections.len())
        .map(|i| RailLoop::new(i, &traffic, step.clone()))
        .collect::<railwear::Result<Vec<_>>>()?;
    let start = Instant::now();
    let evolutions = pool.install(|| run_rails(&loops, &CpuBackend, |_, _, _| Ok(())))?;
    let s_rails = start.elapsed().as_secs_f64();
    let n_rails: usize = evolutions.iter().map(|e| e.steps[1].passes).sum();
    let worn = evolutions
        .iter()
        .map(|e| {
            let [l, r] = e.profiles[1].clone();
            Ok(Some(track.worn(l, r)?))
        })
        .collect::<railwear::Result<Vec<_>>>()?;
    let on_worn = WearLoop::new(&vehicle, &route, track.clone(), wl.params().clone())?
        .with_section_rails(worn)?;
    let (s_worn, n_worn) = wheel_step(&on_worn)?;
    let per = |s: f64, n: usize| s / n.max(1) as f64;
    println!(
        "wheel step on new rails: {n_new} passes, {:.3} s per pass",
        per(s_new, n_new)
    );
    println!(
        "rail step of every section: {n_rails} passes, {:.3} s per pass",
        per(s_rails, n_rails)
    );
    println!(
        "wheel step on worn rails: {n_worn} passes, {:.3} s per pass",
        per(s_worn, n_worn)
    );
    println!(
        "rails_over_wheels {:.3}\nworn_over_new_rails {:.3}",
        per(s_rails, n_rails) / per(s_new, n_new),
        per(s_worn, n_worn) / per(s_new, n_new)
    );
    Ok(())
}

/// `railwear wear` on `--route` at each of `--settings` on the CPU: time,
/// passes, each member's first limit, and the ratio of the times.
fn wear(args: &BenchArgs, pool: &rayon::ThreadPool) -> anyhow::Result<()> {
    use railwear::fleet::route::Route;
    use railwear::fleet::wear_loop::{LoopParameters, run_members};
    let vehicle = railwear::vehicle::Vehicle::built_in("two-axle-wagon")?;
    let route = Route::load(&args.route)?;
    let track = railwear::fleet::forecast::standard_track()?;
    let members = Members::checked(args.members, false)?;
    println!(
        "workload wear, two-axle-wagon on `{}`, {} members",
        route.name, members.count
    );
    let mut times = Vec::new();
    for settings in args.settings.list() {
        let params = LoopParameters {
            patches: args.wear_patches.patches(),
            ..settings.applied(LoopParameters::default())
        };
        let loops = members.loops(&vehicle, &route, &track, &params)?;
        let start = Instant::now();
        let evolutions = pool.install(|| run_members(&loops, &CpuBackend, |_, _, _| Ok(())))?;
        let s = start.elapsed().as_secs_f64();
        println!("settings {}: {s:.3} s", settings.name());
        println!(
            "  passes {}",
            evolutions.iter().map(|e| e.passes).sum::<usize>()
        );
        for (m, e) in evolutions.iter().enumerate() {
            match &e.forecast {
                Some(f) => println!(
                    "  member {m}: {:.0} km, {}",
                    f.distance / 1e3,
                    f.description
                ),
                None => println!("  member {m}: no limit"),
            }
        }
        times.push((settings, s));
    }
    print_ratio(&times);
    Ok(())
}

/// The forecast on each backend asked for: wheelsets, trajectories, wear
/// steps and passes per second, the same fleet on both.
fn forecast(args: &BenchArgs, pool: &rayon::ThreadPool) -> anyhow::Result<()> {
    use super::load_fleet;
    use railwear::fleet::forecast::ForecastParameters;
    let fleet = load_fleet(args.fleet.as_ref())?;
    println!(
        "workload forecast, fleet `{}`, {} wheelsets",
        fleet.name,
        fleet.wheelsets.len()
    );
    let mut times = Vec::new();
    for settings in args.settings.list() {
        let mut params = ForecastParameters {
            members: Members::checked(args.members, false)?,
            ..ForecastParameters::default()
        };
        params.loop_params = settings.applied(params.loop_params);
        params.loop_params.fastsim_reuse = super::settings::fastsim_reuse(args.fastsim_reuse)?;
        params.loop_params.patches = args.wear_patches.patches();
        println!("settings {}", settings.name());
        let s = forecast_on(args, pool, &fleet, &params)?;
        times.push((settings, s));
    }
    print_ratio(&times);
    Ok(())
}

/// One forecast on each backend asked for; the CPU's time (else the GPU's) [s].
fn forecast_on(
    args: &BenchArgs,
    pool: &rayon::ThreadPool,
    fleet: &railwear::fleet::inputs::Fleet,
    params: &railwear::fleet::forecast::ForecastParameters,
) -> anyhow::Result<f64> {
    use super::forecast::{Show, run_forecast};
    let timed = |name: String, backend: &dyn railwear::backend::Backend| {
        let start = Instant::now();
        let f = run_forecast(fleet, params, backend, Show::Quiet)?;
        let s = start.elapsed().as_secs_f64();
        let steps: usize = f.trajectories.iter().map(|t| t.steps.len() - 1).sum();
        println!("backend {name}: {s:.3} s");
        println!("  wheelsets_per_s {:.4e}", fleet.wheelsets.len() as f64 / s);
        println!("  trajectories {}", f.trajectories.len());
        println!("  lockstep_steps {}", f.lockstep_steps);
        println!("  trajectory_wear_steps {steps}");
        println!("  passes {}", f.passes);
        println!("  passes_per_s {:.4e}", f.passes as f64 / s);
        anyhow::Ok(s)
    };
    let mut times = [None, None];
    if args.backend != Backend::Gpu {
        let name = format!("cpu (rayon, {} threads)", pool.current_num_threads());
        times[0] = Some(pool.install(|| timed(name, &CpuBackend))?);
    }
    if args.backend != Backend::Cpu {
        let gpu = GpuBackend::new()?
            .ok_or_else(|| anyhow::anyhow!("--backend gpu: no GPU adapter with compute found"))?;
        let name = format!("gpu ({})", gpu.adapter());
        times[1] = Some(timed(name, &gpu)?);
    }
    if let [Some(cpu), Some(gpu)] = times {
        println!("gpu_over_cpu {:.3}", cpu / gpu);
    }
    Ok(times[0].or(times[1]).unwrap_or_default())
}

/// FASTSIM patches per second on each backend asked for, the same batch on both.
fn fastsim(args: &BenchArgs, pool: &rayon::ThreadPool) -> anyhow::Result<()> {
    anyhow::ensure!(
        (1..=10_000_000).contains(&args.patches),
        "--patches must be between 1 and 10000000 (got {})",
        args.patches
    );
    let batch = FastsimBatch::typical(args.patches, 1)?;
    println!("workload fastsim 20x20, {} patches", args.patches);
    // Solves the batch on one backend, prints its time and rate, returns the rate.
    let timed = |name: String, solve: &dyn Fn() -> railwear::error::Result<()>| {
        let start = Instant::now();
        solve()?;
        let s = start.elapsed().as_secs_f64();
        let rate = args.patches as f64 / s;
        println!("backend {name}: {s:.3} s, patches_per_s {rate:.4e}");
        anyhow::Ok(rate)
    };
    let mut rates = [None, None];
    if args.backend != Backend::Gpu {
        let name = format!("cpu (rayon, {} threads)", pool.current_num_threads());
        rates[0] = Some(timed(name, &|| {
            pool.install(|| CpuBackend.fastsim_strips(&batch).map(drop))
        })?);
    }
    if args.backend != Backend::Cpu {
        let gpu = GpuBackend::new()?
            .ok_or_else(|| anyhow::anyhow!("--backend gpu: no GPU adapter with compute found"))?;
        // The first dispatch compiles the pipeline's machine code on some drivers: not timed.
        gpu.fastsim_strips(&FastsimBatch::typical(64, 2)?)?;
        let name = format!("gpu ({}, including upload and readback)", gpu.adapter());
        rates[1] = Some(timed(name, &|| gpu.fastsim_strips(&batch).map(drop))?);
    }
    if let [Some(cpu), Some(gpu)] = rates {
        println!("gpu_over_cpu {:.3}", gpu / cpu);
    }
    Ok(())
}

/// Passes per `Backend::passes` call in the standard-pass benchmark.
const CHUNK: usize = 1000;

/// Standard passes per second on each backend asked for, the same batch
/// on both (every pass the standard one, FASTSIM wear samples included).
fn standard_pass(args: &BenchArgs, pool: &rayon::ThreadPool) -> anyhow::Result<()> {
    let mut standard = StandardPass::new()?;
    standard.params.fastsim_reuse = super::settings::fastsim_reuse(args.fastsim_reuse)?;
    let start = Instant::now();
    let setup = standard.setup()?;
    println!("workload standard-pass, {} passes", args.passes);
    println!("setup_s {:.3}", start.elapsed().as_secs_f64());
    // Batches of at most CHUNK passes: a standard pass's wear samples take
    // ~9 MB, and only their counts are kept.
    let chunks: Vec<PassBatch> = (0..args.passes)
        .step_by(CHUNK)
        .map(|first| PassBatch {
            passes: vec![(&setup, standard.params); CHUNK.min(args.passes - first)],
        })
        .collect();
    // Runs every chunk on one backend, prints its rates, returns passes per second.
    let timed =
        |name: String, run: &dyn Fn(&PassBatch) -> railwear::error::Result<Vec<PassResult>>| {
            let start = Instant::now();
            let (mut evaluations, mut samples) = (0u64, 0usize);
            for batch in &chunks {
                for r in run(batch)? {
                    evaluations += r.contact_evaluations;
                    samples += r.wear_samples.len();
                }
            }
            let s = start.elapsed().as_secs_f64();
            let rate = args.passes as f64 / s;
            println!("backend {name}: {s:.3} s");
            println!("  passes_per_s {rate:.4e}");
            println!("  contact_evaluations_per_s {:.4e}", evaluations as f64 / s);
            println!("  fastsim_wear_samples_per_s {:.4e}", samples as f64 / s);
            anyhow::Ok(rate)
        };
    // The wear loop's host stage on one pass's samples, as a step runs it on its passes.
    let model = args.wear_patches.patches();
    if model != WearPatches::Hertz {
        let wheel = railwear::profile::s1002::s1002();
        let mut one = vec![pool.install(|| setup.run(&standard.params))?];
        let start = Instant::now();
        pool.install(|| {
            reshape_samples(
                &[wheel.clone(), wheel.clone()],
                [&standard.track.left, &standard.track.right],
                &mut one,
                model,
                standard.params.wear_grid,
                standard.params.wear_law,
            )
        });
        println!(
            "wear_patches_per_pass_s {:.3} ({model:?}, cpu, {} threads)",
            start.elapsed().as_secs_f64(),
            pool.current_num_threads()
        );
    }
    let mut rates = [None, None];
    if args.backend != Backend::Gpu {
        let name = format!("cpu (rayon, {} threads)", pool.current_num_threads());
        rates[0] = Some(timed(name, &|b| {
            pool.install(|| CpuBackend.integrate_pass(b))
        })?);
    }
    if args.backend != Backend::Cpu {
        let gpu = GpuBackend::new()?
            .ok_or_else(|| anyhow::anyhow!("--backend gpu: no GPU adapter with compute found"))?;
        // The first dispatch compiles the pipelines' machine code on some drivers: not timed.
        gpu.integrate_pass(&PassBatch {
            passes: vec![(&setup, standard.params)],
        })?;
        let name = format!("gpu ({}, including upload and readback)", gpu.adapter());
        rates[1] = Some(timed(name, &|b| gpu.integrate_pass(b))?);
    }
    if let [Some(cpu), Some(gpu)] = rates {
        println!("gpu_over_cpu {:.3}", gpu / cpu);
    }
    Ok(())
}
