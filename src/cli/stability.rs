//! `railwear stability`: hunting stability of a vehicle on straight track
//! — the linearised model's modes and linear critical speed with the
//! equivalent conicity of its wheels (new or a measured worn profile), and
//! with `--nonlinear` lubricants-2022's time-domain procedure as one batch on the backend.

use super::emit;
use super::pass::{RailArgs, VehicleArgs};
use super::profile::{DEFAULT_SMOOTHING_MM, builtin_wheel, measured};
use anyhow::Context;
use clap::Args;
use railwear::backend::{BackendChoice, PassBatch, select};
use railwear::contact::geometry::Wheelset;
use railwear::pass::PassContact;
use railwear::profile::ProfileKind;
use railwear::stability::nonlinear::{Hunting, HuntingParameters};
use railwear::stability::{LinearContact, LinearVehicle};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct StabilityArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    #[command(flatten)]
    rails: RailArgs,
    /// Measured (worn) wheel profile on every wheel (CSV y_mm,z_mm); default: the vehicle's new profile.
    #[arg(long)]
    wheel_file: Option<PathBuf>,
    /// Amplitude of the equivalent conicity and the contact-angle secants [mm] (EN 15302: 3).
    #[arg(long, default_value_t = 3.0)]
    amplitude_mm: f64,
    /// Speeds at which to report the least-damped mode [km/h], comma separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "20,40,60,80,100,120,140,160,180,200"
    )]
    speed_kmh: Vec<f64>,
    /// Also find the nonlinear critical speed by lubricants-2022's procedure (a batch of speed × kick runs).
    #[arg(long)]
    nonlinear: bool,
    /// Kick amplitudes of the nonlinear runs [mm], comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5,6,7")]
    kicks_mm: Vec<f64>,
    /// Highest and lowest speed of the nonlinear runs [m/s], and the step, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "50,10,1")]
    speeds_m_per_s: Vec<f64>,
    /// Bifurcation table CSV of the nonlinear runs (one row per speed, one column per kick).
    #[arg(long)]
    table: Option<PathBuf>,
    /// Where the nonlinear runs go.
    #[arg(long, value_enum, default_value = "auto")]
    backend: BackendChoice,
    /// JSON summary file (standard output if absent).
    #[arg(long)]
    output: Option<PathBuf>,
}

pub fn run(args: StabilityArgs) -> anyhow::Result<()> {
    let vehicle = args.vehicle.load()?;
    let track = args.rails.track()?;
    let wheel = match &args.wheel_file {
        Some(f) => measured(f, ProfileKind::Wheel, DEFAULT_SMOOTHING_MM)?,
        None => builtin_wheel(&vehicle.wheel_profile)?,
    };
    let ws = Wheelset::symmetric(wheel, vehicle.flange_back_spacing, vehicle.wheel_radius);
    let contact = PassContact::build(&ws, &track)?;
    let linear = LinearContact::from_contact(
        &contact,
        vehicle.static_wheel_load(),
        args.amplitude_mm * 1e-3,
    )?;
    let model = LinearVehicle::new(&vehicle, linear)?;
    let critical = model.critical_speed(1.0, 150.0, 0.5)?;
    let mut modes = Vec::new();
    for &kmh in &args.speed_kmh {
        let least = model
            .modes(kmh / 3.6)
            .with_context(|| format!("modes at {kmh} km/h"))?
            .into_iter()
            .find(|m| m.angular_frequency > 1e-6)
            .context("no oscillatory mode")?;
        modes.push(serde_json::json!({
            "speed_kmh": kmh,
            "damping_ratio": least.damping_ratio,
            "frequency_hz": least.angular_frequency / std::f64::consts::TAU,
            "wavelength_m": least.wavelength,
        }));
    }
    let mut out = serde_json::json!({
        "vehicle": vehicle.name,
        "amplitude_mm": args.amplitude_mm,
        "equivalent_conicity": linear.conicity,
        "contact_half_distance_m": linear.half_distance,
        "rolling_radius_m": linear.rolling_radius,
        "f11_mn": linear.f11 * 1e-6,
        "f22_mn": linear.f22 * 1e-6,
        "gravitational_stiffness_mn_per_m": linear.gravitational_stiffness * 1e-6,
        "linear_critical_speed_kmh": critical.map(|v| v * 3.6),
        "least_damped_modes": modes,
    });
    if args.nonlinear {
        anyhow::ensure!(
            args.speeds_m_per_s.len() == 3,
            "--speeds-m-per-s takes the highest speed, the lowest and the step, as `50,10,1`"
        );
        let hunting = Hunting::new(HuntingParameters {
            top_speed: args.speeds_m_per_s[0],
            lowest_speed: args.speeds_m_per_s[1],
            speed_step: args.speeds_m_per_s[2],
            kicks: args.kicks_mm.iter().map(|k| k * 1e-3).collect(),
            ..HuntingParameters::default()
        })?;
        let setups = hunting.setups(&vehicle, &contact);
        let jobs = hunting.jobs(&setups, &vehicle)?;
        let backend = select(args.backend)?;
        eprintln!(
            "stability: {} runs ({} speeds × {} kicks) on {}",
            jobs.len(),
            hunting.speeds().len(),
            args.kicks_mm.len(),
            backend.name()
        );
        let results = backend.integrate_pass(&PassBatch { passes: jobs })?;
        let table = hunting.table(&results)?;
        if let Some(path) = &args.table {
            emit(&table.csv(), Some(path))?;
        }
        out["nonlinear_critical_speed_kmh"] = table.critical_speed().map(|v| v * 3.6).into();
        out["backend"] = backend.name().into();
    }
    let json = serde_json::to_string_pretty(&out).context("writing the summary")?;
    emit(&(json + "\n"), args.output.as_deref())
}
