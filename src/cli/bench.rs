//! `railwear bench`: throughput of a named workload on a backend.

use clap::{Args, ValueEnum};
use railwear::pass::standard::StandardPass;
use rayon::prelude::*;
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
    /// Number of passes.
    #[arg(long, default_value_t = 4)]
    passes: usize,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Workload {
    /// The standard pass (see `railwear::pass::standard`).
    StandardPass,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Backend {
    /// f64 on the CPU, passes in parallel (rayon).
    Cpu,
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        (1..=100_000).contains(&args.passes),
        "--passes must be between 1 and 100000 (got {})",
        args.passes
    );
    let Workload::StandardPass = args.workload;
    let Backend::Cpu = args.backend;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        anyhow::ensure!(
            (1..=1024).contains(&t),
            "--threads must be between 1 and 1024 (got {t})"
        );
        pool = pool.num_threads(t);
    }
    let pool = pool.build()?;
    let standard = StandardPass::new()?;
    let start = Instant::now();
    let setup = standard.setup()?;
    let setup_time = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let results = pool.install(|| {
        (0..args.passes)
            .into_par_iter()
            .map(|_| setup.run(&standard.params))
            .collect::<Result<Vec<_>, _>>()
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    let evaluations: u64 = results.iter().map(|r| r.contact_evaluations).sum();
    let samples: usize = results.iter().map(|r| r.wear_samples.len()).sum();
    println!(
        "workload standard-pass, backend cpu (rayon, {} threads)",
        pool.current_num_threads()
    );
    println!("setup_s {setup_time:.3}");
    println!("passes {} in {elapsed:.3} s", args.passes);
    println!("passes_per_s {:.3}", args.passes as f64 / elapsed);
    println!(
        "contact_evaluations_per_s {:.4e}",
        evaluations as f64 / elapsed
    );
    println!(
        "fastsim_wear_samples_per_s {:.4e}",
        samples as f64 / elapsed
    );
    Ok(())
}
