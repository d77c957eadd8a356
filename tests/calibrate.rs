//! A fleet calibrated to its measurement history (issue 24): a synthetic
//! history of the test fleet's wagons on R 150 m and R 300 m, made from
//! the forecast's own group trajectories with known group factors, a
//! known log-normal spread of the wheelsets' factors and gauge noise, over
//! two reprofiling cycles; `calibrate` recovers them, its hold-out check
//! beats the uncalibrated trajectory, and a forecast that reads the
//! calibration runs each wheelset along its trajectory at its factor.

use railwear::backend::CpuBackend;
use railwear::fleet::calibration::{
    Calibration, GaugeCurves, GaugeNoise, Observation, calibrate, fit_wheelset_factor,
};
use railwear::fleet::forecast::{FleetForecast, ForecastParameters, forecast};
use railwear::fleet::inputs::{CalibrationFile, Fleet, MeasurementHistory};
use railwear::fleet::wear_loop::StepRecord;
use std::path::Path;

mod fleet_data;
use fleet_data::{Draws, correlation, scratch, shared_forecast, write_fleet};

/// Wheelsets per group.
const PER_GROUP: usize = 12;
/// The groups' true factors: R 300 m, R 150 m.
const TRUE_FACTORS: [f64; 2] = [0.8, 1.3];
/// The true spread of the wheelsets' factors about their group's (log scale).
const TRUE_SPREAD: f64 = 0.25;

/// Limits far enough from the new wheel that Sd falls 1.5 mm in a cycle.
const LIMITS: &str = "qr_min_mm = 6.5\nsh_max_mm = 31\ndiameter_allowance_mm = 20\n[[sd_min]]\ndiameter_from_mm = 0\nsd_mm = 31.0\n";

/// The test fleet in `dir` with its limits above and `PER_GROUP` wagon
/// wheelsets on each of R 300 m and R 150 m (axles 1 and 2: one group).
fn fleet_in(dir: &Path) -> Fleet {
    let file = write_fleet(dir);
    std::fs::write(dir.join("limits.toml"), LIMITS).unwrap();
    let mut rows = String::from(
        "wheelset_id,vehicle_id,vehicle_type,axle_position,route,annual_km,diameter_mm,km_since_reprofiling,sd_mm,sh_mm,qr_mm\n",
    );
    for (route, tag) in [("r300", "A"), ("r150", "B")] {
        for i in 0..PER_GROUP {
            rows += &format!(
                "{tag}{i:02},{tag}v{},wagon,{},{route},40000,1000,{},,,\n",
                i / 2,
                i % 2 + 1,
                10 * i
            );
        }
    }
    std::fs::write(dir.join("wheelsets.csv"), rows).unwrap();
    Fleet::from_file(&file).unwrap()
}

/// The forecast of `fleet` (its trajectories shared by this file's tests).
fn run(fleet: &Fleet) -> FleetForecast {
    shared_forecast("calibrate", fleet, ForecastParameters::default())
}

/// `params` with the wear laid on Hertz's ellipses (`--wear-patches hertz`).
fn on_ellipses(params: ForecastParameters) -> ForecastParameters {
    use railwear::fleet::wear_loop::WearPatches;
    let mut params = params;
    params.loop_params.patches = WearPatches::Hertz;
    params
}

/// The forecast of `fleet` with its wear on Hertz's ellipses.
fn run_on_ellipses(fleet: &Fleet) -> FleetForecast {
    shared_forecast(
        "calibrate",
        fleet,
        on_ellipses(ForecastParameters::default()),
    )
}

/// The left wheel's gauges of `steps` at distance `x` [m], linear between steps.
fn truth(steps: &[StepRecord], x: f64) -> [f64; 3] {
    let i = steps.windows(2).position(|w| x <= w[1].distance).unwrap();
    let (a, b) = (&steps[i], &steps[i + 1]);
    let u = (x - a.distance) / (b.distance - a.distance);
    let g = |r: &StepRecord| [r.wheels[0].sd, r.wheels[0].sh, r.wheels[0].qr];
    let (ga, gb) = (g(a), g(b));
    std::array::from_fn(|j| ga[j] + u * (gb[j] - ga[j]))
}

/// Inspections per cycle.
const PER_CYCLE: usize = 3;

/// A history of every wheelset over two cycles of [`PER_CYCLE`]
/// inspections each at set shares of its cycle, its factor drawn about
/// its group's, written to `dir`/history.csv keeping the `keep`-th
/// inspections of each wheelset (0 to 5); the true factors, in the fleet's order.
fn history(dir: &Path, fleet: &Fleet, f: &FleetForecast, keep: fn(usize) -> bool) -> Vec<f64> {
    let per_cycle = PER_CYCLE;
    let noise = GaugeNoise::default();
    let sigma = [noise.sd, noise.sh, noise.qr];
    let mut draws = Draws(0x5eed_cafe_f00d_0001);
    let mut rows = String::from("wheelset_id,date,km_since_reprofiling,sd_mm,sh_mm,qr_mm\n");
    let mut factors = Vec::new();
    for w in &f.wheelsets {
        let ws = &fleet.wheelsets[w.wheelset];
        let group = usize::from(fleet.routes[ws.route].name == "r150");
        let k = TRUE_FACTORS[group] * (TRUE_SPREAD * draws.normal()).exp();
        factors.push(k);
        let steps = &f.trajectories[w.group_trajectory].steps;
        // Inspections up to 95 % of the distance the trajectory reaches at k.
        let end = 0.95 * steps.last().unwrap().distance / k;
        let mut day = 0;
        for cycle in 0..2 {
            for j in 0..per_cycle {
                let x = end * (j as f64 + 0.2 + 0.6 * draws.uniform()) / per_cycle as f64;
                let g = truth(steps, k * x);
                let m: [f64; 3] = std::array::from_fn(|i| (g[i] + sigma[i] * draws.normal()) * 1e3);
                day += 40 + (draws.uniform() * 20.0) as i64;
                let date = chrono::NaiveDate::from_ymd_opt(2020, 1, 1).unwrap()
                    + chrono::Days::new(day as u64);
                if !keep(cycle * per_cycle + j) {
                    continue;
                }
                rows += &format!(
                    "{},{date},{:.1},{:.2},{:.2},{:.2}\n",
                    ws.id,
                    x / 1e3,
                    m[0],
                    m[1],
                    m[2]
                );
            }
        }
    }
    std::fs::write(dir.join("history.csv"), rows).unwrap();
    factors
}

/// The fleet, its forecast, the history, its true factors and the calibration.
fn calibrated(
    name: &str,
    keep: fn(usize) -> bool,
) -> (
    Fleet,
    FleetForecast,
    MeasurementHistory,
    Vec<f64>,
    Calibration,
) {
    let dir = scratch("calibrate", name);
    let fleet = fleet_in(&dir);
    let f = run(&fleet);
    let truth = history(&dir, &fleet, &f, keep);
    let h = MeasurementHistory::read(&dir.join("history.csv"), &fleet).unwrap();
    let c = calibrate(&fleet, &h, &f, &GaugeNoise::default()).unwrap();
    (fleet, f, h, truth, c)
}

/// The geometric mean of the true factors `truth` (by wheelset index) of
/// group `group`'s measured wheelsets in `c`, and how many they are.
fn group_mean(c: &Calibration, group: usize, truth: impl Fn(usize) -> f64) -> (f64, usize) {
    let ln: Vec<f64> = c
        .wheelsets
        .iter()
        .filter(|w| w.group == group)
        .map(|w| truth(w.wheelset).ln())
        .collect();
    ((ln.iter().sum::<f64>() / ln.len() as f64).exp(), ln.len())
}

#[test]
fn a_fleets_factors_are_recovered_from_its_history() {
    let (fleet, f, h, truth, c) = calibrated("recovered", |_| true);
    // Every trajectory ran to its Sd limit, far enough for every inspection.
    for t in &f.trajectories {
        let fc = t.forecast.as_ref().expect("a limit");
        println!(
            "{}: {} steps, {} at {:.0} km",
            t.id,
            t.steps.len(),
            fc.description,
            fc.distance / 1e3
        );
    }
    assert_eq!(c.groups.len(), 2);
    for (gi, (g, want)) in c.groups.iter().zip(TRUE_FACTORS).enumerate() {
        // The group's factor is its wheelsets' geometric mean's, about its true one.
        let (sample, _) = group_mean(&c, gi, |w| truth[w]);
        println!(
            "{}: k {:.3} in {:.3}–{:.3} (true {want}, its wheelsets' mean {sample:.3}), tau {:.3}, rmse {:.2} / {:.2} / {:.2} mm, {} beyond",
            g.id,
            g.fit.k,
            g.fit.interval.0,
            g.fit.interval.1,
            g.spread,
            g.fit.rmse[0] * 1e3,
            g.fit.rmse[1] * 1e3,
            g.fit.rmse[2] * 1e3,
            g.beyond
        );
        assert_eq!(g.fit.count, 6 * PER_GROUP);
        assert!(
            (g.fit.k / sample - 1.0).abs() < 0.10,
            "{}: {} against {sample}",
            g.id,
            g.fit.k
        );
        assert!(
            (g.fit.k / want - 1.0).abs() < 0.15,
            "{}: {} against {want}",
            g.id,
            g.fit.k
        );
        assert!(
            g.spread > 0.5 * TRUE_SPREAD && g.spread < 2.0 * TRUE_SPREAD,
            "tau {}",
            g.spread
        );
    }
    // Every wheelset's own factor follows its true one (log scale).
    let est: Vec<f64> = c.wheelsets.iter().map(|w| w.fit.k.ln()).collect();
    let tru: Vec<f64> = c.wheelsets.iter().map(|w| truth[w.wheelset].ln()).collect();
    let rho = correlation(&est, &tru);
    println!("per-wheelset factors: rho {rho:.3} over {}", est.len());
    assert_eq!(c.wheelsets.len(), 2 * PER_GROUP);
    assert!(rho >= 0.8, "rho {rho}");
    // The hold-out check: the last inspection of each, calibrated against uncalibrated.
    let (cal, unc) = c.hold_out_rmse(&h).unwrap();
    println!(
        "hold-out RMSE Sd/Sh/qR: calibrated {:.3} / {:.3} / {:.3} mm, uncalibrated {:.3} / {:.3} / {:.3} mm",
        cal[0] * 1e3,
        cal[1] * 1e3,
        cal[2] * 1e3,
        unc[0] * 1e3,
        unc[1] * 1e3,
        unc[2] * 1e3
    );
    assert_eq!(c.held_out.len(), 2 * PER_GROUP);
    assert!(
        cal[0] < unc[0] && cal[2] < unc[2],
        "{cal:?} against {unc:?}"
    );
    // The held-out prediction is the measurement within its noise (3 sigma, RMSE).
    assert!(cal[0] < 3.0 * GaugeNoise::default().sd, "{cal:?}");
    // Coverage: 65–95 % of the held-out gauges inside their P10–P90 band (80 % expected).
    let (inside, n) = c.hold_out_coverage(&h).unwrap();
    let share = inside as f64 / n as f64;
    println!(
        "hold-out coverage: {inside} of {n} gauges inside their P10–P90 band ({:.0} %)",
        share * 100.0
    );
    assert_eq!(n, 3 * 2 * PER_GROUP);
    assert!((0.65..=0.95).contains(&share), "{inside} of {n}");
    // The calibration file reads back as written.
    let file = c.file(&fleet, &h);
    let text = file.to_toml();
    assert_eq!(CalibrationFile::parse(&text, "c.toml").unwrap(), file);
}

#[test]
fn fewer_inspections_give_every_wheelset_a_wider_interval() {
    let (_, f, h_many, _, many) = calibrated("many", |_| true);
    // The same history, but for the middle inspection of each cycle.
    let (_, _, h_few, _, few) = calibrated("few", |i| i % PER_CYCLE == 1);
    let width = |c: &Calibration| -> f64 {
        c.wheelsets
            .iter()
            .map(|w| (w.fit.interval.1 / w.fit.interval.0).ln())
            .sum::<f64>()
            / c.wheelsets.len() as f64
    };
    println!(
        "mean ln(P90/P10): 6 inspections {:.3}, 2 inspections {:.3}",
        width(&many),
        width(&few)
    );
    assert!(width(&few) > width(&many));
    // Wheelset by wheelset, its own fit, and its posterior about its
    // group's under the same prior (the full history's group factor and
    // spread: the spread estimated from fewer inspections is another).
    let ratio = |i: (f64, f64)| i.1 / i.0;
    let obs = |h: &MeasurementHistory, w: usize| -> Vec<Observation> {
        h.inspections
            .iter()
            .filter(|i| i.wheelset == w)
            .map(|i| Observation {
                distance: i.since_reprofiling,
                gauges: [i.sd, i.sh, i.qr],
            })
            .collect()
    };
    for (a, b) in many.wheelsets.iter().zip(&few.wheelsets) {
        assert!(
            ratio(b.own.interval) > ratio(a.own.interval),
            "wheelset {}: own {:?} with 6 inspections, {:?} with 2",
            a.wheelset,
            a.own,
            b.own
        );
        let g = &many.groups[a.group];
        let curves = GaugeCurves::of(&f.trajectories[g.trajectory].steps);
        let posterior = |h: &MeasurementHistory| {
            fit_wheelset_factor(
                &curves,
                &obs(h, a.wheelset),
                &GaugeNoise::default(),
                g.fit.k,
                g.spread,
            )
            .unwrap()
        };
        assert_eq!(posterior(&h_many), a.fit);
        let (p6, p2) = (posterior(&h_many), posterior(&h_few));
        assert_eq!(p2.count, 2);
        assert!(
            ratio(p2.interval) > ratio(p6.interval),
            "wheelset {}: posterior {p6:?} with 6 inspections, {p2:?} with 2",
            a.wheelset
        );
    }
    // (A group's interval is its wheelsets' random-effects mean's: its
    // width follows the spread estimated, which may come out smaller from
    // fewer inspections; docs/models/calibration.md.)
    for (a, b) in many.groups.iter().zip(&few.groups) {
        println!(
            "{}: P90/P10 {:.3} (tau {:.3}) with 6 inspections a wheelset, {:.3} (tau {:.3}) with 2",
            a.id,
            ratio(a.fit.interval),
            a.spread,
            ratio(b.fit.interval),
            b.spread
        );
    }
}

#[test]
fn a_calibrated_forecast_runs_each_wheelset_at_its_factor() {
    let dir = scratch("calibrate", "forecast");
    let mut fleet = fleet_in(&dir);
    let plain = run(&fleet);
    // Factor 1 everywhere: today's forecast, bit for bit.
    let one = "format = \"railwear calibration 1\"\nfleet = \"test fleet\"\nmeasurements = \"h.csv\"\n\
               [noise]\nsd_mm = 0.2\nsh_mm = 0.2\nqr_mm = 0.3\n\
               [[groups]]\ntrajectory = \"wagon/r150/axle1\"\nfactor = 1.0\nfactor_p10 = 1.0\nfactor_p90 = 1.0\nspread = 0.0\ninspections = 1\nwheelsets = 1\n";
    fleet.apply_calibration(one, "one.toml").unwrap();
    assert_eq!(run(&fleet).wheelsets, plain.wheelsets);
    // The R 150 m group twice as fast, and B03 four times: their events come at a half and a quarter of the distance.
    let two = format!(
        "{}[[wheelsets]]\nid = \"B03\"\nfactor = 4.0\nfactor_p10 = 3.5\nfactor_p90 = 4.5\ninspections = 5\n",
        one.replace(
            "factor = 1.0\nfactor_p10 = 1.0\nfactor_p90 = 1.0",
            "factor = 2.0\nfactor_p10 = 1.8\nfactor_p90 = 2.2"
        )
    );
    fleet.apply_calibration(&two, "two.toml").unwrap();
    let fast = run(&fleet);
    let mut checked = 0;
    for (p, q) in plain.wheelsets.iter().zip(&fast.wheelsets) {
        let ws = &fleet.wheelsets[p.wheelset];
        let on_r150 = fleet.routes[ws.route].name == "r150";
        let k = match (on_r150, ws.id.as_str()) {
            (false, _) => 1.0,
            (_, "B03") => 4.0,
            _ => 2.0,
        };
        assert_eq!(ws.wear_factor.k, k);
        if on_r150 && ws.id != "B03" {
            let f = ws.wear_factor;
            // A wheelset without its own entry: its group's, its interval widened by the spread (0 here).
            // (symmetric on the log scale: the group's uncertainty and the spread added there).
            let width = (f.p90 / f.p10).ln();
            assert!((width - (2.2f64 / 1.8).ln()).abs() < 1e-12, "{f:?}");
            assert!((f.p10 * f.p90 / 4.0 - 1.0).abs() < 1e-12, "{f:?}");
        }
        let (a, b) = (p.next.as_ref().unwrap(), q.next.as_ref().unwrap());
        // Its position is k times its distance since reprofiling, on the same trajectory.
        assert_eq!(q.position, k * p.position);
        let rel = |x: f64, y: f64| (x / y - 1.0).abs();
        // From x along, at k: (c − k·x)/k to its limit at c, where it had c − x.
        let x = ws.since_reprofiling;
        let want = (a.distance_from_start + x) / k - x;
        assert!(rel(b.distance_from_start, want) < 1e-12, "{}", ws.id);
        assert!(rel(b.years, want / ws.annual_distance) < 1e-12, "{}", ws.id);
        assert_eq!((b.limit, b.side), (a.limit, a.side));
        if k > 1.0 {
            assert!(q.events.len() > p.events.len(), "{}", ws.id);
            checked += 1;
        }
    }
    assert_eq!(checked, PER_GROUP);
    // The calibration file is one of the run's inputs.
    assert!(fleet.input_hashes().iter().any(|(n, _)| n == "two.toml"));
    assert!(!fleet.input_hashes().iter().any(|(n, _)| n == "one.toml"));
}

#[test]
fn a_calibration_of_another_fleet_is_refused() {
    let dir = scratch("calibrate", "refused");
    let mut fleet = fleet_in(&dir);
    let base = "format = \"railwear calibration 1\"\nfleet = \"x\"\nmeasurements = \"h.csv\"\n\
               [noise]\nsd_mm = 0.2\nsh_mm = 0.2\nqr_mm = 0.3\n";
    let group = |id: &str, k: &str| {
        format!(
            "{base}[[groups]]\ntrajectory = \"{id}\"\n{k}\nspread = 0.1\ninspections = 1\nwheelsets = 1\n"
        )
    };
    let k = "factor = 1.0\nfactor_p10 = 0.9\nfactor_p90 = 1.1";
    for (text, field, says) in [
        (
            group(
                "wagon/r999/axle1",
                "factor = 1.0\nfactor_p10 = 0.9\nfactor_p90 = 1.1",
            ),
            "groups.trajectory",
            "wagon/r150/axle1",
        ),
        (
            group(
                "wagon/r150/axle1",
                "factor = 1.0\nfactor_p10 = 1.1\nfactor_p90 = 1.2",
            ),
            "groups `wagon/r150/axle1`.factor",
            "P10 ≤ factor ≤ P90",
        ),
        (
            format!(
                "{base}[[wheelsets]]\nid = \"Z9\"\nfactor = 1.0\nfactor_p10 = 0.9\nfactor_p90 = 1.1\ninspections = 2\n"
            ),
            "wheelsets.id",
            "`Z9` is not in fleet",
        ),
        (
            base.replace("calibration 1", "calibration 0"),
            "format",
            "railwear calibration 1",
        ),
        // A flange-friction factor the route cannot take (μ 0.4 × 3 > 1), or without its interval.
        (
            group("wagon/r150/axle1", k)
                + "flange_mu_factor = 3.0\nflange_mu_factor_p10 = 2.5\nflange_mu_factor_p90 = 3.0\n",
            "groups.flange_mu_factor",
            "route `r150`",
        ),
        (
            group("wagon/r150/axle1", k) + "flange_mu_factor = 0.7\n",
            "groups `wagon/r150/axle1`.flange_mu_factor",
            "flange_mu_factor_p10",
        ),
    ] {
        let e = fleet
            .apply_calibration(&text, "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.toml") && e.contains(field) && e.contains(says),
            "{e}"
        );
    }
    assert!(fleet.wheelsets.iter().all(|w| w.wear_factor.k == 1.0));
    assert!(fleet.calibration.is_none() && fleet.flange_mu_factors.is_empty());
}

/// `railwear` run with `args`; its standard output, or a panic with its error.
fn cli(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args(args)
        .env("XDG_CACHE_HOME", std::env::temp_dir())
        .output()
        .expect("the binary runs")
}

#[test]
fn the_calibrate_command_writes_its_report_and_a_forecast_reads_it() {
    use railwear::export::calibration::{FACTORS, HELD_OUT};
    let dir = scratch("calibrate", "cli");
    let fleet = fleet_in(&dir);
    let f = run(&fleet);
    history(&dir, &fleet, &f, |_| true);
    let (fleet_file, hist) = (dir.join("fleet.toml"), dir.join("history.csv"));
    let out = dir.join("out");
    let args = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = [
            "calibrate",
            "--fleet",
            fleet_file.to_str().unwrap(),
            "--measurements",
            hist.to_str().unwrap(),
            "--output-dir",
            out.to_str().unwrap(),
            "--backend",
            "cpu",
            "--no-cache",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let run_cli = |a: Vec<String>| cli(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let o = run_cli(args(&[]));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains("## Hold-out check") && stdout.contains("wagon/r150/axle1"),
        "{stdout}"
    );
    // The report's tables: a row per group and per wheelset, one per held-out inspection.
    let factors = fleet_data::read_table(&out.join("calibration.parquet"), &FACTORS);
    assert_eq!(factors.len(), 2 + 2 * PER_GROUP);
    let held = fleet_data::read_table(&out.join("calibration_holdout.parquet"), &HELD_OUT);
    assert_eq!(held.len(), 2 * PER_GROUP);
    // The calibration file is the library's, and a forecast reads it.
    let text = std::fs::read_to_string(out.join("calibration.toml")).unwrap();
    let file = CalibrationFile::parse(&text, "calibration.toml").unwrap();
    let h = MeasurementHistory::read(&hist, &fleet).unwrap();
    let c = calibrate(&fleet, &h, &f, &GaugeNoise::default()).unwrap();
    assert_eq!(file.groups, c.file(&fleet, &h).groups);
    let forecast_out = dir.join("forecast");
    let calibration = out.join("calibration.toml");
    let o = cli(&[
        "forecast",
        "--fleet",
        fleet_file.to_str().unwrap(),
        "--calibration",
        calibration.to_str().unwrap(),
        "--output-dir",
        forecast_out.to_str().unwrap(),
        "--backend",
        "cpu",
        "--no-cache",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(forecast_out.join("wheelsets.parquet").exists());
    // A bad history is refused with its row and column, and nothing is written.
    std::fs::write(&hist, "wheelset_id,date,km_since_reprofiling,sd_mm,sh_mm,qr_mm\nB01,2024-01-01,-5,32.1,28.0,10.5\n").unwrap();
    let out_bad = dir.join("bad");
    let mut a = args(&[]);
    let i = a.iter().position(|s| s == out.to_str().unwrap()).unwrap();
    a[i] = out_bad.to_str().unwrap().to_string();
    let o = run_cli(a);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && !err.contains("panicked"), "{err}");
    assert!(
        err.contains("history.csv")
            && err.contains("km_since_reprofiling")
            && err.contains("line 2"),
        "{err}"
    );
    assert!(!out_bad.exists());
    // Flange-friction factors the surrogate cannot stand on are refused
    // before anything runs (on a good history again).
    history(&dir, &fleet, &f, |_| true);
    for (factors, says) in [
        ("0.5", "two factors or more besides 1"),
        ("0.5,3", "route `r"),
        ("0.5,0.5", "given twice"),
        ("0,0.5", "expected a factor from 0.1 to 3"),
    ] {
        let mut a = args(&["--flange-mu-factors", factors]);
        let i = a.iter().position(|s| s == out.to_str().unwrap()).unwrap();
        a[i] = out_bad.to_str().unwrap().to_string();
        let o = run_cli(a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains("--flange-mu-factors") && err.contains(says),
            "{factors}: {err}"
        );
        assert!(!out_bad.exists());
    }
}

#[test]
fn the_calibration_figure_holds_the_inspections_and_the_stretched_trajectory() {
    use railwear::plot::{SeriesKind, calibration, render};
    let (fleet, f, h, _, c) = calibrated("figure", |_| true);
    for (g, group) in c.groups.iter().enumerate() {
        let t = &f.trajectories[group.trajectory];
        let fig = calibration(&fleet, &h, &c, t, g, None);
        assert_eq!(fig.panels.len(), 3);
        let end = t.steps.last().unwrap().distance / 1e3;
        for p in &fig.panels {
            // Every inspection of the group's wheelsets, as points.
            assert_eq!(p.series[0].kind, SeriesKind::Points);
            assert_eq!(p.series[0].points.len(), 6 * PER_GROUP);
            // The calibrated trajectory ends at its end over k; P10 and P90 of k, then the law's at k = 1.
            let last = |s: usize| p.series[s].points.last().unwrap().0;
            assert!((last(1) - end / group.fit.k).abs() < 1e-9 * end);
            assert!(
                last(2) > last(1) && last(1) > last(3),
                "{} {} {}",
                last(2),
                last(1),
                last(3)
            );
            assert!((last(4) - end).abs() < 1e-9 * end);
            assert_eq!(p.levels.len(), 1);
        }
        // It draws (SVG) without error.
        assert!(render::svg(&fig).unwrap().contains("<svg"));
    }
    // One wheelset's: its own six inspections, at its posterior factor.
    let w = &c.wheelsets[3];
    let t = &f.trajectories[c.groups[w.group].trajectory];
    let fig = calibration(&fleet, &h, &c, t, w.group, Some(w.wheelset));
    assert_eq!(fig.panels[0].series[0].points.len(), 6);
    let end = t.steps.last().unwrap().distance / 1e3;
    let last = fig.panels[0].series[1].points.last().unwrap().0;
    assert!((last - end / w.fit.k).abs() < 1e-9 * end);
}

/// The demo's calibration against the truth its history was made from
/// (`datasets/fleet/measurements-truth.csv`, scripts/make-demo-measurements.py):
/// every group's factor within 10 % of its true one and within 2 % of its
/// measured wheelsets' true geometric mean (what their inspections can
/// show); the groups' errors consistent with their intervals (Σ z² of
/// ln k̂ − ln k over the intervals' standard errors below χ²₇'s 99.9 %
/// quantile, 24.32); the wheelsets' factors ρ ≥ 0.8 (log scale) with 70–90 %
/// of their 80 % intervals holding the truth; the hold-out calibrated
/// better than uncalibrated on every gauge, 65–95 % of its gauges inside
/// P10–P90. The demo's trajectories take about 45 minutes on two cores
/// cold: the test reads them from the user's trajectory cache (a demo
/// forecast or calibrate fills it) or the folder `RAILWEAR_DEMO_CACHE` names.
#[test]
#[ignore = "the demo forecast: about 45 minutes on two cores without its cache"]
fn the_demos_calibration_recovers_its_true_factors() {
    use railwear::fleet::cache::TrajectoryCache;
    use railwear::fleet::inputs::Z_80;
    let fleet = Fleet::demo().unwrap();
    let history = MeasurementHistory::demo(&fleet).unwrap();
    let cache = match std::env::var_os("RAILWEAR_DEMO_CACHE") {
        Some(dir) => Some(TrajectoryCache { dir: dir.into() }),
        None => TrajectoryCache::user_dir().map(|dir| TrajectoryCache { dir }),
    };
    let params = ForecastParameters {
        cache,
        ..ForecastParameters::default()
    };
    let f = forecast(&fleet, &params, &CpuBackend, |_| {}).unwrap();
    let c = calibrate(&fleet, &history, &f, &GaugeNoise::default()).unwrap();
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/fleet/measurements-truth.csv"),
    )
    .unwrap();
    let truth = |level: &str, id: &str| -> f64 {
        text.lines()
            .find_map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (f.len() == 3 && f[0] == level && f[1] == id).then(|| f[2].parse().unwrap())
            })
            .unwrap_or_else(|| panic!("no true factor of {level} {id}"))
    };
    let mut chi2 = 0.0;
    for (gi, g) in c.groups.iter().enumerate() {
        let want = truth("group", &g.id);
        let (sample, measured) = group_mean(&c, gi, |w| truth("wheelset", &fleet.wheelsets[w].id));
        let se = (g.fit.interval.1 / g.fit.interval.0).ln() / (2.0 * Z_80);
        let z = (g.fit.k / want).ln() / se;
        chi2 += z * z;
        println!(
            "{}: k {:.3} in {:.3}–{:.3}, true {want:.3} ({:+.1} %, z {z:+.2}), its {} wheelsets' {sample:.3} ({:+.1} %), tau {:.3}",
            g.id,
            g.fit.k,
            g.fit.interval.0,
            g.fit.interval.1,
            (g.fit.k / want - 1.0) * 100.0,
            measured,
            (g.fit.k / sample - 1.0) * 100.0,
            g.spread
        );
        assert!((g.fit.k / want - 1.0).abs() < 0.10, "{}", g.id);
        assert!((g.fit.k / sample - 1.0).abs() < 0.02, "{}", g.id);
    }
    println!("sum of z²: {chi2:.2} over {} groups", c.groups.len());
    assert_eq!(c.groups.len(), 7);
    assert!(chi2 < 24.32, "{chi2}");
    let est: Vec<f64> = c.wheelsets.iter().map(|w| w.fit.k.ln()).collect();
    let tru: Vec<f64> = c
        .wheelsets
        .iter()
        .map(|w| truth("wheelset", &fleet.wheelsets[w.wheelset].id).ln())
        .collect();
    let rho = correlation(&est, &tru);
    let held = c
        .wheelsets
        .iter()
        .zip(&tru)
        .filter(|(w, t)| (w.fit.interval.0.ln()..=w.fit.interval.1.ln()).contains(t))
        .count();
    println!(
        "wheelsets: rho {rho:.3} over {}, {held} intervals hold the truth",
        est.len()
    );
    assert!(rho >= 0.8, "{rho}");
    let share = held as f64 / est.len() as f64;
    assert!((0.70..=0.90).contains(&share), "{held} of {}", est.len());
    let (cal, unc) = c.hold_out_rmse(&history).unwrap();
    let (inside, n) = c.hold_out_coverage(&history).unwrap();
    println!(
        "hold-out RMSE Sd/Sh/qR: calibrated {:.3} / {:.3} / {:.3} mm, uncalibrated {:.3} / {:.3} / {:.3} mm; {inside} of {n} inside P10–P90",
        cal[0] * 1e3,
        cal[1] * 1e3,
        cal[2] * 1e3,
        unc[0] * 1e3,
        unc[1] * 1e3,
        unc[2] * 1e3
    );
    assert!((0..3).all(|g| cal[g] < unc[g]), "{cal:?} against {unc:?}");
    let share = inside as f64 / n as f64;
    assert!((0.65..=0.95).contains(&share), "{inside} of {n}");
}

/// The true factor on the test fleet's flange friction in
/// [`a_groups_flange_friction_is_fitted_between_the_trajectories_run`].
const TRUE_FLANGE_MU: f64 = 0.7;

/// The factors besides 1 the flange-friction calibration runs at.
const FLANGE_MU_FACTORS: [f64; 2] = [0.5, 0.85];

/// A history made on trajectories at 0.7 times the routes' flange
/// friction (each wheelset at its own wear-rate factor, as in the other
/// tests), calibrated on the group trajectories at 1, 0.85 and 0.5 (the
/// surrogate between them): on R 150 m, where the flange wheel's tread
/// wears as well (Sh moves), its flange friction within 0.05 and its 80 %
/// interval, the wear-rate factor within 10 % of its wheelsets' mean (at
/// the route's own friction it comes out half); on R 300 m, where that
/// tread does not wear, Sd and qR alone cannot tell the flange's friction
/// from its wear rate: the interval holds the truth and spans over half
/// the factors run. The surrogate at 0.7 within its error estimate of the
/// trajectory run there and within the gauges' noise; the hold-out's Sh
/// better than at the route's friction; the file carries the factor, and a
/// forecast reading it runs each group on that friction (the trajectory
/// run at 0.7, bit for bit).
///
/// All of it with the wear on Hertz's ellipses (`--wear-patches hertz`):
/// under the default `auto` the same history's fits land at 0.90
/// (R 300 m, interval 0.77–1) and 0.75 (R 150 m, 0.71–0.78), off the
/// truth by more than their 80 % intervals, though the surrogate at 0.7
/// stays within its error estimate (0.12 and 0.18 mm of Sd) and below the
/// gauges' noise: that error is not in the likelihood, and 72 inspections
/// make the interval narrower than it (docs/guide/calibration.md).
#[test]
fn a_groups_flange_friction_is_fitted_between_the_trajectories_run() {
    use railwear::fleet::calibration::FrictionSurrogate;
    use railwear::fleet::forecast::TrajectoryOutcome;
    let dir = scratch("calibrate", "flange-mu");
    let fleet = fleet_in(&dir);
    let noise = GaugeNoise::default();
    // The truth: every group on its route's flange friction times 0.7.
    let mut at_truth = fleet.clone();
    for w in 0..fleet.wheelsets.len() {
        at_truth
            .flange_mu_factors
            .insert(fleet.group_id(w), TRUE_FLANGE_MU);
    }
    let truth_f = run_on_ellipses(&at_truth);
    let truth = history(&dir, &fleet, &truth_f, |_| true);
    let h = MeasurementHistory::read(&dir.join("history.csv"), &fleet).unwrap();
    // The calibration's forecast: the groups at 1 and at the factors, one lockstep run.
    let f = shared_forecast(
        "calibrate",
        &fleet,
        on_ellipses(ForecastParameters {
            flange_mu_factors: FLANGE_MU_FACTORS.to_vec(),
            ..ForecastParameters::default()
        }),
    );
    assert_eq!(f.trajectories.len(), 2 * 3);
    let c = calibrate(&fleet, &h, &f, &noise).unwrap();
    let plain = calibrate(&fleet, &h, &run_on_ellipses(&fleet), &noise).unwrap();
    let by_id =
        |id: &str| -> &TrajectoryOutcome { f.trajectories.iter().find(|t| t.id == id).unwrap() };
    for (gi, g) in c.groups.iter().enumerate() {
        let s = g.flange_mu.as_ref().expect("a flange-friction fit");
        let (sample, _) = group_mean(&c, gi, |w| truth[w]);
        println!(
            "{}: flange friction x{:.3} in {:.3}–{:.3} (true {TRUE_FLANGE_MU}); k {:.3} in {:.3}–{:.3} (its wheelsets' mean {sample:.3}; at the route's own friction {:.3})",
            g.id,
            s.factor,
            s.interval.0,
            s.interval.1,
            g.fit.k,
            g.fit.interval.0,
            g.fit.interval.1,
            plain.groups[gi].fit.k
        );
        assert_eq!(s.tried, [0.5, 0.85, 1.0]);
        assert!(
            s.interval.0 <= TRUE_FLANGE_MU && TRUE_FLANGE_MU <= s.interval.1,
            "{s:?}"
        );
        assert!(
            (g.fit.k / sample - 1.0).abs() < 0.10,
            "{} against {sample}",
            g.fit.k
        );
        match g.id.as_str() {
            "wagon/r150/axle1" => {
                assert!((s.factor - TRUE_FLANGE_MU).abs() < 0.05, "{s:?}");
                assert!(s.interval.1 - s.interval.0 < 0.1, "{s:?}");
            }
            _ => assert!(s.interval.1 - s.interval.0 > 0.25, "{s:?}"),
        }
        // The surrogate at the truth against the trajectory run there, over its life.
        let mut points = vec![(1.0, GaugeCurves::of(&by_id(&g.id).steps))];
        for x in FLANGE_MU_FACTORS {
            let t = by_id(&format!("{}/flange-mu-x{x:.2}", g.id));
            points.push((x, GaugeCurves::of(&t.steps)));
        }
        let (surrogate, error) = FrictionSurrogate::new(points).unwrap().at(TRUE_FLANGE_MU);
        let real = truth_f.trajectories.iter().find(|t| t.id == g.id).unwrap();
        let mut worst = [0.0f64; 3];
        let mut said = [0.0f64; 3];
        for (x, v) in GaugeCurves::of(&real.steps).steps() {
            let (p, e) = (surrogate.at(x), error.at(x));
            for i in 0..3 {
                worst[i] = worst[i].max((p[i] - v[i]).abs());
                said[i] = said[i].max(e[i]);
            }
        }
        println!(
            "  surrogate at x{TRUE_FLANGE_MU} against the trajectory run there: largest Sd/Sh/qR difference {:.3} / {:.3} / {:.3} mm (its error estimate up to {:.3} / {:.3} / {:.3} mm)",
            worst[0] * 1e3,
            worst[1] * 1e3,
            worst[2] * 1e3,
            said[0] * 1e3,
            said[1] * 1e3,
            said[2] * 1e3
        );
        let sigma = [noise.sd, noise.sh, noise.qr];
        for i in 0..3 {
            assert!(
                worst[i] <= said[i] && worst[i] < sigma[i],
                "{worst:?} {said:?}"
            );
        }
    }
    let (cal, unc) = c.hold_out_rmse(&h).unwrap();
    let (cal_plain, _) = plain.hold_out_rmse(&h).unwrap();
    println!(
        "hold-out RMSE Sd/Sh/qR [mm]: with flange friction {:.3} / {:.3} / {:.3}, at the route's own {:.3} / {:.3} / {:.3}, uncalibrated {:.3} / {:.3} / {:.3}",
        cal[0] * 1e3,
        cal[1] * 1e3,
        cal[2] * 1e3,
        cal_plain[0] * 1e3,
        cal_plain[1] * 1e3,
        cal_plain[2] * 1e3,
        unc[0] * 1e3,
        unc[1] * 1e3,
        unc[2] * 1e3
    );
    assert!(
        cal[1] < cal_plain[1] && cal[0] <= cal_plain[0],
        "{cal:?} against {cal_plain:?}"
    );
    // The file carries each group's factor; a forecast reading a file at
    // the true factor runs each group on that friction.
    let mut file = c.file(&fleet, &h);
    let mut calibrated = fleet.clone();
    calibrated
        .apply_calibration(&file.to_toml(), "c.toml")
        .unwrap();
    for g in &c.groups {
        assert_eq!(
            calibrated.flange_mu_factors[&g.id],
            g.flange_mu.as_ref().unwrap().factor
        );
    }
    for g in &mut file.groups {
        g.flange_mu_factor = Some(TRUE_FLANGE_MU);
        g.flange_mu_factor_p10 = Some(TRUE_FLANGE_MU);
        g.flange_mu_factor_p90 = Some(TRUE_FLANGE_MU);
    }
    calibrated
        .apply_calibration(&file.to_toml(), "c.toml")
        .unwrap();
    let again = run_on_ellipses(&calibrated);
    for (a, b) in again.trajectories.iter().zip(&truth_f.trajectories) {
        assert_eq!((&a.id, &a.steps), (&b.id, &b.steps));
    }
}
