//! `railwear calibrate`: a fleet's wear-rate factors fitted to its
//! wheels' measured gauges — per trajectory group and per wheelset — with
//! the report (Markdown and tables) and the calibration file a forecast reads.

use anyhow::Context;
use clap::Args;
use railwear::backend::{BackendChoice, select};
use railwear::export::{Format, RunMetadata, write_table};
use railwear::fleet::calibration::{GaugeNoise, calibrate};
use railwear::fleet::forecast::ForecastParameters;
use railwear::fleet::inputs::{Fleet, MeasurementHistory};
use std::path::PathBuf;
use std::time::Instant;

use super::forecast::{CacheArgs, Show, run_forecast};
use super::load_fleet;
use super::settings::LoopSettingsArgs;

/// Options of `railwear calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Fleet file (TOML); without it, the built-in demo fleet.
    #[arg(long)]
    fleet: Option<PathBuf>,
    /// The measurement history: inspections of the fleet's wheelsets
    /// (CSV or Parquet; docs/guide/fleet-inputs.md); without it and
    /// without --fleet, the built-in demo's (synthetic, from known factors).
    #[arg(long, value_name = "FILE")]
    measurements: Option<PathBuf>,
    /// The calibration file to write [default: OUTPUT_DIR/calibration.toml].
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Folder for the report: calibration.md and its two tables (created if missing).
    #[arg(long, default_value = "railwear-out")]
    output_dir: PathBuf,
    /// Where the trajectories' passes run.
    #[arg(long, value_enum, default_value = "auto")]
    backend: BackendChoice,
    /// File format of the report's tables.
    #[arg(long, value_enum, default_value = "parquet")]
    format: Format,
    #[command(flatten)]
    numerics: LoopSettingsArgs,
    /// The flange thickness gauge's noise, one standard deviation [mm].
    #[arg(long, default_value_t = 0.2)]
    noise_sd_mm: f64,
    /// The flange height gauge's noise, one standard deviation [mm].
    #[arg(long, default_value_t = 0.2)]
    noise_sh_mm: f64,
    /// The qR gauge's noise, one standard deviation [mm].
    #[arg(long, default_value_t = 0.3)]
    noise_qr_mm: f64,
    #[command(flatten)]
    cache: CacheArgs,
    /// Also fit each group's flange friction: its trajectory is run again
    /// at each of these factors on its route's flange friction (its own,
    /// 1, is always among them) in the same lockstep batches, and the
    /// factor between them that fits its inspections best is fitted with
    /// its 80 % interval; the forecast then runs the group on that
    /// friction. Two or more, comma-separated, e.g. 0.5,0.75.
    #[arg(long, value_name = "F,F,…", value_delimiter = ',')]
    flange_mu_factors: Vec<f64>,
    /// Also plot every calibrated group's gauges against km with its
    /// inspections, its calibrated trajectory and its P10–P90, in
    /// OUTPUT_DIR/plots (SVG and PNG).
    #[arg(long)]
    plots: bool,
    /// Plot this wheelset too (its own inspections, factor and band); repeatable.
    #[arg(long = "plot-wheelset", value_name = "ID", requires = "plots")]
    plot_wheelsets: Vec<String>,
    /// No progress and no report on standard output; errors only.
    #[arg(long)]
    quiet: bool,
}

pub fn run(args: CalibrateArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    // Everything is read and checked before anything runs or is written.
    let fleet = load_fleet(args.fleet.as_ref())?;
    let history = match (&args.measurements, &args.fleet) {
        (Some(path), _) => MeasurementHistory::read(path, &fleet)?,
        (None, None) => MeasurementHistory::demo(&fleet)?,
        (None, Some(_)) => anyhow::bail!(
            "--measurements FILE: needed with --fleet (the built-in history is the demo fleet's)"
        ),
    };
    let plotted: Vec<usize> = args
        .plot_wheelsets
        .iter()
        .map(|id| {
            fleet
                .wheelsets
                .iter()
                .position(|w| &w.id == id)
                .ok_or_else(|| {
                    anyhow::anyhow!(
                        "--plot-wheelset {id}: not in fleet `{}`'s wheelset list",
                        fleet.name
                    )
                })
        })
        .collect::<anyhow::Result<_>>()?;
    let noise = noise(&args)?;
    let flange_mu_factors = flange_mu_factors(&fleet, &args.flange_mu_factors)?;
    let backend = select(args.backend)?;
    let mut params = ForecastParameters {
        cache: args.cache.cache(),
        flange_mu_factors,
        ..ForecastParameters::default()
    };
    params.loop_params = args.numerics.apply(params.loop_params)?;
    let show = if args.quiet {
        Show::Quiet
    } else {
        Show::Progress
    };
    // The fleet's trajectories (from the cache where a forecast kept them), then the fits.
    let forecast = run_forecast(&fleet, &params, backend.as_ref(), show)?;
    let c = calibrate(&fleet, &history, &forecast, &noise)?;
    let figures = match args.plots {
        true => figures(&fleet, &history, &forecast, &c, &plotted)?,
        false => Vec::new(),
    };
    // The report and the calibration file.
    std::fs::create_dir_all(&args.output_dir)
        .with_context(|| format!("creating {}", args.output_dir.display()))?;
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let mut inputs = fleet.input_hashes();
    inputs.extend(
        history
            .inputs
            .iter()
            .map(|i| (i.name.clone(), i.sha256.clone())),
    );
    let meta = RunMetadata::new(&backend.name(), &command, &inputs);
    let report = railwear::export::calibration::markdown(&fleet, &history, &c);
    let mut written = Vec::new();
    for table in [
        railwear::export::calibration::factors(&fleet, &c),
        railwear::export::calibration::held_out(&fleet, &history, &c),
    ] {
        written.extend(write_table(&table, &args.output_dir, args.format, &meta)?);
    }
    let md = args.output_dir.join("calibration.md");
    railwear::files::write_atomically(&md, report.as_bytes())?;
    let file = args
        .output
        .clone()
        .unwrap_or_else(|| args.output_dir.join("calibration.toml"));
    railwear::files::write_atomically(&file, c.file(&fleet, &history).to_toml().as_bytes())?;
    if !figures.is_empty() {
        written.extend(super::plot::write_standard(
            &figures,
            &args.output_dir.join("plots"),
        )?);
    }
    if !args.quiet {
        print!("{report}");
        println!(
            "\n{} trajectories ({} read from the cache), {} passes, in {:.0} s",
            forecast.trajectories.len(),
            forecast.cached,
            super::grouped(forecast.passes as f64),
            started.elapsed().as_secs_f64()
        );
        println!(
            "written: {}, {}, {}",
            file.display(),
            md.display(),
            super::forecast::exports_line(args.format, &written)
        );
    }
    Ok(())
}

/// The shape trajectories' factors on the routes' flange friction: each
/// allowed on every route of the fleet's wheelsets, none repeated, 1 left
/// out (the group's own trajectory is that one), two or more; refused on
/// a fleet whose calibration already moved its flange friction.
fn flange_mu_factors(fleet: &Fleet, asked: &[f64]) -> anyhow::Result<Vec<f64>> {
    if !asked.is_empty() && !fleet.flange_mu_factors.is_empty() {
        anyhow::bail!(
            "--flange-mu-factors: fleet `{}` already runs on a calibration's flange friction ({}); calibrate it without that calibration",
            fleet.name,
            fleet
                .calibration
                .as_deref()
                .unwrap_or("its calibration file")
        );
    }
    let used: Vec<usize> = (0..fleet.routes.len())
        .filter(|&r| fleet.wheelsets.iter().any(|w| w.route == r))
        .collect();
    let mut out: Vec<f64> = Vec::new();
    for &f in asked {
        for &r in &used {
            if let Err(m) = fleet.check_flange_mu_factor(r, f) {
                anyhow::bail!("--flange-mu-factors: {m}");
            }
        }
        if out.contains(&f) {
            anyhow::bail!("--flange-mu-factors: {f} is given twice; expected distinct factors");
        }
        if f != 1.0 {
            out.push(f);
        }
    }
    if out.len() == 1 {
        anyhow::bail!(
            "--flange-mu-factors: {}; expected two factors or more besides 1 (the surrogate's error estimate needs three trajectories)",
            out[0]
        );
    }
    Ok(out)
}

/// The gauges' noise of the options, each checked [m].
fn noise(args: &CalibrateArgs) -> anyhow::Result<GaugeNoise> {
    for (flag, v) in [
        ("--noise-sd-mm", args.noise_sd_mm),
        ("--noise-sh-mm", args.noise_sh_mm),
        ("--noise-qr-mm", args.noise_qr_mm),
    ] {
        anyhow::ensure!(
            v > 0.0 && v <= 5.0,
            "{flag} {v}: expected above 0 and at most 5 mm (one standard deviation of the gauge)"
        );
    }
    Ok(GaugeNoise {
        sd: args.noise_sd_mm * 1e-3,
        sh: args.noise_sh_mm * 1e-3,
        qr: args.noise_qr_mm * 1e-3,
    })
}

/// The calibration's figures: every group's, then each wheelset's of
/// `plotted` (a wheelset without inspections is plotted on its group's factor).
fn figures(
    fleet: &railwear::fleet::inputs::Fleet,
    history: &MeasurementHistory,
    forecast: &railwear::fleet::forecast::FleetForecast,
    c: &railwear::fleet::calibration::Calibration,
    plotted: &[usize],
) -> anyhow::Result<Vec<railwear::plot::Figure>> {
    use railwear::plot::calibration;
    let mut figures = Vec::new();
    for (g, group) in c.groups.iter().enumerate() {
        let t = &forecast.trajectories[group.trajectory];
        figures.push(calibration(fleet, history, c, t, g, None));
    }
    for &w in plotted {
        let trajectory = forecast.wheelsets[w].group_trajectory;
        let Some(g) = c.groups.iter().position(|g| g.trajectory == trajectory) else {
            anyhow::bail!(
                "--plot-wheelset {}: its group `{}` has no inspections to plot",
                fleet.wheelsets[w].id,
                forecast.trajectories[trajectory].id
            );
        };
        let t = &forecast.trajectories[trajectory];
        figures.push(calibration(fleet, history, c, t, g, Some(w)));
    }
    Ok(figures)
}
