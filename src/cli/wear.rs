//! `railwear wear`: one wheelset type on one route, worn until it is due
//! for reprofiling; one line per step, the forecast, the rail wear.

use super::grouped;
use super::pass::{RailArgs, VehicleArgs};
use super::settings::LoopSettingsArgs;
use anyhow::Context;
use clap::{Args, ValueEnum};
use railwear::backend::{BackendChoice, select};
use railwear::contact::geometry::Track;
use railwear::fleet::limits::Limits;
use railwear::fleet::route::Route;
use railwear::fleet::wear_loop::{
    Evolution, LoopParameters, Members, Spread, StepRecord, WearLoop, run_members, step_factor,
};
use railwear::profile::{Profile, import};
use railwear::wear::law::WearLaw;
use std::io::Write;
use std::path::PathBuf;

/// Options of `railwear wear`.
#[derive(Debug, Args)]
#[command(
    after_help = "Built-in routes (datasets/routes/*.toml): mainline, mountain, mining, metro; or a route file."
)]
pub struct WearArgs {
    /// The vehicle (built-in ones: `railwear pass --help`).
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Built-in route name or route file.
    #[arg(long, default_value = "mainline")]
    route: String,
    /// Wear law: brr (field-calibrated, the default), usfd (twin-disc; on the
    /// demo routes it wears treads about 10× faster), archard.
    #[arg(long, value_enum, default_value = "brr")]
    law: LawName,
    #[command(flatten)]
    numerics: LoopSettingsArgs,
    /// Stop at the first limit (the default when --max-km is not given).
    #[arg(long)]
    until_limit: bool,
    /// Distance at which to stop in any case [km].
    #[arg(long)]
    max_km: Option<f64>,
    /// Wheel flange friction on every section, e.g. 0.05 for flange lubrication [-].
    #[arg(long)]
    flange_mu: Option<f64>,
    /// Factor on the wear rates of the route's wet sections [-].
    #[arg(long, default_value_t = 1.0)]
    wet_factor: f64,
    /// Limits file (TOML) overriding EN 15313's defaults.
    #[arg(long)]
    pub(super) limits: Option<PathBuf>,
    /// Reprofile, too, when the linear critical speed falls below the
    /// route's line speed times this factor (e.g. 1.1) [-].
    #[arg(long)]
    critical_speed_factor: Option<f64>,
    #[command(flatten)]
    pub(super) rails: RailArgs,
    /// Evolution CSV, one row per step, written as the steps finish.
    #[arg(long)]
    output: Option<PathBuf>,
    /// Folder for the worn profiles of every step (CSV, mm).
    #[arg(long)]
    profiles_out: Option<PathBuf>,
    /// Follow the wheels of one axle position (1 = leading; with its mirror
    /// n + 1 − p, since vehicles run both ways), as the fleet forecast's
    /// trajectories do; default: the mean over all wheelsets.
    #[arg(long)]
    axle_position: Option<usize>,
    /// Run N members in one lockstep batch: member 0 as without members,
    /// member i with the largest step scaled by 1 + 0.001·i, the sign
    /// alternating (the loop's numerical spread); the summary gives their
    /// first limits' min / median / max km (P10 / P50 / P90 from 10 members).
    #[arg(long, default_value_t = 1)]
    pub(super) members: usize,
    /// Members 1… also run on their own realisation of every section's
    /// random irregularities (the spread of a route known by its track class).
    #[arg(long)]
    member_seeds: bool,
    /// Where the passes and their wear samples' FASTSIM run.
    #[arg(long, value_enum, default_value = "auto")]
    pub(super) backend: BackendChoice,
    /// Print the backend (and the GPU adapter and graphics API).
    #[arg(long)]
    verbose: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum LawName {
    /// USFD wear function (Tγ/A regimes).
    Usfd,
    /// British Rail Research T-gamma function (flange-thickness-curves Table 1).
    Brr,
    /// Archard with Jendel's wear map.
    Archard,
}

const CSV_HEADER: &str = "step,distance_km,gross_mtkm,passes,max_depth_mm,\
left_sd_mm,left_sh_mm,left_qr_mm,left_diameter_mm,left_flange_depth_mm,left_hollow_depth_mm,\
right_sd_mm,right_sh_mm,right_qr_mm,right_diameter_mm,right_flange_depth_mm,right_hollow_depth_mm,\
equivalent_conicity,critical_speed_kmh\n";

fn csv_row(r: &StepRecord) -> String {
    let mut row = format!(
        "{},{:.3},{:.5},{},{:.4}",
        r.step,
        r.distance / 1e3,
        r.gross_mtkm,
        r.passes,
        r.max_depth * 1e3
    );
    for w in &r.wheels {
        row += &format!(
            ",{:.4},{:.4},{:.4},{:.3},{:.4},{:.4}",
            w.sd * 1e3,
            w.sh * 1e3,
            w.qr * 1e3,
            w.diameter * 1e3,
            w.flange_depth * 1e3,
            w.hollow_depth * 1e3
        );
    }
    // Empty where unknown (and the critical speed where stable up to 540 km/h).
    let known = |v: Option<f64>, scale: f64| {
        v.filter(|v| v.is_finite())
            .map_or(String::new(), |v| format!("{:.4}", v * scale))
    };
    row += &format!(
        ",{},{}",
        known(r.conicity, 1.0),
        known(r.critical_speed, 3.6)
    );
    row + "\n"
}

pub fn run(args: WearArgs) -> anyhow::Result<()> {
    run_wheels(&args, None, |_, _| {})?;
    Ok(())
}

/// The run of `railwear wear` (its lines, files and summary): its members'
/// loops (each with the sections' rails `rails` where given) and their
/// evolutions; `keep` sees member 0's every step record and profiles.
pub(super) fn run_wheels(
    args: &WearArgs,
    rails: Option<Vec<Option<Track>>>,
    mut keep: impl FnMut(&StepRecord, &[Profile; 2]),
) -> anyhow::Result<(Vec<WearLoop>, Vec<Evolution>)> {
    let started = std::time::Instant::now();
    let vehicle = args.vehicle.load()?;
    let route = Route::load(&args.route)?;
    let track = args.rails.track()?;
    let (params, law_name) = loop_parameters(args)?;
    let backend = select(args.backend)?;
    if args.verbose {
        println!("backend {}", backend.name());
    }
    let members = Members::checked(args.members, args.member_seeds)?;
    let mut loops = members.loops(&vehicle, &route, &track, &params)?;
    if let Some(rails) = rails {
        loops = loops
            .into_iter()
            .map(|wl| wl.with_section_rails(rails.clone()))
            .collect::<railwear::Result<_>>()?;
    }
    let wear_loop = &loops[0];
    let mut out = StepWriter::open(args, members.count)?;
    println!(
        "{} ({} wheels) on route `{}` ({}): {} sections × {} load states per step, {} wear law",
        vehicle.name,
        wear_loop.design().name(),
        route.name,
        route.description,
        route.sections.len(),
        route.loads.len(),
        law_name
    );
    println!(
        "{:>4} {:>10} {:>8} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>8} {:>6}",
        "step", "km", "Mtkm", "Sd L", "Sd R", "Sh L", "Sh R", "qR L", "qR R", "D mm", "depth"
    );
    let evolutions = run_members(&loops, backend.as_ref(), |m, r, profiles| {
        if m == 0 {
            keep(r, profiles);
        }
        out.step(m, r, profiles)
    })?;
    print_outcome(&evolutions[0]);
    if members.count > 1 {
        print_members(&members, &evolutions);
    }
    let p = loops[0].params();
    println!(
        "{} steps of {} mm, wear samples every {} m{}: {} s on {}",
        p.update.name(),
        p.max_step_depth * 1e3,
        p.wear_interval,
        if p.staggered_samples {
            ", staggered"
        } else {
            ""
        },
        grouped(started.elapsed().as_secs_f64().round()),
        backend.name()
    );
    Ok((loops, evolutions))
}

/// The members' first limits, one line each, and their spread.
fn print_members(members: &Members, evolutions: &[Evolution]) {
    println!(
        "{} members (largest step × 1 + 0.001·i, the sign alternating{}):",
        members.count,
        if members.seeds {
            "; each its own irregularities"
        } else {
            ""
        }
    );
    let mut criteria: Vec<(String, usize)> = Vec::new();
    for (m, e) in evolutions.iter().enumerate() {
        let outcome = match (&e.forecast, &e.stopped) {
            (Some(f), _) => {
                match criteria.iter_mut().find(|(c, _)| *c == f.description) {
                    Some((_, n)) => *n += 1,
                    None => criteria.push((f.description.clone(), 1)),
                }
                format!(
                    "{} km ({}, {} wheel)",
                    grouped(f.distance / 1e3),
                    f.description,
                    side_name(f.side)
                )
            }
            (None, Some(why)) => format!("stopped: {why}"),
            (None, None) => format!(
                "no limit by {} km",
                grouped(e.steps.last().map_or(0.0, |s| s.distance) / 1e3)
            ),
        };
        println!(
            "  member {m:>2} (step × {:.3}): {} steps, {outcome}",
            step_factor(m),
            e.steps.len() - 1
        );
    }
    let km: Vec<Option<f64>> = evolutions
        .iter()
        .map(|e| e.forecast.as_ref().map(|f| f.distance / 1e3))
        .collect();
    let spread = Spread::of(&km);
    let stat = |v: Option<f64>| v.map_or("beyond".to_string(), |v| format!("{} km", grouped(v)));
    let [a, b, c] = spread.names();
    if criteria.is_empty() {
        criteria.push(("none reached".into(), members.count));
    }
    println!(
        "first limit: {a} {}, {b} {}, {c} {}; criteria: {}",
        stat(spread.values[0]),
        stat(spread.values[1]),
        stat(spread.values[2]),
        criteria
            .iter()
            .map(|(c, n)| format!("{c} ({n})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
}

fn side_name(side: railwear::contact::Side) -> &'static str {
    match side {
        railwear::contact::Side::Left => "left",
        railwear::contact::Side::Right => "right",
    }
}

/// The loop's parameters from the options, and the wear law's name.
fn loop_parameters(args: &WearArgs) -> anyhow::Result<(LoopParameters, &'static str)> {
    let mut limits = match &args.limits {
        Some(f) => Limits::from_file(f)?,
        None => Limits::default(),
    };
    if let Some(f) = args.critical_speed_factor {
        anyhow::ensure!(
            (0.5..=3.0).contains(&f),
            "--critical-speed-factor {f}: expected 0.5 to 3 (the line speed's multiple)"
        );
        limits.critical_speed_factor = Some(f);
    }
    let law_name = match args.law {
        LawName::Usfd => "usfd",
        LawName::Brr => "brr",
        LawName::Archard => "archard",
    };
    let params = LoopParameters {
        law: WearLaw::from_name(law_name)?,
        max_distance: args.max_km.map_or(2e9, |km| km * 1e3),
        until_limit: args.until_limit || args.max_km.is_none(),
        flange_mu: args.flange_mu,
        wet_factor: args.wet_factor,
        limits,
        axle_position: args.axle_position,
        ..LoopParameters::default()
    };
    let params = args.numerics.apply(params)?;
    anyhow::ensure!(
        params.max_distance > 0.0,
        "--max-km must be positive (got {})",
        params.max_distance / 1e3
    );
    Ok((params, law_name))
}

/// Where each finished step goes: member 0's as a line on standard
/// output and its worn profiles, every member's as a row of the evolution
/// CSV (flushed: an interrupted run keeps its steps; with members, a
/// leading `member` column).
struct StepWriter {
    csv: Option<(std::fs::File, PathBuf)>,
    profiles_out: Option<PathBuf>,
    members: bool,
}

impl StepWriter {
    fn open(args: &WearArgs, members: usize) -> anyhow::Result<Self> {
        let members = members > 1;
        let csv = match &args.output {
            Some(p) => {
                let mut f = std::fs::File::create(p)
                    .with_context(|| format!("creating {}", p.display()))?;
                if members {
                    f.write_all(b"member,")?;
                }
                f.write_all(CSV_HEADER.as_bytes())?;
                Some((f, p.clone()))
            }
            None => None,
        };
        if let Some(dir) = &args.profiles_out {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        Ok(Self {
            csv,
            profiles_out: args.profiles_out.clone(),
            members,
        })
    }

    fn step(&mut self, m: usize, r: &StepRecord, profiles: &[Profile; 2]) -> railwear::Result<()> {
        if let Some((f, path)) = self.csv.as_mut() {
            let member = if self.members {
                format!("{m},")
            } else {
                String::new()
            };
            f.write_all((member + &csv_row(r)).as_bytes())
                .and_then(|_| f.flush())
                .map_err(|source| railwear::Error::Io {
                    path: path.clone(),
                    source,
                })?;
        }
        if m > 0 {
            return Ok(());
        }
        let (l, rt) = (&r.wheels[0], &r.wheels[1]);
        println!(
            "{:>4} {:>10.0} {:>8.2} {:>7.2} {:>7.2} {:>7.2} {:>7.2} {:>7.2} {:>7.2} {:>8.1} {:>6.2}",
            r.step,
            r.distance / 1e3,
            r.gross_mtkm,
            l.sd * 1e3,
            rt.sd * 1e3,
            l.sh * 1e3,
            rt.sh * 1e3,
            l.qr * 1e3,
            rt.qr * 1e3,
            l.diameter.min(rt.diameter) * 1e3,
            r.max_depth * 1e3
        );
        if let Some(dir) = &self.profiles_out {
            for (side, p) in ["left", "right"].iter().zip(profiles) {
                import::write_csv(p, &dir.join(format!("step_{:04}_{side}.csv", r.step)))?;
            }
        }
        Ok(())
    }
}

/// The warnings, the forecast and the rail wear of a finished loop.
fn print_outcome(evolution: &Evolution) {
    for w in &evolution.warnings {
        println!("warning: {w}");
    }
    match &evolution.forecast {
        Some(f) => {
            println!(
                "reprofiling due at {} km (limit: {}, {} wheel), {:.1} million gross t·km, {:.1} years{}",
                grouped(f.distance / 1e3),
                f.description,
                side_name(f.side),
                f.gross_mtkm,
                f.years,
                f.date
                    .as_ref()
                    .map_or(String::new(), |d| format!(", on {d}"))
            );
            println!(
                "reprofiling cut {:.1} mm on the radius ({:.1} mm of diameter); {} reprofilings left before the scrap diameter",
                f.cut * 1e3,
                2.0 * f.cut * 1e3,
                f.reprofilings_left
            );
        }
        None => println!(
            "no limit reached by {} km",
            grouped(evolution.steps.last().map_or(0.0, |s| s.distance) / 1e3)
        ),
    }
    println!("rail wear per MGT of this traffic (mean over the wheel's life):");
    for r in &evolution.rails {
        let high = match r.high_rail {
            Some(railwear::contact::Side::Left) => 0,
            Some(railwear::contact::Side::Right) => 1,
            None => usize::from(r.side_wear_per_mgt[1] > r.side_wear_per_mgt[0]),
        };
        println!(
            "  {:<10} high-rail side {:.3} mm/MGT, top {:.3} / low-rail top {:.3} mm/MGT; side-wear limit after {:.0} MGT ({:.1} years)",
            r.section,
            r.side_wear_per_mgt[high] * 1e3,
            r.top_wear_per_mgt[high] * 1e3,
            r.top_wear_per_mgt[1 - high] * 1e3,
            r.mgt_to_limit,
            r.years_to_limit
        );
    }
    println!("{} passes", evolution.passes);
}
