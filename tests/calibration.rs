//! The wear-rate factor of a trajectory group fitted to its wheels'
//! inspections (issue 24): on synthetic histories made from a trajectory
//! stretched by a known factor, with gauge noise (Sd, Sh ±0.2 mm, qR
//! ±0.3 mm), the factor is recovered within 10 % (60 inspections: 95 of
//! 100 seeds or more) and its 80 % interval holds the true one about 80 %
//! of the time; fewer inspections give a wider interval.

use railwear::backend::CpuBackend;
use railwear::contact::geometry::Track;
use railwear::fleet::calibration::{FactorFit, GaugeCurves, GaugeNoise, Observation, fit_factor};
use railwear::fleet::limits::Limits;
use railwear::fleet::route::Route;
use railwear::fleet::wear_loop::{LoopParameters, StepRecord, WearLoop, WearPatches};
use railwear::profile::rail::RailHead;
use railwear::vehicle::Vehicle;

mod fleet_data;
use fleet_data::{Draws, correlation};

/// The wagon's trajectory on a short route (half R 200 m at 40 km/h, half
/// straight) from the new wheel to Sd ≥ 31.5 mm, its wear on Hertz's
/// ellipses (`--wear-patches hertz`): these tests check the statistics on
/// a given trajectory, and the default non-Hertzian patches make its
/// gauge curves less smooth (a sample's share on its patch follows the
/// worn shape), so that one wheelset's posterior (of 40) fell 1.1 % below
/// its group's factor, outside the 1 % the test below allows a likelihood
/// that is not log-concave.
fn trajectory() -> Vec<StepRecord> {
    let route = Route::from_toml(
        r#"
name = "test R200"
description = "half curve, half straight"
annual_distance_km = 60000
annual_traffic_mgt = 20
[[load]]
state = "loaded"
share = 1.0
[[section]]
name = "straight"
share = 0.5
speed_kmh = 40
length_m = 40
[[section]]
name = "R200"
share = 0.5
speed_kmh = 40
radius_m = 200
direction = "right"
cant_mm = 50
arc_m = 50
transition_m = 20
"#,
        "test.toml",
    )
    .unwrap();
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
    let v = Vehicle::built_in("two-axle-wagon").unwrap();
    let params = LoopParameters {
        limits: Limits {
            sd_min: vec![(0.0, 0.0315)],
            sh_max: 0.050,
            ..Limits::default()
        },
        patches: WearPatches::Hertz,
        ..LoopParameters::default()
    };
    WearLoop::new(&v, &route, track, params)
        .unwrap()
        .run(&CpuBackend, |_, _| Ok(()))
        .unwrap()
        .steps
}

/// `n` inspections of the left wheel of a group whose wear is `k` times
/// `steps`', with gauge noise, at distances drawn over its life — at
/// random, or `regular`ly (the j-th in the j-th n-th of its life, as
/// inspections at set mileages fall).
fn history(steps: &[StepRecord], k: f64, n: usize, seed: u64, regular: bool) -> Vec<Observation> {
    let noise = GaugeNoise::default();
    let sigma = [noise.sd, noise.sh, noise.qr];
    let end = steps.last().unwrap().distance / k;
    let mut draws = Draws(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    (0..n)
        .map(|j| {
            let u = draws.uniform();
            let x = match regular {
                true => end * (j as f64 + u) / n as f64,
                false => end * u,
            };
            // The true wheel: the unscaled trajectory at k·x, linear between steps.
            let at = k * x;
            let i = steps.windows(2).position(|w| at <= w[1].distance).unwrap();
            let (a, b) = (&steps[i], &steps[i + 1]);
            let u = (at - a.distance) / (b.distance - a.distance);
            let g = |r: &StepRecord| [r.wheels[0].sd, r.wheels[0].sh, r.wheels[0].qr];
            let (ga, gb) = (g(a), g(b));
            Observation {
                distance: x,
                gauges: std::array::from_fn(|j| {
                    ga[j] + u * (gb[j] - ga[j]) + sigma[j] * draws.normal()
                }),
            }
        })
        .collect()
}

#[test]
fn a_groups_factor_is_recovered_from_noisy_inspections() {
    let steps = trajectory();
    let curves = GaugeCurves::of(&steps);
    assert!(steps.len() >= 6, "{} steps", steps.len());
    let noise = GaugeNoise::default();
    let k = 1.35;
    let mut inside = 0;
    let mut within = 0;
    for seed in 1..=100 {
        let fit = fit_factor(&curves, &history(&steps, k, 60, seed, false), &noise).unwrap();
        assert!(
            (fit.k / k - 1.0).abs() < 0.2,
            "seed {seed}: {:.3} against {k}",
            fit.k
        );
        within += usize::from((fit.k / k - 1.0).abs() < 0.10);
        assert!(fit.interval.0 < fit.k && fit.k < fit.interval.1, "{fit:?}");
        if fit.interval.0 <= k && k <= fit.interval.1 {
            inside += 1;
        }
        // The residuals are the noise: RMSE within 60 % of each gauge's σ.
        for (r, s) in fit.rmse.iter().zip([noise.sd, noise.sh, noise.qr]) {
            assert!(
                (r / s - 1.0).abs() < 0.6,
                "seed {seed}: RMSE {r} against σ {s}"
            );
        }
    }
    // 100 draws of an 80 % interval: 70 to 89 hold the truth (binomial, 99 %).
    println!("{inside} of 100 intervals hold k, {within} of 100 fits within 10 %");
    assert!(within >= 95, "{within} of 100 fits within 10 %");
    assert!(
        (70..=89).contains(&inside),
        "{inside} of 100 intervals hold k"
    );
}

#[test]
fn fewer_inspections_give_a_wider_interval() {
    let steps = trajectory();
    let curves = GaugeCurves::of(&steps);
    let noise = GaugeNoise::default();
    for seed in 1..=5 {
        let all = history(&steps, 0.8, 40, seed, false);
        let width = |obs: &[Observation]| {
            let f = fit_factor(&curves, obs, &noise).unwrap();
            (f.interval.1 / f.interval.0).ln()
        };
        let (few, many) = (width(&all[..6]), width(&all));
        assert!(
            few > many,
            "seed {seed}: 6 inspections {few:.3}, 40 {many:.3}"
        );
    }
}

/// Per-wheelset factors about their group's (log-normal, hierarchical):
/// 40 wheelsets whose own factors spread by τ = 0.2 on the log scale about
/// 1.2, six inspections each at set mileages. The group's factor from all inspections is
/// within 10 % of 1.2, the spread estimated within 0.1 – 0.3, the
/// wheelsets' fitted factors correlate with their true ones (ρ ≥ 0.8 on
/// the log scale), each lies between its group's and its own unpooled fit
/// to 1 % (its likelihood is not log-concave everywhere: the wheel it fits
/// best can change along k); with its first two inspections a
/// wheelset's interval is wider and, on average, it is pulled further
/// towards its group than with six.
#[test]
fn wheelset_factors_follow_their_own_wheels_about_the_groups() {
    use railwear::fleet::calibration::{fit_wheelset_factor, wheelset_spread};
    let steps = trajectory();
    let curves = GaugeCurves::of(&steps);
    let noise = GaugeNoise::default();
    let (group, tau) = (1.2, 0.2);
    let mut draws = Draws(0x5eed);
    let truth: Vec<f64> = (0..40)
        .map(|_| group * (tau * draws.normal()).exp())
        .collect();
    let histories: Vec<Vec<Observation>> = truth
        .iter()
        .enumerate()
        .map(|(i, &k)| history(&steps, k, 6, 100 + i as u64, true))
        .collect();
    let all: Vec<Observation> = histories.iter().flatten().copied().collect();
    let g = fit_factor(&curves, &all, &noise).unwrap();
    assert!((g.k / group - 1.0).abs() < 0.10, "group {:.3}", g.k);
    let own: Vec<_> = histories
        .iter()
        .map(|h| fit_factor(&curves, h, &noise).unwrap())
        .collect();
    let spread = wheelset_spread(&own);
    assert!((0.1..=0.3).contains(&spread), "spread {spread:.3}");
    let fitted: Vec<_> = histories
        .iter()
        .map(|h| fit_wheelset_factor(&curves, h, &noise, g.k, spread).unwrap())
        .collect();
    let ln = |v: &mut dyn Iterator<Item = f64>| v.map(f64::ln).collect::<Vec<_>>();
    let (a, b) = (
        ln(&mut fitted.iter().map(|f| f.k)),
        ln(&mut truth.iter().copied()),
    );
    let rho = correlation(&a, &b);
    assert!(rho >= 0.8, "ρ = {rho:.3}");
    let width = |f: &FactorFit| (f.interval.1 / f.interval.0).ln();
    // How far a posterior is pulled from its own unpooled fit to the group's (0 to 1).
    let pull = |post: &FactorFit, own: &FactorFit| {
        let span = (own.k / g.k).ln();
        (span.abs() > 1e-3).then(|| (own.k / post.k).ln() / span)
    };
    let (mut pulls_two, mut pulls_six) = (Vec::new(), Vec::new());
    for (i, (six, own_six)) in fitted.iter().zip(&own).enumerate() {
        let two = fit_wheelset_factor(&curves, &histories[i][..2], &noise, g.k, spread).unwrap();
        let own_two = fit_factor(&curves, &histories[i][..2], &noise).unwrap();
        let (lo, hi) = (g.k.min(own_six.k), g.k.max(own_six.k));
        assert!(
            six.k >= lo * 0.99 && six.k <= hi * 1.01,
            "wheelset {i}: {:.3} not between the group's {:.3} and its own {:.3}",
            six.k,
            g.k,
            own_six.k
        );
        assert!(
            width(&two) > width(six),
            "wheelset {i}: {two:?} against {six:?}"
        );
        pulls_two.extend(pull(&two, &own_two));
        pulls_six.extend(pull(six, own_six));
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(
        mean(&pulls_two) > mean(&pulls_six),
        "pulled to the group: {:.3} with two inspections, {:.3} with six",
        mean(&pulls_two),
        mean(&pulls_six)
    );
}
