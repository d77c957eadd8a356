//! `railwear bearing`: the resistive torque of an axlebox bearing over speed (lubricants-2022 §4.6).

use super::emit;
use anyhow::Context;
use clap::Args;
use railwear::vehicle::Vehicle;
use railwear::vehicle::bearing::{Bearing, BearingLoad};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct BearingArgs {
    /// Wagon speeds [km/h], comma separated.
    #[arg(long, value_delimiter = ',', num_args = 1.., required = true)]
    speed_kmh: Vec<f64>,
    /// Vertical wheel load on the bearing F_z [kN].
    #[arg(long)]
    load_kn: f64,
    /// Lateral wheel force, the bearing's axial force F_a [kN].
    #[arg(long, default_value_t = 0.0)]
    lateral_kn: f64,
    /// Longitudinal (circumferential) wheel force T_x [kN].
    #[arg(long, default_value_t = 0.0)]
    longitudinal_kn: f64,
    /// Static axlebox load G, the least radial load rated [kN] (0: none).
    #[arg(long, default_value_t = 0.0)]
    static_axlebox_kn: f64,
    /// Wheel diameter [mm] (with --vehicle: the vehicle's).
    #[arg(long, default_value_t = 920.0)]
    wheel_diameter_mm: f64,
    /// Built-in vehicle whose bearing and wheels to use (default: lubricants-2022's
    /// tapered-roller unit and --wheel-diameter-mm).
    #[arg(long, conflicts_with = "vehicle_file")]
    vehicle: Option<String>,
    /// Vehicle file (TOML) whose `[bearing]` and wheels to use.
    #[arg(long)]
    vehicle_file: Option<PathBuf>,
    /// Output CSV (standard output if absent).
    #[arg(long)]
    output: Option<PathBuf>,
}

pub fn run(args: BearingArgs) -> anyhow::Result<()> {
    let vehicle = match (&args.vehicle, &args.vehicle_file) {
        (Some(name), _) => Some(Vehicle::built_in(name)?),
        (None, Some(file)) => Some(Vehicle::from_file(file)?),
        (None, None) => None,
    };
    let (bearing, radius) = match vehicle {
        Some(v) => (v.bearing, v.wheel_radius),
        None => {
            anyhow::ensure!(
                (200.0..=1400.0).contains(&args.wheel_diameter_mm),
                "--wheel-diameter-mm {}: expected 200 to 1400 mm",
                args.wheel_diameter_mm
            );
            (Bearing::default(), 0.5e-3 * args.wheel_diameter_mm)
        }
    };
    let load = BearingLoad {
        vertical: args.load_kn * 1e3,
        longitudinal: args.longitudinal_kn * 1e3,
        lateral: args.lateral_kn * 1e3,
        static_axlebox: args.static_axlebox_kn * 1e3,
    };
    let mut out = String::from(
        "speed_kmh,speed_rpm,rolling_nm,sliding_nm,seal_nm,drag_nm,total_nm,power_w,resistance_n\n",
    );
    for &v in &args.speed_kmh {
        anyhow::ensure!(
            v.is_finite() && (0.0..=500.0).contains(&v),
            "--speed-kmh {v}: expected 0 to 500 km/h"
        );
        let t = bearing
            .torque(v / 3.6 / radius, &load)
            .with_context(|| format!("speed {v} km/h"))?;
        out.push_str(&format!(
            "{v},{:.2},{:.4},{:.4},{:.4},{:.4},{:.4},{:.2},{:.3}\n",
            t.speed_rpm,
            t.rolling_nm,
            t.sliding_nm,
            t.seal_nm,
            t.drag_nm,
            t.total_nm,
            t.power(),
            t.total_nm / radius
        ));
    }
    emit(&out, args.output.as_deref())
}
