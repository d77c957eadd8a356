//! `railwear pass`: one vehicle through one curve, a JSON summary per wheel.

use super::emit;
use super::profile::builtin_rail;
use anyhow::Context;
use clap::{Args, ValueEnum};
use railwear::backend::{BackendChoice, PassBatch, select};
use railwear::contact::creep::{CreepMethod, PolachParameters};
use railwear::contact::fastsim::FastsimParameters;
use railwear::contact::friction::{Friction, RailCondition};
use railwear::contact::geometry::Track;
use railwear::pass::{PassParameters, PassSetup};
use railwear::track::{Direction, FraClass, JointDips, Layout};
use railwear::vehicle::Vehicle;
use std::path::PathBuf;

const VEHICLES_HELP: &str = "Built-in vehicles (datasets/vehicles/*.toml): two-axle-wagon (melnik-2020 Table 1, laden), \
single-wheelset (one wheelset in a track-guided frame), y25-swing-bolster-empty, y25-swing-bolster-loaded, \
y25-no-swing-bolster-empty, y25-no-swing-bolster-loaded (Y25-type bogie wagon, lubricants-2022 sec. 4.4), \
light-rail-motor-car (flange-thickness-curves, Tables 2-4). Track shorthand: straight, transition, arc, transition, straight; \
or a layout file with --track. Output keys carry their units (q_max_kn, wear_number_j_per_m, …).";

/// Options of `railwear pass`.
#[derive(Debug, Args)]
#[command(after_help = VEHICLES_HELP)]
pub struct PassArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Track layout file (TOML `[[section]]`s); replaces the curve shorthand.
    #[arg(long)]
    track: Option<PathBuf>,
    /// Arc radius [m].
    #[arg(long, default_value_t = 300.0)]
    radius_m: f64,
    /// Cant of the arc [mm].
    #[arg(long, default_value_t = 100.0)]
    cant_mm: f64,
    /// Arc length [m].
    #[arg(long, default_value_t = 300.0)]
    arc_m: f64,
    /// Length of each transition [m].
    #[arg(long, default_value_t = 40.0)]
    transition_m: f64,
    /// Length of the straights before and after [m].
    #[arg(long, default_value_t = 50.0)]
    straight_m: f64,
    /// Direction of the curve.
    #[arg(long, value_enum, default_value = "right")]
    direction: Turn,
    /// Speed [km/h].
    #[arg(long, default_value_t = 60.0)]
    speed_kmh: f64,
    /// Rail state, setting the tread friction when --mu is not given: dry 0.4, wet 0.2, modified 0.05.
    #[arg(long, value_enum, default_value = "dry")]
    condition: Condition,
    /// Friction coefficient of tread contact (default: from --condition).
    #[arg(long)]
    mu: Option<f64>,
    /// Friction coefficient of flange / gauge-face contact (default: --mu).
    #[arg(long)]
    flange_mu: Option<f64>,
    /// What selects the flange coefficient: each patch's contact angle, or
    /// the wheelset's shift beyond ±6 mm for all its contacts (melnik-2020 eq. 11 as written).
    #[arg(long, value_enum, default_value = "angle")]
    flange_switch: Switch,
    /// Creep law of the dynamics.
    #[arg(long, value_enum, default_value = "she")]
    creep: Law,
    /// Rail-joint dips: vertical and lateral depth [mm], friction-modifiers-mining geometry (25 m rails, 3 m / 6 m dips).
    #[arg(long, value_delimiter = ',')]
    joints_mm: Option<Vec<f64>>,
    /// Random alignment irregularities: low, medium, high (FRA classes 6, 5, 4) or fra1…fra6.
    #[arg(long)]
    irregularities: Option<String>,
    /// Seed of the random irregularities.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Time step [ms] (0.001–10); by default 2 over the fastest creep-damping
    /// rate, at most 2 ms. A run at a quarter of it shows whether a pass is converged.
    #[arg(long)]
    time_step_ms: Option<f64>,
    #[command(flatten)]
    rails: RailArgs,
    /// JSON summary file (standard output if absent).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Time series CSV, one row per step (the CPU backend records it).
    #[arg(long)]
    timeseries: Option<PathBuf>,
    /// Where the pass runs: a hardware GPU when one exists (the CPU with
    /// --timeseries), the CPU, or any GPU adapter.
    #[arg(long, value_enum, default_value = "auto")]
    backend: BackendChoice,
    /// Print the backend (and the GPU adapter and graphics API) on standard error.
    #[arg(long)]
    verbose: bool,
}

/// The vehicle: a built-in one or a file.
#[derive(Debug, Args)]
pub struct VehicleArgs {
    /// Built-in vehicle.
    #[arg(
        long,
        default_value = "two-axle-wagon",
        conflicts_with = "vehicle_file"
    )]
    vehicle: String,
    /// Vehicle file (TOML, as in datasets/vehicles/).
    #[arg(long)]
    vehicle_file: Option<PathBuf>,
}

impl VehicleArgs {
    /// The vehicle the options name.
    pub fn load(&self) -> anyhow::Result<Vehicle> {
        Ok(match &self.vehicle_file {
            Some(f) => Vehicle::from_file(f)?,
            None => Vehicle::built_in(&self.vehicle)?,
        })
    }
}

/// The rails and gauge a vehicle runs on.
#[derive(Debug, Args)]
pub struct RailArgs {
    /// Rail head.
    #[arg(long, default_value = "uic60")]
    rail: String,
    /// Rail inclination 1:N.
    #[arg(long, default_value_t = 40.0)]
    inclination: f64,
    /// Track gauge [mm].
    #[arg(long, default_value_t = 1435.0)]
    gauge_mm: f64,
}

impl RailArgs {
    /// Both rails, as the options give them.
    pub fn track(&self) -> anyhow::Result<Track> {
        let rail = builtin_rail(&self.rail, Some(self.inclination).filter(|&n| n != 0.0))?;
        Ok(Track::symmetric(rail, self.gauge_mm * 1e-3))
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Turn {
    /// Curving to the left.
    Left,
    /// Curving to the right.
    Right,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Switch {
    /// By contact angle.
    Angle,
    /// By wheelset shift (melnik-2020).
    Shift,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Condition {
    /// Dry rail, μ 0.4.
    Dry,
    /// Wet rail, μ 0.2.
    Wet,
    /// Friction-modified rail, μ 0.05.
    Modified,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Law {
    /// Shen–Hedrick–Elkins.
    She,
    /// FASTSIM 20 × 20.
    Fastsim,
    /// Polach (kA = kS = 1).
    Polach,
    /// friction-modifiers-mining eq. (1).
    Eq1,
    /// Kalker's linear theory (no saturation).
    Linear,
}

pub fn run(args: PassArgs) -> anyhow::Result<()> {
    let vehicle = args.vehicle.load()?;
    let layout = match &args.track {
        Some(f) => {
            let text =
                std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
            Layout::from_toml(&text, &f.display().to_string())?
        }
        None => {
            let direction = match args.direction {
                Turn::Left => Direction::Left,
                Turn::Right => Direction::Right,
            };
            Layout::curve(
                args.radius_m,
                args.cant_mm * 1e-3,
                args.arc_m,
                args.transition_m,
                args.straight_m,
                direction,
            )?
        }
    };
    let track = args.rails.track()?;
    let condition = match args.condition {
        Condition::Dry => RailCondition::Dry,
        Condition::Wet => RailCondition::Wet,
        Condition::Modified => RailCondition::Modified,
    };
    let mu = args.mu.unwrap_or(condition.mu());
    let mut friction = Friction::new(mu, args.flange_mu.unwrap_or(mu))?;
    if let Switch::Shift = args.flange_switch {
        friction = friction.switched_by_shift();
    }
    let mut params = PassParameters::new(args.speed_kmh / 3.6, friction);
    params.creep = match args.creep {
        Law::She => CreepMethod::ShenHedrickElkins,
        Law::Fastsim => CreepMethod::Fastsim(FastsimParameters {
            nx: 20,
            ny: 20,
            ..FastsimParameters::default()
        }),
        Law::Polach => CreepMethod::Polach(PolachParameters::default()),
        Law::Eq1 => CreepMethod::RootLaw,
        Law::Linear => CreepMethod::Linear,
    };
    if let Some(j) = &args.joints_mm {
        anyhow::ensure!(
            j.len() == 2,
            "--joints-mm takes two depths, vertical and lateral, as `4,2` (got {} values)",
            j.len()
        );
        params.joints = Some(JointDips::jointed_track(j[0] * 1e-3, j[1] * 1e-3)?);
    }
    params.record_timeseries = args.timeseries.is_some();
    params.time_step = args.time_step_ms.map(|ms| ms * 1e-3);
    let mut setup = PassSetup::new(&vehicle, &layout, &track)?;
    if let Some(level) = &args.irregularities {
        let class = FraClass::from_name(level).with_context(|| {
            format!("unknown irregularity level `{level}`; expected low, medium, high or fra1…fra6")
        })?;
        setup = setup.with_irregularities(class, args.seed)?;
    }
    let choice = match args.backend {
        BackendChoice::Auto if args.timeseries.is_some() => BackendChoice::Cpu,
        b => b,
    };
    let backend = select(choice)?;
    if args.verbose {
        eprintln!("backend {}", backend.name());
    }
    let result = backend
        .integrate_pass(&PassBatch {
            passes: vec![(&setup, params)],
        })?
        .pop()
        .context("the backend returned no pass")?;
    if let Some(ts) = &args.timeseries {
        emit(&result.timeseries_csv(), Some(ts))?;
    }
    let mut summary = serde_json::to_value(result.summary()).context("writing the summary")?;
    summary["backend"] = backend.name().into();
    let json = serde_json::to_string_pretty(&summary).context("writing the summary")?;
    emit(&(json + "\n"), args.output.as_deref())
}
