//! The wear loop: conservation of what the passes wear, the evolution of
//! the gauges, step-size independence, friction management and curve
//! radius (seeds 000, 001, 003), and plausibility against field figures.

use railwear::backend::CpuBackend;
use railwear::contact::geometry::Track;
use railwear::fleet::limits::{Limit, Limits};
use railwear::fleet::route::Route;
use railwear::fleet::wear_loop::{
    Evolution, LoopParameters, RouteWear, WearLoop, WearPatches, removed_volume, route_wears,
};
use railwear::profile::rail::RailHead;
use railwear::vehicle::Vehicle;
use railwear::wear::law::{STEEL_DENSITY, WearLaw};

fn track() -> Track {
    Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435)
}

/// A short test route: one dry curve of `radius` [m] taking half the
/// distance, straight track the other half, the wagon loaded.
fn curve_route(radius: f64, speed_kmh: f64) -> Route {
    let cant = (11.8 * speed_kmh * speed_kmh / radius - 50.0).clamp(0.0, 150.0);
    Route::from_toml(
        &format!(
            r#"
name = "test R{radius}"
description = "half curve, half straight"
annual_distance_km = 60000
annual_traffic_mgt = 20
service_start = "2027-01-01"
[[load]]
state = "loaded"
share = 1.0
[[section]]
name = "straight"
share = 0.5
speed_kmh = {speed_kmh}
length_m = 40
[[section]]
name = "curve"
share = 0.5
speed_kmh = {speed_kmh}
radius_m = {radius}
direction = "right"
cant_mm = {cant}
arc_m = 50
transition_m = 20
"#
        ),
        "test route",
    )
    .unwrap()
}

/// Limits close to the new wheel, so a loop reaches one in a few steps:
/// 0.3 mm of flange thickness (Sd ≥ 32.2 mm) or of tread (Sh ≤ 28.3 mm).
fn tight_limits() -> Limits {
    Limits {
        sd_min: vec![(0.0, 0.0322)],
        sh_max: 0.0283,
        ..Limits::default()
    }
}

fn run(route: &Route, params: LoopParameters) -> Evolution {
    let v = Vehicle::built_in("two-axle-wagon").unwrap();
    WearLoop::new(&v, route, track(), params)
        .unwrap()
        .run(&CpuBackend, |_, _| Ok(()))
        .unwrap()
}

/// The route wear of a trajectory's first step from the design wheels,
/// as the loop's step computes it.
fn first_step_wear(wl: &WearLoop) -> RouteWear {
    let mut t = wl.trajectory().unwrap();
    let mut wears = route_wears(&mut [(wl, &mut t)], &CpuBackend).unwrap();
    wears.pop().expect("the trajectory runs").1.unwrap()
}

/// One step: the volume the profile update removes from each wheel (the
/// worn area swept round the wheel) equals the mass the passes' wear
/// samples removed, times the step, over the steel density, within 1 %;
/// every cell only loses material; smoothing keeps the area within 1 %.
#[test]
fn a_step_removes_what_the_passes_wore() {
    let v = Vehicle::built_in("two-axle-wagon").unwrap();
    let route = curve_route(300.0, 50.0);
    let params = LoopParameters {
        max_steps: 1,
        ..LoopParameters::default()
    };
    let wl = WearLoop::new(&v, &route, track(), params.clone()).unwrap();
    let design = wl.design().clone();
    let wear = first_step_wear(&wl);
    let mut worn = Vec::new();
    let evo = wl
        .run(&CpuBackend, |r, p| {
            if r.step == 1 {
                worn.push(p.clone());
            }
            Ok(())
        })
        .unwrap();
    let step = evo.steps[1].distance;
    let profiles = &worn[0];
    for side in 0..2 {
        let rate = &wear.wheels[side];
        assert!(rate.area.iter().all(|&a| a >= 0.0), "a cell gains material");
        let smoothed = rate.smoothed(params.smoothing);
        assert!((smoothed.total() / rate.total() - 1.0).abs() < 0.01);
        // Removed volume from the updated profile, design minus worn, swept round the wheel.
        let mut cut = railwear::wear::distribute::ProfileWear::new(rate.grid.clone());
        for (i, (p, q)) in design
            .points()
            .iter()
            .zip(profiles[side].points())
            .enumerate()
        {
            assert!(
                q.1 <= p.1 + 1e-15,
                "the update adds material at y = {}",
                p.0
            );
            cut.area[i] = (p.1 - q.1) * rate.grid.step;
        }
        let volume = removed_volume(&design, &cut, v.wheel_radius);
        let from_passes = wear.wheel_mass[side] * step / STEEL_DENSITY;
        assert!(
            (volume / from_passes - 1.0).abs() < 0.01,
            "side {side}: profile update {volume:.3e} m³ vs passes {from_passes:.3e} m³"
        );
    }
}

/// Flange wear in a sharp curve thins the flange step by step: the outer
/// (left) wheel's Sd falls over the loop and never rises by more than the
/// 0.01 mm that tread wear can add (the Sd point sits 10 mm above the
/// tread datum, which wear lowers).
#[test]
fn flange_wear_lowers_sd() {
    let route = curve_route(200.0, 40.0);
    let evo = run(
        &route,
        LoopParameters {
            max_steps: 6,
            max_step_depth: 0.15e-3,
            ..LoopParameters::default()
        },
    );
    let sd: Vec<f64> = evo.steps.iter().map(|s| s.wheels[0].sd).collect();
    assert!(sd.windows(2).all(|w| w[1] <= w[0] + 1e-5), "Sd {sd:?}");
    assert!(sd[sd.len() - 1] < sd[0] - 0.05e-3, "Sd {sd:?}");
    assert_eq!(evo.passes, 6 * 2);
}

/// Distance to the first of `limits` on a test route and which limit, or
/// `None` where none is reached within `max_distance` [m].
fn first_limit(
    route: &Route,
    max_step: f64,
    flange_mu: Option<f64>,
    limits: Limits,
    max_distance: f64,
) -> Option<(f64, Limit)> {
    let evo = run(
        route,
        LoopParameters {
            max_step_depth: max_step,
            flange_mu,
            limits,
            max_distance,
            ..LoopParameters::default()
        },
    );
    evo.forecast.map(|f| (f.distance, f.limit))
}

fn distance_to_limit(route: &Route, max_step: f64) -> (f64, Limit) {
    first_limit(route, max_step, None, tight_limits(), 1e8).expect("a limit is reached")
}

/// Halving the largest step (0.1 → 0.05 mm) moves the distance to a
/// flange limit 0.6 mm below the new wheel by less than 5 % with the
/// default (BRR) law (measured 1.7 %), and by less than 10 % with USFD
/// (measured 7.6 %: 317 025 → 294 501 m). USFD acts element by element on
/// the power density, with a steep severe regime, and FASTSIM's separate
/// flexibilities put more slip into the flange (it moved from 0.5 %, 301 605
/// → 303 104 m, with the single flexibility); the loop's own spread at
/// 0.1 mm (steps ±0.1 %) is 3.7 % with USFD, 2.3 % with BRR.
/// Measured, as these figures were, with the wear on Hertz's ellipses
/// (`--wear-patches hertz`): on the default non-Hertzian patches USFD's
/// moved 12.5 % (453 749 → 403 231 m), where the loop's own spread is
/// wider too (a sample's share on its patch follows the worn shape;
/// `tests/gpu.rs`), so that one pair of runs no longer tells convergence
/// from spread.
#[test]
fn step_size_independence() {
    let route = curve_route(200.0, 40.0);
    for law in [WearLaw::Brr, WearLaw::Usfd] {
        let to_limit = |step| {
            let params = LoopParameters {
                law,
                max_step_depth: step,
                limits: Limits {
                    sd_min: vec![(0.0, 0.0319)],
                    sh_max: 0.050,
                    ..Limits::default()
                },
                patches: WearPatches::Hertz,
                ..LoopParameters::default()
            };
            let f = run(&route, params).forecast.expect("a limit is reached");
            (f.distance, f.limit)
        };
        let ((coarse, a), (fine, b)) = (to_limit(0.1e-3), to_limit(0.05e-3));
        assert_eq!((a, b), (Limit::SdMin, Limit::SdMin));
        let tolerance = if law == WearLaw::Usfd { 0.10 } else { 0.05 };
        assert!(
            (coarse / fine - 1.0).abs() < tolerance,
            "{law:?}: {coarse:.0} m vs {fine:.0} m"
        );
    }
}

/// Friction management (seeds 000 and 001): flange friction 0.05 instead
/// of 0.4 at least doubles the flange-thickness interval (distance to
/// Sd ≥ 32.2 mm) on a curvy route, and a sharper curve (R 200 m against
/// R 500 m, flange-thickness-curves) reaches the tight limits sooner. (Counting the tread
/// limit too, the lubricated wheel's interval is 1.75× the dry one here:
/// the tread wears fast in this sharp curve, see the issue note.)
#[test]
fn friction_management_and_radius() {
    let sharp = curve_route(200.0, 40.0);
    let (dry, limit) = distance_to_limit(&sharp, 0.1e-3);
    assert_eq!(limit, Limit::SdMin);
    let flange_only = Limits {
        sh_max: 0.050,
        sd_max: 0.040,
        ..tight_limits()
    };
    let lubricated = first_limit(&sharp, 0.1e-3, Some(0.05), flange_only, 2.5 * dry);
    assert!(
        lubricated.is_none_or(|(d, _)| d >= 2.0 * dry),
        "dry {dry:.0} m, lubricated {lubricated:?}"
    );
    let (gentle, _) = distance_to_limit(&curve_route(500.0, 40.0), 0.1e-3);
    assert!(gentle > dry, "R 500 m {gentle:.0} m vs R 200 m {dry:.0} m");
}

/// FASTSIM reuse (a wear sample takes its patch's last solved strips while
/// its inputs stay within 3 %, scaled by the dynamics' T-gamma) leaves one
/// step's wear where it was: on each wheel the smoothed wear rate (what
/// the profile update takes) within 1 % of its peak of the solve-every-
/// sample rate at every grid point, the worn mass within 1 %, and each
/// rail's wear within 1 % of its peak; with the BRR law and with USFD
/// (a local law, element by element), in a sharp and a wide curve, and on
/// the `mountain` route (irregular track, wet sections, both load states).
#[test]
fn fastsim_reuse_keeps_the_wear_distribution() {
    let v = Vehicle::built_in("two-axle-wagon").unwrap();
    let cases = [
        (curve_route(200.0, 60.0), WearLaw::Brr),
        (curve_route(600.0, 60.0), WearLaw::Usfd),
        (Route::load("mountain").unwrap(), WearLaw::Brr),
    ];
    for (route, law) in cases {
        let radius = route.name.clone();
        let wear = |reuse: Option<f64>| {
            let params = LoopParameters {
                law,
                fastsim_reuse: reuse,
                ..LoopParameters::default()
            };
            let wl = WearLoop::new(&v, &route, track(), params).unwrap();
            first_step_wear(&wl)
        };
        let (exact, reused) = (wear(None), wear(Some(0.03)));
        let peak_share = |a: &[f64], b: &[f64]| {
            let peak = a.iter().copied().fold(0.0, f64::max);
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
                / peak
        };
        for side in 0..2 {
            let (e, r) = (
                exact.wheels[side].smoothed(railwear::fleet::wear_loop::SMOOTHING),
                reused.wheels[side].smoothed(railwear::fleet::wear_loop::SMOOTHING),
            );
            let d = peak_share(&e.area, &r.area);
            let m = (reused.wheel_mass[side] / exact.wheel_mass[side] - 1.0).abs();
            println!(
                "{radius} {law:?} wheel {side}: rate {:.3} % of peak, mass {:.3} %",
                100.0 * d,
                100.0 * m
            );
            assert!(
                d < 0.01 && m < 0.01,
                "{radius} {law:?} wheel {side}: {d:.4} {m:.4}"
            );
            for (sec, (e, r)) in exact.rails.iter().zip(&reused.rails).enumerate() {
                let d = peak_share(&e[side].area, &r[side].area);
                println!("  rail {sec}: {:.3} %", 100.0 * d);
                assert!(
                    d < 0.01,
                    "{radius} {law:?} section {sec} rail {side}: {d:.4}"
                );
            }
        }
    }
}

/// Determinism: the wear loop on the sharp test curve up to the tight
/// limits (passes, their wear samples, the contact tables of the worn
/// wheels, the distribution, all spread over the cores) gives the same
/// evolution, to the bit, on one thread and on three.
#[test]
fn wear_loop_is_deterministic_across_threads() {
    let route = curve_route(200.0, 60.0);
    let evolution = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                run(
                    &route,
                    LoopParameters {
                        limits: tight_limits(),
                        ..LoopParameters::default()
                    },
                )
            })
    };
    let (one, three) = (evolution(1), evolution(3));
    assert!(one.steps.len() >= 3, "{} steps", one.steps.len());
    assert_eq!(one, three);
}

/// Critical speed as a maintenance limit: the light-rail motor car on the
/// `metro` route (line speed 50 km/h) wears its treads hollow, so its
/// wheels' equivalent conicity rises and its linear critical speed falls
/// step by step (stability: it falls as conicity rises); with the limit
/// "critical speed below 1.2 × line speed" the loop stops there, where the
/// records' critical speed crosses 60 km/h, before any gauge limit.
#[test]
fn critical_speed_limit_fires_before_the_gauges() {
    let v = Vehicle::built_in("light-rail-motor-car").unwrap();
    let route = Route::load("metro").unwrap();
    let limits = Limits {
        critical_speed_factor: Some(1.2),
        ..Limits::default()
    };
    let evo = WearLoop::new(
        &v,
        &route,
        track(),
        LoopParameters {
            limits: limits.clone(),
            ..LoopParameters::default()
        },
    )
    .unwrap()
    .run(&CpuBackend, |_, _| Ok(()))
    .unwrap();
    let f = evo.forecast.as_ref().expect("a limit is reached");
    assert_eq!(f.limit, Limit::CriticalSpeed, "{}", f.description);
    let line = evo.steps[0].line_speed;
    assert!((line - 50.0 / 3.6).abs() < 1e-9, "{line}");
    let speeds: Vec<(f64, f64, f64)> = evo
        .steps
        .iter()
        .map(|r| (r.distance, r.conicity.unwrap(), r.critical_speed.unwrap()))
        .collect();
    // Rising conicity, falling critical speed (both over the run, and each
    // step within 3 % where the conicity rose).
    let (first, last) = (speeds[0], *speeds.last().unwrap());
    assert!(
        last.1 > 2.0 * first.1 && last.2 < 0.7 * first.2,
        "{first:?} → {last:?}"
    );
    for w in speeds.windows(2) {
        if w[1].1 > w[0].1 {
            assert!(w[1].2 < 1.03 * w[0].2, "{:?} → {:?}", w[0], w[1]);
        }
    }
    // The crossing lies between the last record above 60 km/h and the first below.
    let required = 1.2 * line;
    let after = speeds.iter().position(|s| s.2 <= required).unwrap();
    assert!(after > 0);
    assert!(
        f.distance >= speeds[after - 1].0 && f.distance <= speeds[after].0,
        "{} km not between {:?} and {:?}",
        f.distance / 1e3,
        speeds[after - 1],
        speeds[after]
    );
    // No gauge limit crossed by then.
    let end = evo.steps.last().unwrap();
    for w in &end.wheels {
        assert!(
            w.sd > limits.sd_min_at(w.diameter) && w.qr > limits.qr_min && w.sh < limits.sh_max
        );
    }
}

/// Every wear rate scaled by k (`LoopParameters::wear_scale`, a wear
/// coefficient other than the law's) gives the same trajectory with its
/// distances divided by k: the step rule takes the step that wears a set
/// depth, so each step is the unscaled one shortened by k (issue 24's
/// premise: a calibration's factor needs no new simulation). Bit for bit
/// at k = 2 and 1/2 (the scaling is exact in floating point), the rails'
/// wear per MGT k times; at k = 1.3 to rounding as the loop amplifies it
/// (below: 5 µm of the gauges, 5·10⁻³ of the limit).
#[test]
fn a_scaled_wear_rate_stretches_the_trajectory() {
    use railwear::fleet::wear_loop::stretched;
    let route = curve_route(200.0, 40.0);
    let v = Vehicle::built_in("two-axle-wagon").unwrap();
    let params = |k: f64| LoopParameters {
        limits: tight_limits(),
        wear_scale: k,
        ..LoopParameters::default()
    };
    let plain = run(&route, params(1.0));
    assert!(plain.steps.len() > 3 && plain.forecast.is_some());
    let wl = WearLoop::new(&v, &route, track(), params(1.0)).unwrap();
    for k in [2.0, 0.5] {
        let scaled = run(&route, params(k));
        assert_eq!(scaled.steps, stretched(&plain.steps, k), "k = {k}");
        assert_eq!(
            scaled.forecast,
            wl.forecast(&stretched(&plain.steps, k), 0.0)
        );
        for (ra, rb) in scaled.rails.iter().zip(&plain.rails) {
            let times_k = |w: [f64; 2]| w.map(|x| k * x);
            assert_eq!(ra.side_wear_per_mgt, times_k(rb.side_wear_per_mgt));
            assert_eq!(ra.top_wear_per_mgt, times_k(rb.top_wear_per_mgt));
        }
    }
    // At k = 1.3 the scaling rounds, and the loop amplifies a rounding
    // about 10³-fold a step (its own sensitivity: a 0.1 % longer step moves
    // a limit by per cents): the first step to rounding, the rest within
    // 10⁻³ of the distance and 5 µm of the gauges, the limit within
    // 5·10⁻³, far inside the loop's spread (on Hertz's ellipses within
    // 1 µm and 10⁻³; on the default non-Hertzian patches, whose share of a
    // sample follows the worn shape, 1.7 µm of Sd at step 6 and the limit
    // 2.2·10⁻³ off).
    let k = 1.3;
    let scaled = run(&route, params(k));
    let expected = stretched(&plain.steps, k);
    assert_eq!(scaled.steps.len(), expected.len());
    let first = (scaled.steps[1].distance, expected[1].distance);
    assert!((first.0 / first.1 - 1.0).abs() < 1e-14, "{first:?}");
    let largest = scaled
        .steps
        .iter()
        .zip(&expected)
        .flat_map(|(a, b)| a.wheels.iter().zip(&b.wheels))
        .map(|(wa, wb)| {
            (wa.sd - wb.sd)
                .abs()
                .max((wa.qr - wb.qr).abs())
                .max((wa.sh - wb.sh).abs())
        })
        .fold(0.0, f64::max);
    println!("k = 1.3: largest gauge difference {:.2} µm", largest * 1e6);
    for (a, b) in scaled.steps.iter().zip(&expected).skip(1) {
        assert!(
            (a.distance / b.distance - 1.0).abs() < 1e-3,
            "step {}",
            a.step
        );
        for (wa, wb) in a.wheels.iter().zip(&b.wheels) {
            for (x, y) in [(wa.sd, wb.sd), (wa.sh, wb.sh), (wa.qr, wb.qr)] {
                assert!((x - y).abs() < 5e-6, "step {}: {x} against {y}", a.step);
            }
        }
    }
    let (fa, fb) = (scaled.forecast.unwrap(), plain.forecast.unwrap());
    assert_eq!(fa.limit, fb.limit);
    let moved = fa.distance * k / fb.distance - 1.0;
    println!("k = 1.3: the limit {moved:+.2e} of the stretched one's");
    assert!(moved.abs() < 5e-3, "{moved:e}");
}
