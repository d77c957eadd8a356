//! `railwear forecast`: every wheelset of a fleet (the built-in demo by
//! default), its reprofiling dates and the maintenance plan, the rails of
//! every curve; Parquet (or CSV) exports and a readable summary.

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use railwear::backend::{Backend, BackendChoice, select};
use railwear::export::{Format, RunMetadata, table_path};
use railwear::fleet::cache::TrajectoryCache;
use railwear::fleet::checkpoint::Checkpoint;
use railwear::fleet::forecast::{EventKind, FleetForecast, ForecastParameters, Progress, forecast};
use railwear::fleet::inputs::Fleet;
use railwear::fleet::wear_loop::{Members, Spread};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use super::settings::LoopSettingsArgs;
use super::{grouped, load_fleet};

/// Options of `railwear forecast`.
#[derive(Debug, Args)]
pub struct ForecastArgs {
    /// Fleet file (TOML); without it, the built-in demo fleet.
    #[arg(long)]
    fleet: Option<PathBuf>,
    /// Folder for the exports (created if missing).
    #[arg(long, default_value = "railwear-out")]
    output_dir: PathBuf,
    /// Where the passes run.
    #[arg(long, value_enum, default_value = "auto")]
    backend: BackendChoice,
    /// File format of the exports.
    #[arg(long, value_enum, default_value = "parquet")]
    format: Format,
    #[command(flatten)]
    numerics: LoopSettingsArgs,
    /// Run N members of every trajectory in the same lockstep batches:
    /// member 0 as without members, member i with the largest step scaled
    /// by 1 + 0.001·i, the sign alternating (the loop's numerical spread);
    /// the summary and the `evolution` and `wheelsets` exports give their
    /// spread (min / median / max, P10 / P50 / P90 from 10 members).
    #[arg(long, default_value_t = 1)]
    members: usize,
    /// Members 1… also run on their own realisation of every section's
    /// random irregularities (the spread of a route known by its track class).
    #[arg(long)]
    member_seeds: bool,
    /// Reprofile, too, when a wheelset's linear critical speed falls below
    /// its route's line speed times this factor (e.g. 1.1); overrides the fleet's limits file [-].
    #[arg(long)]
    critical_speed_factor: Option<f64>,
    /// Run only shard K of N (e.g. 3/8, from 1): a fixed part of the
    /// fleet's trajectories, balanced by cost, written as Parquet partitions
    /// OUTPUT_DIR/TABLE/shard=K/part.parquet for `railwear merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<railwear::fleet::shard::Shard>,
    /// Checkpoint every trajectory after each wear step in this folder
    /// (it must hold no other run's checkpoints), so that a killed run can go on with --resume.
    #[arg(long, value_name = "DIR")]
    state_dir: Option<PathBuf>,
    /// Continue the run checkpointed in --state-dir: the same outputs as an uninterrupted run.
    #[arg(long, requires = "state_dir")]
    resume: bool,
    /// Keep finished trajectories in this folder and read them back on a
    /// rerun whose physics is the same (a new wheelset list takes seconds);
    /// default: the user's cache folder (`~/.cache/railwear`).
    #[arg(long, value_name = "DIR", conflicts_with = "no_cache")]
    cache_dir: Option<PathBuf>,
    /// Neither read nor keep cached trajectories.
    #[arg(long)]
    no_cache: bool,
    /// Also write the standard plots (every trajectory's gauges and worn
    /// profiles, the plan per month, rail side wear) in OUTPUT_DIR/plots, SVG and PNG.
    #[arg(long, conflicts_with = "shard")]
    plots: bool,
    /// No progress and no summary; errors only.
    #[arg(long)]
    quiet: bool,
}

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Show {
    /// A bar with ETA on a terminal, plain lines otherwise.
    Progress,
    /// Nothing.
    Quiet,
}

/// Runs the forecast of `fleet` on `backend`, showing progress on standard error.
pub fn run_forecast(
    fleet: &Fleet,
    params: &ForecastParameters,
    backend: &dyn Backend,
    show: Show,
) -> anyhow::Result<FleetForecast> {
    let started = Instant::now();
    let bar = (show == Show::Progress && std::io::stderr().is_terminal()).then(|| {
        let bar = ProgressBar::new(1000);
        bar.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {percent:>3}% ETA {eta} {msg}",
            )
            .expect("a valid template")
            .progress_chars("=> "),
        );
        bar
    });
    let mut last_line = Instant::now();
    let describe = |p: &Progress| {
        format!(
            "step {}: {}/{} trajectories running, {} passes",
            p.step, p.running, p.trajectories, p.passes
        )
    };
    let result = forecast(fleet, params, backend, |p| {
        if let Some(bar) = &bar {
            bar.set_position((p.done * 1000.0) as u64);
            bar.set_message(describe(p));
        } else if show == Show::Progress
            && (last_line.elapsed() >= Duration::from_secs(5) || p.running == 0)
        {
            last_line = Instant::now();
            eprintln!(
                "{:>6.1} s  {:>3.0} %  {}",
                started.elapsed().as_secs_f64(),
                p.done * 100.0,
                describe(p)
            );
        }
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    Ok(result?)
}

pub fn run(args: ForecastArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    // Everything is read and checked before anything is written.
    let mut fleet = load_fleet(args.fleet.as_ref())?;
    if let Some(f) = args.critical_speed_factor {
        anyhow::ensure!(
            (0.5..=3.0).contains(&f),
            "--critical-speed-factor {f}: expected 0.5 to 3 (the line speed's multiple)"
        );
        fleet.limits.critical_speed_factor = Some(f);
    }
    anyhow::ensure!(
        args.shard.is_none() || args.format == Format::Parquet,
        "--shard writes Parquet partitions; leave out --format csv (`railwear merge --format csv` writes the merged tables as CSV)"
    );
    let backend = select(args.backend)?;
    let mut params = ForecastParameters {
        shard: args.shard,
        checkpoint: args.state_dir.clone().map(|dir| Checkpoint {
            dir,
            resume: args.resume,
        }),
        members: Members::checked(args.members, args.member_seeds)?,
        cache: match (&args.cache_dir, args.no_cache) {
            (_, true) => None,
            (Some(dir), false) => Some(TrajectoryCache { dir: dir.clone() }),
            (None, false) => TrajectoryCache::user_dir().map(|dir| TrajectoryCache { dir }),
        },
        ..ForecastParameters::default()
    };
    params.loop_params = args.numerics.apply(params.loop_params)?;
    let show = if args.quiet {
        Show::Quiet
    } else {
        Show::Progress
    };
    let result = run_forecast(&fleet, &params, backend.as_ref(), show)?;
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let inputs = fleet.input_hashes();
    let meta = RunMetadata::new(&backend.name(), &command, &inputs);
    std::fs::create_dir_all(&args.output_dir)
        .with_context(|| format!("creating {}", args.output_dir.display()))?;
    let written = match args.shard {
        Some(shard) => {
            railwear::export::shard::write(&fleet, &result, &args.output_dir, shard, &meta)?
        }
        None => {
            // Streamed: a few thousand rows per table in memory, whatever the fleet.
            let mut written = railwear::export::forecast::stream(
                &fleet,
                &result,
                false,
                args.format,
                &meta,
                |schema| Ok(table_path(&args.output_dir, schema, args.format)),
            )?;
            if args.plots {
                // The plots take the tables whole (docs/guide/plots.md).
                let tables = railwear::export::forecast::tables(&fleet, &result)?;
                written.extend(super::plot::standard(
                    &fleet,
                    &tables,
                    &args.output_dir.join("plots"),
                )?);
            }
            written
        }
    };
    if !args.quiet {
        if args.resume {
            println!(
                "resumed from {}: {} trajectories, {} wear steps restored from their checkpoints",
                args.state_dir
                    .as_deref()
                    .unwrap_or(std::path::Path::new(""))
                    .display(),
                result.restored.0,
                result.restored.1
            );
        }
        if result.cached > 0 {
            println!(
                "{} of the run's trajectories and members read from the cache {}",
                result.cached,
                params
                    .cache
                    .as_ref()
                    .map_or(String::new(), |c| c.dir.display().to_string())
            );
        }
        if result.resumed > 0 {
            println!(
                "{} of the run's trajectories and members gone on from cache entries that stop short of this run",
                result.resumed
            );
        }
        for note in &result.cache_notes {
            println!("warning: {note}");
        }
        if let Some(shard) = args.shard {
            println!(
                "shard {shard}: {} of the fleet's wheelsets; its rails go to `railwear merge` as rail_shares",
                result.wheelsets.len()
            );
        }
        print!(
            "{}",
            summary(
                &fleet,
                &result,
                &backend.name(),
                started.elapsed().as_secs_f64()
            )
        );
        println!("{}", exports_line(args.format, &written));
    }
    Ok(())
}

/// The line naming the files written (metadata files left out).
pub fn exports_line(format: Format, written: &[PathBuf]) -> String {
    format!(
        "exports ({}): {}",
        format.extension(),
        written
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e != "json"))
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The readable summary of a forecast: the fleet and the run, the events
/// per quarter, the ten earliest, the next events by criterion, the rail
/// sections due, the stopped trajectories and the derailment warnings.
pub fn summary(fleet: &Fleet, f: &FleetForecast, backend: &str, seconds: f64) -> String {
    let mut out = String::new();
    let measured = f
        .trajectories
        .iter()
        .filter(|t| t.start != railwear::fleet::forecast::Start::Design)
        .count();
    out += &format!(
        "fleet `{}`: {} wheelsets, {} vehicle types, {} routes; from {} over {} years\n",
        fleet.name,
        grouped(fleet.wheelsets.len() as f64),
        fleet.vehicle_types.len(),
        fleet.routes.len(),
        fleet.start_date,
        fleet.horizon_years
    );
    out += &format!(
        "{} trajectories ({} shared, {} from measured profiles), {} lockstep wear steps, {} passes on {backend} in {seconds:.0} s\n",
        f.trajectories.len(),
        f.trajectories.len() - measured,
        measured,
        f.lockstep_steps,
        grouped(f.passes as f64),
    );
    out += &per_quarter(f);
    out += &earliest(fleet, f);
    out += &by_criterion(f);
    out += &rails_due(fleet, f);
    out += &member_spreads(f);
    for t in f.trajectories.iter().filter(|t| t.stopped.is_some()) {
        out += &format!(
            "trajectory {} {}; its wheelsets have no forecast beyond it\n",
            t.id,
            t.stopped.as_deref().unwrap_or_default()
        );
    }
    let warnings: usize = f.trajectories.iter().map(|t| t.warnings.len()).sum();
    if warnings > 0 {
        out += &format!(
            "{warnings} derailment warnings in passes (see `railwear wear` for a trajectory's)\n"
        );
    }
    out
}

/// Events per quarter over the horizon, four quarters a line.
fn per_quarter(f: &FleetForecast) -> String {
    use chrono::Datelike;
    let mut quarters: BTreeMap<(i32, u32), (usize, usize)> = BTreeMap::new();
    for w in &f.wheelsets {
        for e in &w.events {
            let q = quarters
                .entry((e.date.year(), (e.date.month() - 1) / 3 + 1))
                .or_default();
            match e.kind {
                EventKind::Reprofile => q.0 += 1,
                EventKind::Replace => q.1 += 1,
            }
        }
    }
    let mut out = String::from("\nwheelsets due per quarter (reprofile / replace):\n");
    let mut line = String::new();
    for (i, ((y, q), (r, x))) in quarters.iter().enumerate() {
        line += &format!("  {y}-Q{q} {r:>4} / {x:<3}");
        if i % 4 == 3 {
            out += line.trim_end();
            out += "\n";
            line.clear();
        }
    }
    if !line.is_empty() {
        out += line.trim_end();
        out += "\n";
    }
    if quarters.is_empty() {
        out += "  none within the horizon\n";
    }
    out
}

/// The ten wheelsets due first.
fn earliest(fleet: &Fleet, f: &FleetForecast) -> String {
    let mut next: Vec<_> = f
        .wheelsets
        .iter()
        .filter_map(|w| w.next.as_ref().map(|e| (w, e)))
        .collect();
    next.sort_by(|a, b| a.1.years.total_cmp(&b.1.years));
    let mut out = String::from(
        "\nten earliest:\n  wheelset     vehicle type     route        due         in km  criterion\n",
    );
    for (w, e) in next.iter().take(10) {
        let ws = &fleet.wheelsets[w.wheelset];
        out += &format!(
            "  {:<12} {:<16} {:<12} {}  {:>8}  {} ({} wheel){}\n",
            ws.id,
            fleet.vehicle_types[ws.vehicle_type].name,
            fleet.routes[ws.route].name,
            e.date,
            grouped(e.distance_from_start / 1e3),
            e.criterion,
            if e.side == 0 { "left" } else { "right" },
            if w.overdue { ", overdue" } else { "" }
        );
    }
    out
}

/// Counts by criterion of each wheelset's next event within the horizon.
fn by_criterion(f: &FleetForecast) -> String {
    let mut by: BTreeMap<String, usize> = BTreeMap::new();
    for w in &f.wheelsets {
        let key = match w.events.first() {
            Some(e) => e.criterion.clone(),
            None => "none within the horizon".into(),
        };
        *by.entry(key).or_default() += 1;
    }
    let mut out = String::from("\nnext event by criterion:");
    for (k, n) in &by {
        out += &format!("  {k}: {n};");
    }
    out.pop();
    out += "\n";
    out
}

/// Each trajectory's members: their first limits' spread and criteria
/// (nothing without members).
fn member_spreads(f: &FleetForecast) -> String {
    let Some(n) = f.trajectories.first().map(|t| t.members.len() + 1) else {
        return String::new();
    };
    if n < 2 {
        return String::new();
    }
    let names = Spread::of(&vec![None; n]).names();
    let mut out = format!(
        "
first limit of each trajectory's {n} members ({} / {} / {} km; criteria):
",
        names[0], names[1], names[2]
    );
    for t in &f.trajectories {
        let forecasts: Vec<_> = (0..n).map(|m| t.member(m).forecast).collect();
        let km: Vec<Option<f64>> = forecasts
            .iter()
            .map(|f| f.as_ref().map(|f| f.distance / 1e3))
            .collect();
        let mut criteria: BTreeMap<&str, usize> = BTreeMap::new();
        for f in &forecasts {
            *criteria
                .entry(f.as_ref().map_or("none", |f| f.description.as_str()))
                .or_default() += 1;
        }
        let stat = |v: Option<f64>| v.map_or("beyond".to_string(), grouped);
        let [a, b, c] = Spread::of(&km).values.map(stat);
        out += &format!(
            "  {:<34} {a} / {b} / {c}; {}\n",
            t.id,
            criteria
                .iter()
                .map(|(c, k)| format!("{c} ({k})"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    out
}

/// The rail sections that reach their side-wear limit within the horizon.
fn rails_due(fleet: &Fleet, f: &FleetForecast) -> String {
    let horizon_end = railwear::fleet::forecast::date_after(fleet.start_date, fleet.horizon_years);
    let due: Vec<_> = f
        .rails
        .iter()
        .filter(|r| {
            r.limit_date
                .zip(horizon_end)
                .is_some_and(|(d, end)| d <= end)
        })
        .collect();
    let mut out = format!(
        "\nrail sections due within the horizon (side wear 10 mm): {} of {}\n",
        due.len(),
        f.rails.len()
    );
    for r in due {
        let w = &r.wear;
        out += &format!(
            "  {:<12} {:<10} side wear {:.3} mm/MGT, limit after {:.0} MGT, on {}\n",
            fleet.routes[r.route].name,
            w.section,
            w.side_wear_per_mgt[0].max(w.side_wear_per_mgt[1]) * 1e3,
            w.mgt_to_limit,
            r.limit_date.map_or(String::new(), |d| d.to_string())
        );
    }
    out
}
