//! `railwear profile …`: export a built-in or measured profile, measure a wheel.

use anyhow::{Context, bail};
use clap::{Subcommand, ValueEnum};
use railwear::profile::{Profile, ProfileKind, import, measure, rail::RailHead, s1002};
use std::path::{Path, PathBuf};

#[derive(Debug, Subcommand)]
pub enum ProfileCommand {
    /// Write a profile as `y_mm,z_mm` (wheel: y from the taping line, field
    /// side positive, z radial height above it; rail: y from the head's
    /// centre line, field side positive, z up).
    Export {
        /// A built-in wheel profile (`s1002`).
        #[arg(long, conflicts_with_all = ["rail", "file"], required_unless_present_any = ["rail", "file"])]
        wheel: Option<String>,
        /// A built-in rail head (`uic60`/`60e1`, `uic54`/`54e1`).
        #[arg(long, conflicts_with = "file")]
        rail: Option<String>,
        /// A profile file (CSV `y_mm,z_mm`).
        #[arg(long)]
        file: Option<PathBuf>,
        /// Rail inclination 1:N towards the track centre (with --rail; e.g. 20 or 40).
        #[arg(long, requires = "rail")]
        inclination: Option<f64>,
        /// What the file holds (with --file; default wheel).
        #[arg(long, value_enum, requires = "file")]
        kind: Option<Kind>,
        /// Smoothing length for a measured profile [mm] (0: the points as given).
        #[arg(long, default_value_t = DEFAULT_SMOOTHING_MM)]
        smoothing_mm: f64,
        /// Output CSV file.
        #[arg(long)]
        output: PathBuf,
    },
    /// Print the wheel's flange thickness Sd, flange height Sh and flange slope qR as `sd_mm,sh_mm,qr_mm`.
    Measure {
        /// A built-in wheel profile (`s1002`).
        #[arg(long, required_unless_present = "file", conflicts_with = "file")]
        wheel: Option<String>,
        /// A measured wheel profile (CSV `y_mm,z_mm`, y from the taping line).
        #[arg(long)]
        file: Option<PathBuf>,
        /// Smoothing length for a measured profile [mm] (0: the points as given).
        #[arg(long, default_value_t = DEFAULT_SMOOTHING_MM)]
        smoothing_mm: f64,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Kind {
    /// A wheel profile (z radial, flange tip positive).
    Wheel,
    /// A rail profile (z up).
    Rail,
}

/// Smoothing applied to measured profiles by default [mm]: removes gauge
/// noise of a few µm at 0.1 mm spacing from the curvature the contact
/// search uses, and moves Sd by about 0.01 mm.
pub const DEFAULT_SMOOTHING_MM: f64 = 1.0;

/// A measured profile from a CSV file, smoothed over `smoothing_mm`.
pub fn measured(path: &Path, kind: ProfileKind, smoothing_mm: f64) -> anyhow::Result<Profile> {
    Ok(import::read_csv(path, kind)?.smoothed(smoothing_mm * 1e-3)?)
}

/// A built-in wheel profile by name.
pub fn builtin_wheel(name: &str) -> anyhow::Result<Profile> {
    match name.to_ascii_lowercase().as_str() {
        "s1002" => Ok(s1002::s1002()),
        other => bail!(
            "unknown wheel profile `{other}`; expected `s1002` (or give a measured profile with a file option)"
        ),
    }
}

/// A built-in rail head by name, inclined 1:`inclination` (0 or none: upright).
pub fn builtin_rail(name: &str, inclination: Option<f64>) -> anyhow::Result<Profile> {
    let head = RailHead::from_name(name).with_context(|| {
        format!("unknown rail profile `{name}`; expected `uic60` (60e1) or `uic54` (54e1)")
    })?;
    Ok(head.inclined(inclination.filter(|&n| n != 0.0))?)
}

pub fn run(cmd: ProfileCommand) -> anyhow::Result<()> {
    match cmd {
        ProfileCommand::Export {
            wheel,
            rail,
            file,
            inclination,
            kind,
            smoothing_mm,
            output,
        } => {
            let profile = match (wheel, rail, file) {
                (Some(w), _, _) => builtin_wheel(&w)?,
                (None, Some(r), _) => builtin_rail(&r, inclination)?,
                (None, None, Some(f)) => {
                    let kind = match kind.unwrap_or(Kind::Wheel) {
                        Kind::Wheel => ProfileKind::Wheel,
                        Kind::Rail => ProfileKind::Rail,
                    };
                    measured(&f, kind, smoothing_mm)?
                }
                (None, None, None) => bail!("give --wheel, --rail or --file"),
            };
            import::write_csv(&profile, &output)?;
            Ok(())
        }
        ProfileCommand::Measure {
            wheel,
            file,
            smoothing_mm,
        } => {
            let profile = match (&wheel, &file) {
                (Some(w), _) => builtin_wheel(w)?,
                (None, Some(f)) => measured(f, ProfileKind::Wheel, smoothing_mm)?,
                (None, None) => bail!("give --wheel or --file"),
            };
            let m = measure::measure(&profile)?;
            super::emit(
                &format!(
                    "sd_mm,sh_mm,qr_mm\n{:.3},{:.3},{:.3}\n",
                    m.sd * 1e3,
                    m.sh * 1e3,
                    m.qr * 1e3
                ),
                None,
            )
        }
    }
}
