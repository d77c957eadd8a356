//! Argument definitions and dispatch of the CLI's commands.

mod bearing;
mod bench;
mod compare;
mod contact;
mod forecast;
mod merge;
mod pass;
mod plot;
mod profile;
mod stability;
mod validate;
mod wear;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::Path;

/// Railway wheel and rail wear engine.
#[derive(Debug, Parser)]
#[command(name = "railwear", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Every wheelset of a fleet (the built-in demo by default): reprofiling dates, the maintenance plan, rail wear; Parquet or CSV exports.
    Forecast(forecast::ForecastArgs),
    /// One fleet under several scenarios (friction management, speeds, vehicles) in one batch: change in reprofiling interval, reprofilings per year and rail life.
    Compare(compare::CompareArgs),
    /// The partitions of a sharded forecast (`forecast --shard k/n`) merged into the files of one unsharded run.
    Merge(merge::MergeArgs),
    /// The columns of every file `forecast` writes (and a shard's `rail_shares`), with types and units.
    Schema,
    /// Wheel and rail profiles: export, measure.
    #[command(subcommand)]
    Profile(profile::ProfileCommand),
    /// Contact mechanics: contact tables, equivalent conicity, creep forces.
    #[command(subcommand)]
    Contact(contact::ContactCommand),
    /// One vehicle through one curve: wheel loads, forces, wear numbers, safety margins (JSON).
    Pass(pass::PassArgs),
    /// Plots of a forecast's exports: gauges against km with the limits, worn profiles, the plan per month, rail side wear (SVG, PNG).
    Plot(plot::PlotArgs),
    /// Hunting stability on straight track: modes, linear and (--nonlinear) nonlinear critical speed (JSON).
    Stability(stability::StabilityArgs),
    /// Wheel profile evolution on a route until reprofiling is due; rail wear per MGT.
    Wear(wear::WearArgs),
    /// Resistive torque of an axlebox bearing over speed (lubricants-2022's tapered-roller model), CSV.
    Bearing(bearing::BearingArgs),
    /// Every validation case against its published value: a Markdown table, and Parquet with --output-dir.
    Validate(validate::ValidateArgs),
    /// Throughput of a workload (passes per second, contact evaluations per second).
    Bench(bench::BenchArgs),
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Forecast(args) => forecast::run(args),
        Command::Merge(args) => merge::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Schema => {
            use railwear::export::{forecast, schema_markdown};
            print!("{}", schema_markdown(&forecast::ALL));
            println!("A shard (`forecast --shard k/n`) writes `rail_shares` instead of `rails`:\n");
            print!("{}", schema_markdown(&[&forecast::RAIL_SHARES]));
            Ok(())
        }
        Command::Profile(cmd) => profile::run(cmd),
        Command::Contact(cmd) => contact::run(cmd),
        Command::Pass(args) => pass::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Stability(args) => stability::run(args),
        Command::Wear(args) => wear::run(args),
        Command::Bearing(args) => bearing::run(args),
        Command::Validate(args) => validate::run(args),
        Command::Bench(args) => bench::run(args),
    }
}

/// Writes `text` to `path`, or to standard output when no path is given.
fn emit(text: &str, path: Option<&Path>) -> anyhow::Result<()> {
    use anyhow::Context;
    match path {
        Some(p) => std::fs::write(p, text).with_context(|| format!("writing {}", p.display())),
        None => {
            std::io::stdout()
                .lock()
                .write_all(text.as_bytes())
                .context("writing to standard output")?;
            Ok(())
        }
    }
}

/// The fleet the options name: a fleet file, or the built-in demo.
fn load_fleet(path: Option<&std::path::PathBuf>) -> anyhow::Result<railwear::fleet::inputs::Fleet> {
    use railwear::fleet::inputs::Fleet;
    Ok(match path {
        Some(p) => Fleet::from_file(p)?,
        None => Fleet::demo()?,
    })
}

/// Thousands separated by a space, as maintenance reports print distances.
pub(crate) fn grouped(x: f64) -> String {
    let digits = format!("{:.0}", x.max(0.0));
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}
