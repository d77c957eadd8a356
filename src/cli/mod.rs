//! Argument definitions and dispatch of the CLI's commands.

mod bearing;
mod bench;
mod calibrate;
mod compare;
mod contact;
mod forecast;
mod merge;
mod pass;
mod plot;
mod profile;
mod rails;
mod settings;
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
    /// Wear-rate factors per trajectory group and per wheelset fitted to the fleet's measured gauges (a measurement history): a report and the calibration file a forecast reads.
    Calibrate(calibrate::CalibrateArgs),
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
    /// A route's rails worn section by section by one wheelset type's traffic until renewed; the wheels again on worn rails (--wheels-at-mgt).
    Rails(rails::RailsArgs),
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
        Command::Calibrate(args) => calibrate::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Schema => {
            print!("{}", railwear::export::schema_page());
            Ok(())
        }
        Command::Profile(cmd) => profile::run(cmd),
        Command::Contact(cmd) => contact::run(cmd),
        Command::Pass(args) => pass::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Stability(args) => stability::run(args),
        Command::Wear(args) => wear::run(args),
        Command::Rails(args) => rails::run(args),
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

#[cfg(test)]
mod tests {
    //! Every `railwear …` command line the README and `docs/` show is one
    //! the CLI takes, so that a renamed flag or command fails the suite.

    use super::Cli;
    use clap::Parser;
    use std::path::{Path, PathBuf};

    /// The Markdown files a user reads: the README and everything under `docs/`.
    fn pages() -> Vec<PathBuf> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut out = vec![root.join("README.md")];
        let mut dirs = vec![root.join("docs")];
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(&dir).expect("docs/ is readable") {
                let path = entry.expect("a folder entry").path();
                if path.is_dir() {
                    dirs.push(path);
                } else if path.extension().is_some_and(|e| e == "md") {
                    out.push(path);
                }
            }
        }
        out.sort();
        out
    }

    /// A shell line split into words (single and double quotes kept
    /// together), up to a comment, a pipe, a redirection or a second command.
    fn words(line: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut word = String::new();
        let mut quote: Option<char> = None;
        let mut any = false;
        for c in line.chars() {
            match (quote, c) {
                (Some(q), c) if c == q => quote = None,
                (Some(_), c) => word.push(c),
                (None, '\'' | '"') => {
                    quote = Some(c);
                    any = true;
                }
                (None, '#' | '|' | '>' | '<' | ';' | '&') => break,
                (None, c) if c.is_whitespace() => {
                    if any || !word.is_empty() {
                        out.push(std::mem::take(&mut word));
                        any = false;
                    }
                }
                (None, c) => word.push(c),
            }
        }
        if any || !word.is_empty() {
            out.push(word);
        }
        out
    }

    /// The command lines of one page: lines of its code blocks that run
    /// `railwear` (or `cargo run --release --`), continuations joined, and
    /// its inline code that starts with `railwear `.
    fn command_lines(text: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut in_block = false;
        let mut pending = String::new();
        for line in text.lines() {
            if line.trim_start().starts_with("```") {
                in_block = !in_block;
                continue;
            }
            if in_block {
                pending.push_str(line.trim());
                if pending.ends_with('\\') {
                    pending.pop();
                    pending.push(' ');
                    continue;
                }
                let l = std::mem::take(&mut pending);
                let l = l.strip_prefix("$ ").unwrap_or(&l);
                if let Some(rest) = l.strip_prefix("cargo run --release --") {
                    out.push(format!("railwear {rest}"));
                } else if l.starts_with("railwear ") || l == "railwear" {
                    out.push(l.to_string());
                }
            }
        }
        // Inline code, outside the blocks, may wrap across lines.
        let mut prose = String::new();
        let mut in_block = false;
        for line in text.lines() {
            if line.trim_start().starts_with("```") {
                in_block = !in_block;
            } else if !in_block {
                prose.push_str(line);
                prose.push('\n');
            }
        }
        for (i, span) in prose.split('`').enumerate() {
            let span = span.split_whitespace().collect::<Vec<_>>().join(" ");
            if i % 2 == 1 && span.starts_with("railwear ") {
                out.push(span);
            }
        }
        out
    }

    /// Whether `words` (`railwear` and subcommands, no arguments) name a command.
    fn names_a_command(words: &[String]) -> bool {
        use clap::CommandFactory;
        let mut cmd = Cli::command();
        for w in &words[1..] {
            match cmd.find_subcommand(w) {
                Some(sub) => cmd = sub.clone(),
                None => return false,
            }
        }
        true
    }

    /// Every relative link of the README and `docs/` names a file that exists.
    #[test]
    fn every_relative_link_exists() {
        let mut wrong = Vec::new();
        for page in pages() {
            let text = std::fs::read_to_string(&page).expect("a page");
            for part in text.split("](").skip(1) {
                let target = part.split(')').next().unwrap_or_default();
                let file = target.split('#').next().unwrap_or_default();
                if file.is_empty() || file.contains("://") {
                    continue;
                }
                let dir = page.parent().expect("a page's folder");
                if !dir.join(file).exists() {
                    wrong.push(format!("{}: {target}", page.display()));
                }
            }
        }
        assert!(wrong.is_empty(), "links to nothing:\n{}", wrong.join("\n"));
    }

    #[test]
    fn every_documented_command_line_parses() {
        let mut checked = 0;
        let mut wrong = Vec::new();
        for page in pages() {
            let text = std::fs::read_to_string(&page).expect("a page");
            for line in command_lines(&text) {
                checked += 1;
                let w = words(&line);
                // A command named in prose (`railwear merge`): it must exist.
                if w.iter().all(|w| !w.starts_with('-')) && !names_a_command(&w) {
                    if let Err(e) = Cli::try_parse_from(&w) {
                        wrong.push(format!("{}: `{line}`: {}", page.display(), e.kind()));
                    }
                    continue;
                }
                if w.iter().all(|w| !w.starts_with('-')) {
                    continue;
                }
                if let Err(e) = Cli::try_parse_from(&w) {
                    use clap::error::ErrorKind;
                    if !matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                        wrong.push(format!("{}: `{line}`: {}", page.display(), e.kind()));
                    }
                }
            }
        }
        println!("{checked} documented command lines parsed");
        assert!(
            checked > 50,
            "only {checked} command lines found in the README and docs/"
        );
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }
}
