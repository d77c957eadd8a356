//! The wear-rate factor of a trajectory group fitted to its wheels'
//! inspections (issue 24): on synthetic histories made from a trajectory
//! stretched by a known factor, with gauge noise (Sd, Sh ±0.2 mm, qR
//! ±0.3 mm), the factor is recovered within 10 % and its 80 % interval
//! holds the true one about 80 % of the time; fewer inspections give a
//! wider interval.

use railwear::backend::CpuBackend;
use railwear::contact::geometry::Track;
use railwear::fleet::calibration::{GaugeNoise, Observation, fit_factor};
use railwear::fleet::limits::Limits;
use railwear::fleet::route::Route;
use railwear::fleet::wear_loop::{LoopParameters, StepRecord, WearLoop};
use railwear::profile::rail::RailHead;
use railwear::vehicle::Vehicle;

/// The wagon's trajectory on a short route (half R 200 m at 40 km/h, half
/// straight) from the new wheel to Sd ≥ 31.5 mm.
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
        ..LoopParameters::default()
    };
    WearLoop::new(&v, &route, track, params)
        .unwrap()
        .run(&CpuBackend, |_, _| Ok(()))
        .unwrap()
        .steps
}

/// A seeded stream of uniform and normal numbers (xorshift64*, Box–Muller).
struct Draws(u64);

impl Draws {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// `n` inspections of the left wheel of a group whose wear is `k` times
/// `steps`', at distances spread over its life, with gauge noise.
fn history(steps: &[StepRecord], k: f64, n: usize, seed: u64) -> Vec<Observation> {
    let noise = GaugeNoise::default();
    let sigma = [noise.sd, noise.sh, noise.qr];
    let end = steps.last().unwrap().distance / k;
    let mut draws = Draws(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    (0..n)
        .map(|_| {
            let x = end * draws.uniform();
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
    assert!(steps.len() >= 6, "{} steps", steps.len());
    let noise = GaugeNoise::default();
    let k = 1.35;
    let mut inside = 0;
    for seed in 1..=20 {
        let fit = fit_factor(&steps, &history(&steps, k, 30, seed), &noise).unwrap();
        assert!(
            (fit.k / k - 1.0).abs() < 0.10,
            "seed {seed}: {:.3} against {k}",
            fit.k
        );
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
    // 20 draws of an 80 % interval: 12 to 19 hold the truth (binomial, 99 %).
    assert!(
        (12..=19).contains(&inside),
        "{inside} of 20 intervals hold k"
    );
}

#[test]
fn fewer_inspections_give_a_wider_interval() {
    let steps = trajectory();
    let noise = GaugeNoise::default();
    for seed in 1..=5 {
        let all = history(&steps, 0.8, 40, seed);
        let width = |obs: &[Observation]| {
            let f = fit_factor(&steps, obs, &noise).unwrap();
            (f.interval.1 / f.interval.0).ln()
        };
        let (few, many) = (width(&all[..6]), width(&all));
        assert!(
            few > many,
            "seed {seed}: 6 inspections {few:.3}, 40 {many:.3}"
        );
    }
}
