//! Calibration of a trajectory group's wear rate to its wheels' measured
//! gauges (issue 24): the factor k on every wear rate that makes the
//! group's trajectory pass through the inspections.
//!
//! A trajectory whose every wear rate is k times another's is that one
//! with its distances divided by k ([`stretched`](super::wear_loop::stretched),
//! tested in `tests/wear.rs`), so a wheel measured at distance x since its
//! reprofiling stands, at factor k, where the unscaled trajectory stands
//! at k·x, and fitting k needs no new simulation.
//!
//! The model: each inspection's gauges (Sd, Sh, qR) are the trajectory's
//! at k·x (linear between its steps, extrapolated past its last step
//! along its last one) on the wheel they fit best — the history does not
//! say which wheel was measured, as the forecast does not for a wheelset
//! placed by its gauges — plus independent Gaussian measurement noise of
//! each gauge's own standard deviation ([`GaugeNoise`]). The fit
//! minimises D(k) = Σ over inspections and gauges of (residual / σ)²
//! (−2 log-likelihood up to a constant) over ln k, with a flat prior on
//! ln k between 1/20 and 20; its 80 % interval is where D(k) − D(k̂) ≤
//! 1.642, the 80 % quantile of χ² with one degree of freedom (the profile
//! likelihood's interval, Wilks).
//!
//! A wheelset's own factor ([`fit_wheelset_factor`]) is its group's with
//! a log-normal spread: ln k_i ~ N(ln k, τ²), τ estimated from the
//! group's wheelsets ([`wheelset_spread`]); its posterior mode and
//! interval come from its own inspections' D(k_i) plus the prior's
//! ((ln k_i − ln k)/τ)², so a wheelset with few inspections stays near its
//! group and one with many follows its own wheels.

use super::wear_loop::StepRecord;
use crate::error::{Error, Result};

/// χ²₁'s 80 % quantile: an 80 % interval's rise of −2 log-likelihood.
pub const CHI2_1_80: f64 = 1.642_374_415_149_818;
/// The factors a fit may find [-]: from 1/20 to 20 of the law's wear.
pub const FACTOR_RANGE: (f64, f64) = (0.05, 20.0);
/// Points of the coarse search over ln k.
const SEARCH_POINTS: usize = 481;

/// The measurement noise of each gauge: one standard deviation [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaugeNoise {
    /// Flange thickness Sd [m].
    pub sd: f64,
    /// Flange height Sh [m].
    pub sh: f64,
    /// Flange slope qR [m].
    pub qr: f64,
}

impl Default for GaugeNoise {
    /// A wheel gauge's typical repeatability: Sd and Sh ±0.2 mm, qR ±0.3 mm.
    fn default() -> Self {
        Self {
            sd: 0.2e-3,
            sh: 0.2e-3,
            qr: 0.3e-3,
        }
    }
}

/// One inspection of a wheel of the group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Distance since the wheel's reprofiling [m].
    pub distance: f64,
    /// Sd, Sh, qR measured [m].
    pub gauges: [f64; 3],
}

/// A fitted wear-rate factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactorFit {
    /// The factor on every wear rate that fits best [-].
    pub k: f64,
    /// Its 80 % interval [-].
    pub interval: (f64, f64),
    /// The fit's root-mean-square residual of Sd, Sh and qR [m].
    pub rmse: [f64; 3],
    /// Inspections fitted.
    pub count: usize,
}

/// The gauges of wheel `side` of `steps` at distance `x` [m]: linear
/// between the steps, along the last step past the end.
fn gauges_at(steps: &[StepRecord], side: usize, x: f64) -> [f64; 3] {
    let g = |r: &StepRecord| {
        let w = &r.wheels[side];
        [w.sd, w.sh, w.qr]
    };
    let i = steps
        .windows(2)
        .position(|w| x <= w[1].distance)
        .unwrap_or(steps.len() - 2);
    let (a, b) = (&steps[i], &steps[i + 1]);
    let span = b.distance - a.distance;
    let u = if span > 0.0 {
        (x - a.distance) / span
    } else {
        1.0
    };
    let (ga, gb) = (g(a), g(b));
    std::array::from_fn(|k| ga[k] + u * (gb[k] - ga[k]))
}

/// Each observation's residuals [m] on the trajectory `steps` at factor
/// `k`, on the wheel that fits it best.
fn residuals(
    steps: &[StepRecord],
    obs: &[Observation],
    noise: &GaugeNoise,
    k: f64,
) -> Vec<[f64; 3]> {
    let sigma = [noise.sd, noise.sh, noise.qr];
    obs.iter()
        .map(|o| {
            let on = |side| {
                let p = gauges_at(steps, side, k * o.distance);
                let r: [f64; 3] = std::array::from_fn(|g| o.gauges[g] - p[g]);
                let d: f64 = (0..3).map(|g| (r[g] / sigma[g]).powi(2)).sum();
                (d, r)
            };
            let (left, right) = (on(0), on(1));
            if right.0 < left.0 { right.1 } else { left.1 }
        })
        .collect()
}

/// D(k): −2 log-likelihood of factor `k`, up to a constant.
fn deviance(steps: &[StepRecord], obs: &[Observation], noise: &GaugeNoise, k: f64) -> f64 {
    let sigma = [noise.sd, noise.sh, noise.qr];
    residuals(steps, obs, noise, k)
        .iter()
        .map(|r| (0..3).map(|g| (r[g] / sigma[g]).powi(2)).sum::<f64>())
        .sum()
}

/// The factor k on every wear rate that makes the trajectory `steps` (a
/// group's, from the design wheel, at the law's own rates) fit the
/// inspections `obs` of its wheels under measurement noise `noise`, with
/// its 80 % interval (module doc).
pub fn fit_factor(
    steps: &[StepRecord],
    obs: &[Observation],
    noise: &GaugeNoise,
) -> Result<FactorFit> {
    fit_with_prior(steps, obs, noise, None)
}

/// A wheelset's own factor k_i, fitted to its own inspections `obs` on
/// its group's trajectory `steps` with its group's factor `group` and the
/// spread `tau` of the group's wheelsets about it (a log-normal prior:
/// ln k_i ~ N(ln `group`, `tau`²)): the posterior's mode and 80 %
/// interval, from D(k_i) + ((ln k_i − ln `group`) / `tau`)². The fewer its
/// inspections, the nearer its group's factor it stays.
pub fn fit_wheelset_factor(
    steps: &[StepRecord],
    obs: &[Observation],
    noise: &GaugeNoise,
    group: f64,
    tau: f64,
) -> Result<FactorFit> {
    if !(group > 0.0 && tau > 0.0) {
        return Err(Error::Simulation(format!(
            "a wheelset's factor needs its group's factor and spread above 0 (got {group}, {tau})"
        )));
    }
    fit_with_prior(steps, obs, noise, Some((group.ln(), tau)))
}

/// The spread τ of a group's wheelsets' own factors about the group's,
/// on the log scale [-], from their fits without a prior (`fits`, each on
/// its own inspections): the variance of their ln k beyond what their own
/// uncertainty explains (a moment estimate: τ² = var(ln k̂_i) − mean(s_i²),
/// s_i each fit's standard error of ln k from its 80 % interval, the
/// interval's half-width over 1.2816), 0 where the fits explain it all.
pub fn wheelset_spread(fits: &[FactorFit]) -> f64 {
    if fits.len() < 2 {
        return 0.0;
    }
    let n = fits.len() as f64;
    let ln: Vec<f64> = fits.iter().map(|f| f.k.ln()).collect();
    let mean = ln.iter().sum::<f64>() / n;
    let var = ln.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let se2 = fits
        .iter()
        .map(|f| ((f.interval.1 / f.interval.0).ln() / 2.0 / Z_80).powi(2))
        .sum::<f64>()
        / n;
    (var - se2).max(0.0).sqrt()
}

/// The standard normal's 90 % quantile: an 80 % interval's half-width in
/// standard errors.
const Z_80: f64 = 1.281_551_565_544_600_5;

/// The fit of [`fit_factor`], with a normal prior on ln k (its centre and
/// standard deviation) where `prior` gives one, else flat.
fn fit_with_prior(
    steps: &[StepRecord],
    obs: &[Observation],
    noise: &GaugeNoise,
    prior: Option<(f64, f64)>,
) -> Result<FactorFit> {
    if steps.len() < 2 || obs.is_empty() {
        return Err(Error::Simulation(format!(
            "a factor fit needs a trajectory of two steps or more and an inspection ({} steps, {} inspections)",
            steps.len(),
            obs.len()
        )));
    }
    let penalty = |ln_k: f64| prior.map_or(0.0, |(centre, tau)| ((ln_k - centre) / tau).powi(2));
    let d = |ln_k: f64| deviance(steps, obs, noise, ln_k.exp()) + penalty(ln_k);
    let (lo, hi) = (FACTOR_RANGE.0.ln(), FACTOR_RANGE.1.ln());
    let at = |i: usize| lo + (hi - lo) * i as f64 / (SEARCH_POINTS - 1) as f64;
    let coarse: Vec<f64> = (0..SEARCH_POINTS).map(|i| d(at(i))).collect();
    let best = (0..SEARCH_POINTS)
        .min_by(|&a, &b| coarse[a].total_cmp(&coarse[b]))
        .expect("search points");
    let ln_k = golden_minimum(
        &d,
        at(best.saturating_sub(1)),
        at((best + 1).min(SEARCH_POINTS - 1)),
    );
    let d_min = d(ln_k).min(coarse[best]);
    let rise = |x: f64| d(x) - d_min - CHI2_1_80;
    // The interval's ends: the first coarse point each way where the
    // deviance has risen by the quantile, refined by bisection.
    let below = (0..=best).rev().find(|&i| coarse[i] - d_min > CHI2_1_80);
    let above = (best..SEARCH_POINTS).find(|&i| coarse[i] - d_min > CHI2_1_80);
    let lower = below.map_or(lo, |i| bisect(&rise, at(i), ln_k));
    let upper = above.map_or(hi, |i| bisect(&rise, ln_k, at(i)));
    let k = ln_k.exp();
    let r = residuals(steps, obs, noise, k);
    let rmse = std::array::from_fn(|g| {
        (r.iter().map(|r| r[g] * r[g]).sum::<f64>() / r.len() as f64).sqrt()
    });
    Ok(FactorFit {
        k,
        interval: (lower.exp(), upper.exp()),
        rmse,
        count: obs.len(),
    })
}

/// The minimum of `f` on `[a, b]` by golden-section search.
fn golden_minimum(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..60 {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

/// A root of `f` between `a` and `b` (where it changes sign), by bisection.
fn bisect(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if (f(m) > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}
