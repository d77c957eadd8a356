//! `railwear compare`: one fleet under several scenarios in one batch.

use anyhow::Context;
use clap::Args;
use railwear::backend::{BackendChoice, select};
use railwear::export::{Format, RunMetadata, write_table};
use railwear::fleet::compare::compare;
use railwear::fleet::forecast::ForecastParameters;
use railwear::fleet::inputs::{Fleet, Scenario};
use std::path::PathBuf;

/// Options of `railwear compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// A scenario file (TOML: `name`, and what it changes: `[vehicle_types]`,
    /// `[routes.NAME]` flange_mu, gauge_face_mu, top_of_rail_mu, speed_factor);
    /// repeat for each; the first is the base.
    #[arg(long = "scenario", value_name = "FILE", required = true)]
    scenarios: Vec<PathBuf>,
    /// Fleet file (TOML); without it, the built-in demo fleet.
    #[arg(long)]
    fleet: Option<PathBuf>,
    /// Folder for the comparison's table (created if missing).
    #[arg(long, default_value = "railwear-out")]
    output_dir: PathBuf,
    /// Where the passes run.
    #[arg(long, value_enum, default_value = "auto")]
    backend: BackendChoice,
    /// File format of the table.
    #[arg(long, value_enum, default_value = "parquet")]
    format: Format,
    #[command(flatten)]
    numerics: super::settings::LoopSettingsArgs,
    /// No progress; the table only.
    #[arg(long)]
    quiet: bool,
}

pub fn run(args: CompareArgs) -> anyhow::Result<()> {
    let mut fleets: Vec<(String, Fleet)> = Vec::new();
    for path in &args.scenarios {
        let s = Scenario::from_file(path)?;
        let fleet = Fleet::with_scenario(args.fleet.as_deref(), &s)
            .with_context(|| format!("the fleet under scenario `{}`", s.name))?;
        fleets.push((s.name.clone(), fleet));
    }
    let backend = select(args.backend)?;
    let mut params = ForecastParameters::default();
    params.loop_params = args.numerics.apply(params.loop_params)?;
    let show = if args.quiet {
        super::forecast::Show::Quiet
    } else {
        super::forecast::Show::Progress
    };
    let c = {
        let mut last = std::time::Instant::now();
        compare(&fleets, &params, backend.as_ref(), |p| {
            if show == super::forecast::Show::Progress
                && (last.elapsed().as_secs() >= 5 || p.running == 0)
            {
                last = std::time::Instant::now();
                eprintln!(
                    "{:>3.0} %  step {}: {}/{} trajectories running, {} passes",
                    p.done * 100.0,
                    p.step,
                    p.running,
                    p.trajectories,
                    p.passes
                );
            }
        })?
    };
    print!("{}", railwear::export::compare::text(&c));
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let inputs = c.fleet.input_hashes();
    let meta = RunMetadata::new(&backend.name(), &command, &inputs);
    std::fs::create_dir_all(&args.output_dir)
        .with_context(|| format!("creating {}", args.output_dir.display()))?;
    let written = write_table(
        &railwear::export::compare::table(&c),
        &args.output_dir,
        args.format,
        &meta,
    )?;
    println!("written: {}", written[0].display());
    Ok(())
}
