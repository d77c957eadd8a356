//! The fits: a group's factor, a wheelset's about its group's, the
//! spread of a group's wheelsets (the method in the module above).

use crate::error::{Error, Result};
use crate::fleet::inputs::Z_80;
use crate::fleet::wear_loop::StepRecord;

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

/// Steps on each side of a step that its smoothed gauges are fitted over.
const HALF_WINDOW: usize = 4;

/// The wheel of trajectory `steps` (0 left, 1 right) that a history's
/// rows give: the one whose flange wears, the thinner Sd at the
/// trajectory's last step (the wheel a gauge record for the limits gives).
pub fn measured_wheel(steps: &[StepRecord]) -> usize {
    steps
        .last()
        .map_or(0, |s| usize::from(s.wheels[1].sd < s.wheels[0].sd))
}

/// A trajectory's gauges Sd, Sh, qR on its measured wheel
/// ([`measured_wheel`]) as continuous functions of distance: at each step
/// the value at that step's distance of a local straight line, fitted by
/// least squares with tricube weights to the step and [`HALF_WINDOW`] steps
/// each side of it (as many at the ends, the window shifted inwards),
/// linear between steps and straight on along the last line's slope past
/// the last step. The loop's gauges move in stairs of a few hundredths of
/// a millimetre (a gauge point crossing the wear grid's nodes), far below
/// a wheel gauge's noise; on the stairs themselves a likelihood in k would
/// be ragged, with spurious narrow minima. A window of a few steps follows
/// a long trajectory's bends, which one polynomial over all its steps
/// does not.
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeCurves {
    /// The steps' distances [m], rising.
    x: Vec<f64>,
    /// Per gauge, the smoothed values at `x` [m].
    y: [Vec<f64>; 3],
    /// Per gauge, the slope past the last step [-].
    slope: [f64; 3],
}

impl GaugeCurves {
    /// The curves of trajectory `steps` (two steps or more).
    pub fn of(steps: &[StepRecord]) -> Self {
        let side = measured_wheel(steps);
        let x: Vec<f64> = steps.iter().map(|s| s.distance).collect();
        let n = x.len();
        let gauge = |i: usize, g: usize| {
            let w = &steps[i].wheels[side];
            [w.sd, w.sh, w.qr][g]
        };
        let mut y: [Vec<f64>; 3] = Default::default();
        let mut slope = [0.0; 3];
        for i in 0..n {
            let width = (2 * HALF_WINDOW + 1).min(n);
            let first = i.saturating_sub(HALF_WINDOW).min(n - width);
            let window = first..first + width;
            // The tricube's reach: just past the window's farthest step,
            // which so keeps a small weight.
            let reach = window
                .clone()
                .map(|j| (x[j] - x[i]).abs())
                .fold(0.0, f64::max)
                .max(1e-9)
                * 1.0001;
            let w: Vec<f64> = window
                .clone()
                .map(|j| (1.0 - ((x[j] - x[i]).abs() / reach).powi(3)).powi(3))
                .collect();
            for (g, yg) in y.iter_mut().enumerate() {
                let (a, b) = local_line(
                    window.clone().map(|j| x[j] - x[i]),
                    window.clone().map(|j| gauge(j, g)),
                    &w,
                );
                yg.push(a);
                if i == n - 1 {
                    slope[g] = b;
                }
            }
        }
        Self { x, y, slope }
    }

    /// Sd, Sh, qR [m] of the measured wheel at distance `x` [m].
    pub fn at(&self, x: f64) -> [f64; 3] {
        let n = self.x.len();
        let last = self.x[n - 1];
        if x >= last {
            return std::array::from_fn(|g| self.y[g][n - 1] + self.slope[g] * (x - last));
        }
        let i = self.x.partition_point(|&xi| xi <= x).clamp(1, n - 1);
        let (x0, x1) = (self.x[i - 1], self.x[i]);
        let t = if x1 > x0 {
            ((x - x0) / (x1 - x0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        std::array::from_fn(|g| self.y[g][i - 1] + t * (self.y[g][i] - self.y[g][i - 1]))
    }

    /// Its steps: distance [m] and smoothed Sd, Sh, qR [m].
    pub fn steps(&self) -> impl Iterator<Item = (f64, [f64; 3])> + '_ {
        self.x
            .iter()
            .enumerate()
            .map(|(i, &x)| (x, std::array::from_fn(|g| self.y[g][i])))
    }

    /// The distance of its last step [m].
    pub fn end(&self) -> f64 {
        self.x[self.x.len() - 1]
    }

    /// Σ weight × curves over `parts`, exactly: each is linear between
    /// its steps and past its last, so the sum is linear between the
    /// steps of any, on the union of their distances.
    pub fn combine(parts: &[(&Self, f64)]) -> Self {
        let mut x: Vec<f64> = parts
            .iter()
            .flat_map(|(c, _)| c.x.iter().copied())
            .collect();
        x.sort_by(f64::total_cmp);
        x.dedup();
        let values: Vec<[f64; 3]> = x
            .iter()
            .map(|&x| {
                parts.iter().fold([0.0; 3], |mut sum, (c, w)| {
                    let v = c.at(x);
                    for g in 0..3 {
                        sum[g] += w * v[g];
                    }
                    sum
                })
            })
            .collect();
        Self {
            y: std::array::from_fn(|g| values.iter().map(|v| v[g]).collect()),
            slope: std::array::from_fn(|g| parts.iter().map(|(c, w)| w * c.slope[g]).sum()),
            x,
        }
    }

    /// These curves read at `by` × the distance: C(by · x) as a curve in x.
    fn stretched(&self, by: f64) -> Self {
        Self {
            x: self.x.iter().map(|x| x / by).collect(),
            y: self.y.clone(),
            slope: self.slope.map(|s| s * by),
        }
    }

    /// The largest of `curves` (one or more) at each distance, per gauge:
    /// on the union of their steps, straight between them (an upper
    /// envelope where two cross between steps), past the last along the
    /// steepest.
    fn largest(curves: &[Self]) -> Self {
        let mut x: Vec<f64> = curves.iter().flat_map(|c| c.x.iter().copied()).collect();
        x.sort_by(f64::total_cmp);
        x.dedup();
        let values: Vec<[f64; 3]> = x
            .iter()
            .map(|&x| {
                curves.iter().fold([0.0f64; 3], |m, c| {
                    let v = c.at(x);
                    std::array::from_fn(|g| m[g].max(v[g]))
                })
            })
            .collect();
        Self {
            y: std::array::from_fn(|g| values.iter().map(|v| v[g]).collect()),
            slope: std::array::from_fn(|g| curves.iter().map(|c| c.slope[g]).fold(0.0, f64::max)),
            x,
        }
    }

    /// Its magnitude, at each step and in slope past the last.
    fn magnitude(mut self) -> Self {
        for g in 0..3 {
            self.y[g].iter_mut().for_each(|v| *v = v.abs());
            self.slope[g] = self.slope[g].abs();
        }
        self
    }
}

/// The weighted least-squares line through points (`u`, `v`) with
/// weights `w`: its value at u = 0 and its slope.
fn local_line(
    u: impl Iterator<Item = f64> + Clone,
    v: impl Iterator<Item = f64>,
    w: &[f64],
) -> (f64, f64) {
    let (mut s0, mut s1, mut s2, mut t0, mut t1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for ((u, v), w) in u.zip(v).zip(w) {
        s0 += w;
        s1 += w * u;
        s2 += w * u * u;
        t0 += w * v;
        t1 += w * u * v;
    }
    let det = s0 * s2 - s1 * s1;
    if det.abs() <= 1e-12 * s0 * s2.max(f64::MIN_POSITIVE) {
        return (t0 / s0, 0.0);
    }
    ((s2 * t0 - s1 * t1) / det, (s0 * t1 - s1 * t0) / det)
}

/// The noise-weighted squared residuals of `obs` at factor `k`, summed.
fn residuals(curves: &GaugeCurves, obs: &[Observation], noise: &GaugeNoise, k: f64) -> f64 {
    let sigma = [noise.sd, noise.sh, noise.qr];
    obs.iter()
        .map(|o| {
            let p = curves.at(k * o.distance);
            (0..3)
                .map(|g| ((o.gauges[g] - p[g]) / sigma[g]).powi(2))
                .sum::<f64>()
        })
        .sum()
}

/// The gauges Sd, Sh, qR [m] of the measured wheel of `curves` at factor
/// `k` and distance `x` since reprofiling [m].
pub(super) fn predicted(curves: &GaugeCurves, k: f64, x: f64) -> [f64; 3] {
    curves.at(k * x)
}

/// D(k): −2 log-likelihood of factor `k` for the wheelsets' inspections
/// `lists` (one list a wheelset), up to a constant.
fn deviance(curves: &GaugeCurves, lists: &[&[Observation]], noise: &GaugeNoise, k: f64) -> f64 {
    lists
        .iter()
        .map(|obs| residuals(curves, obs, noise, k))
        .sum()
}

/// The factor k on every wear rate that makes the trajectory of
/// `curves` (a group's, from the design wheel, at the law's own rates;
/// [`GaugeCurves::of`] its steps) fit the inspections `obs` of one
/// wheelset (all of its measured wheel) under measurement noise `noise`,
/// with its 80 % interval (module doc).
pub fn fit_factor(
    curves: &GaugeCurves,
    obs: &[Observation],
    noise: &GaugeNoise,
) -> Result<FactorFit> {
    fit_with_prior(curves, &[obs], noise, None)
}

/// A wheelset's own factor k_i, fitted to its own inspections `obs` on
/// its group's trajectory `curves` with its group's factor `group` and the
/// spread `tau` of the group's wheelsets about it (a log-normal prior:
/// ln k_i ~ N(ln `group`, `tau`²)): the posterior's mode and 80 %
/// interval, from D(k_i) + ((ln k_i − ln `group`) / `tau`)². The fewer its
/// inspections, the nearer its group's factor it stays.
pub fn fit_wheelset_factor(
    curves: &GaugeCurves,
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
    fit_with_prior(curves, &[obs], noise, Some((group.ln(), tau)))
}

/// The standard error of a fit's ln k [-]: its 80 % interval's
/// half-width on the log scale over 1.2816.
fn log_se(f: &FactorFit) -> f64 {
    (f.interval.1 / f.interval.0).ln() / 2.0 / Z_80
}

/// The spread τ of a group's wheelsets' own factors about the group's,
/// on the log scale [-], from their fits without a prior (`fits`, each on
/// its own inspections): DerSimonian and Laird's moment estimate (the
/// weighted scatter of their ln k̂_i beyond what their own standard
/// errors s_i explain, weights 1/s_i², s_i from each 80 % interval), 0
/// where their own uncertainty explains it all. A wheelset whose few
/// inspections say little (a wide interval) weighs little.
pub fn wheelset_spread(fits: &[FactorFit]) -> f64 {
    if fits.len() < 2 {
        return 0.0;
    }
    let ln: Vec<f64> = fits.iter().map(|f| f.k.ln()).collect();
    let w: Vec<f64> = fits.iter().map(|f| log_se(f).powi(-2)).collect();
    let (sw, sw2) = (w.iter().sum::<f64>(), w.iter().map(|w| w * w).sum::<f64>());
    let mean = ln.iter().zip(&w).map(|(y, w)| w * y).sum::<f64>() / sw;
    let q: f64 = ln.iter().zip(&w).map(|(y, w)| w * (y - mean).powi(2)).sum();
    let tau2 = (q - (fits.len() - 1) as f64) / (sw - sw2 / sw);
    tau2.max(0.0).sqrt()
}

/// A group's factor from its wheelsets' inspections (`by_wheelset`, one
/// list each, none empty) with their own fits and spread.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupFit {
    /// The group's factor: the centre of its wheelsets' log-normal
    /// spread, with its 80 % interval, the residuals of all their
    /// inspections at it, and their count.
    pub fit: FactorFit,
    /// The spread τ of the wheelsets' factors about it (log scale) [-].
    pub spread: f64,
    /// Each wheelset's fit to its own inspections alone, in their order.
    pub own: Vec<FactorFit>,
}

/// The factor of a group whose wheelsets' inspections are `by_wheelset`
/// on its trajectory `curves`: each wheelset's own fit; their spread τ
/// ([`wheelset_spread`]); where τ > 0, the random-effects mean of their
/// ln k̂_i, weights 1/(s_i² + τ²), its standard error 1/√Σweights giving
/// the interval (DerSimonian and Laird), so that the wheelsets' own
/// scatter widens it; where τ = 0, the pooled fit of all inspections
/// ([`fit_factor`]), the likelihood of one factor shared by all.
pub fn fit_group(
    curves: &GaugeCurves,
    by_wheelset: &[Vec<Observation>],
    noise: &GaugeNoise,
) -> Result<GroupFit> {
    let own: Vec<FactorFit> = by_wheelset
        .iter()
        .map(|obs| fit_factor(curves, obs, noise))
        .collect::<Result<_>>()?;
    let lists: Vec<&[Observation]> = by_wheelset.iter().map(Vec::as_slice).collect();
    let spread = wheelset_spread(&own);
    let fit = match spread > 0.0 {
        false => fit_with_prior(curves, &lists, noise, None)?,
        true => {
            let w: Vec<f64> = own
                .iter()
                .map(|f| 1.0 / (log_se(f).powi(2) + spread * spread))
                .collect();
            let sw: f64 = w.iter().sum();
            let mean = own.iter().zip(&w).map(|(f, w)| w * f.k.ln()).sum::<f64>() / sw;
            let se = sw.sqrt().recip();
            let k = mean.exp();
            FactorFit {
                k,
                interval: ((mean - Z_80 * se).exp(), (mean + Z_80 * se).exp()),
                rmse: rmse(curves, &lists, k),
                count: lists.iter().map(|l| l.len()).sum(),
            }
        }
    };
    Ok(GroupFit { fit, spread, own })
}

/// The root-mean-square residuals of Sd, Sh, qR [m] of the wheelsets'
/// inspections `lists` at factor `k`.
fn rmse(curves: &GaugeCurves, lists: &[&[Observation]], k: f64) -> [f64; 3] {
    let mut sum = [0.0; 3];
    let mut n = 0;
    for obs in lists {
        for o in *obs {
            let p = predicted(curves, k, o.distance);
            for g in 0..3 {
                sum[g] += (o.gauges[g] - p[g]).powi(2);
            }
            n += 1;
        }
    }
    sum.map(|s| (s / n.max(1) as f64).sqrt())
}

/// The fit of [`fit_factor`], with a normal prior on ln k (its centre and
/// standard deviation) where `prior` gives one, else flat.
fn fit_with_prior(
    curves: &GaugeCurves,
    lists: &[&[Observation]],
    noise: &GaugeNoise,
    prior: Option<(f64, f64)>,
) -> Result<FactorFit> {
    let count: usize = lists.iter().map(|l| l.len()).sum();
    if curves.x.len() < 2 || count == 0 {
        return Err(Error::Simulation(format!(
            "a factor fit needs a trajectory of two steps or more and an inspection ({} steps, {} inspections)",
            curves.x.len(),
            count
        )));
    }
    let penalty = |ln_k: f64| prior.map_or(0.0, |(centre, tau)| ((ln_k - centre) / tau).powi(2));
    let d = |ln_k: f64| deviance(curves, lists, noise, ln_k.exp()) + penalty(ln_k);
    let (lo, hi) = (FACTOR_RANGE.0.ln(), FACTOR_RANGE.1.ln());
    let (ln_k, interval) = minimum_and_interval(&d, (lo, hi), SEARCH_POINTS);
    let k = ln_k.exp();
    Ok(FactorFit {
        k,
        interval: (interval.0.exp(), interval.1.exp()),
        rmse: rmse(curves, lists, k),
        count,
    })
}

/// The least D(k) of one wheelset's inspections `obs` on `curves` over
/// the factors a fit may find (flat prior): the coarse search refined by
/// golden section, as [`fit_factor`] finds it.
fn least_deviance(curves: &GaugeCurves, obs: &[Observation], noise: &GaugeNoise) -> f64 {
    let d = |ln_k: f64| residuals(curves, obs, noise, ln_k.exp());
    let (lo, hi) = (FACTOR_RANGE.0.ln(), FACTOR_RANGE.1.ln());
    let at = |i: usize| lo + (hi - lo) * i as f64 / (SEARCH_POINTS - 1) as f64;
    let (best, d_best) = (0..SEARCH_POINTS)
        .map(|i| (i, d(at(i))))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("search points");
    let x = golden_minimum(
        &d,
        at(best.saturating_sub(1)),
        at((best + 1).min(SEARCH_POINTS - 1)),
    );
    d(x).min(d_best)
}

/// Points of the coarse search over a flange-friction factor.
const SHAPE_POINTS: usize = 41;

/// A group's trajectory at several factors on its route's flange
/// friction, as gauge curves: the surrogate of its trajectory at any
/// factor between them. A lower flange friction mostly slows the flange's
/// wear, stretching the gauges' curves along the distance, so the curves
/// are first registered: each trajectory's stretch r_j against the
/// route's own (the wear-rate factor that best lays the latter on it,
/// [`fit_factor`] under the default gauge noise); at factor s, ln r is
/// interpolated straight between the two trajectories either side, and
/// each gauge is the straight-line blend of those two, each stretched to
/// r(s). Interpolated without registration, two curves stretched apart
/// blend into neither: on the test fleet's R 150 m (factors 0.5, 0.85, 1
/// run) the unregistered blend at 0.7 lay 0.135 mm of Sd off the
/// trajectory run there and put the fit's minimum at 0.6 for a true 0.7;
/// registered, 0.08 mm, and the minimum at 0.72 (tests/calibrate.rs).
///
/// Its error there (one standard deviation, per gauge and distance) is
/// estimated from the trajectories themselves: each inner one's departure
/// from the surrogate through its two neighbours, the largest of them,
/// times 4t(1 − t) at the share t of the way between the two either side
/// (0 at the trajectories run, the whole at midway). The departure holds
/// what the registration leaves and the wear loop's own numerical spread
/// (a trajectory is not smooth in its inputs to better than a few
/// hundredths of a millimetre of Sd).
pub struct FrictionSurrogate {
    /// (factor [-], its trajectory's curves, its stretch r [-]), the factors rising.
    points: Vec<(f64, GaugeCurves, f64)>,
    /// The largest departure of an inner trajectory from the surrogate
    /// through its neighbours, per gauge and distance [m].
    departure: GaugeCurves,
}

impl FrictionSurrogate {
    /// The surrogate through `points` (factor [-], curves): three or more
    /// distinct factors above 0, in any order, one of them 1 (the
    /// route's own friction, which the others are registered on).
    pub fn new(mut points: Vec<(f64, GaugeCurves)>) -> Result<Self> {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let distinct = points.windows(2).all(|w| w[1].0 > w[0].0);
        let own = points.iter().position(|p| p.0 == 1.0);
        let (Some(own), true, true) = (
            own,
            points.len() >= 3 && distinct,
            points.iter().all(|p| p.0 > 0.0),
        ) else {
            return Err(Error::Simulation(format!(
                "a flange-friction surrogate needs three or more distinct factors above 0, one of them 1 (got {:?})",
                points.iter().map(|p| p.0).collect::<Vec<_>>()
            )));
        };
        let reference = points[own].1.clone();
        let points: Vec<(f64, GaugeCurves, f64)> = points
            .into_iter()
            .map(|(f, c)| {
                let obs: Vec<Observation> = c
                    .steps()
                    .map(|(distance, gauges)| Observation { distance, gauges })
                    .collect();
                let r = fit_factor(&reference, &obs, &GaugeNoise::default())?.k;
                Ok((f, c, r))
            })
            .collect::<Result<_>>()?;
        let departures: Vec<GaugeCurves> = (1..points.len() - 1)
            .map(|i| {
                let between = Self::between(&points[i - 1], &points[i + 1], points[i].0);
                GaugeCurves::combine(&[(&points[i].1, 1.0), (&between, -1.0)]).magnitude()
            })
            .collect();
        let departure = GaugeCurves::largest(&departures);
        Ok(Self { points, departure })
    }

    /// The registered blend at factor `f` of trajectories `a` and `b`
    /// (factor, curves, stretch) either side of it.
    fn between(a: &(f64, GaugeCurves, f64), b: &(f64, GaugeCurves, f64), f: f64) -> GaugeCurves {
        let t = (f - a.0) / (b.0 - a.0);
        let r = ((1.0 - t) * a.2.ln() + t * b.2.ln()).exp();
        GaugeCurves::combine(&[
            (&a.1.stretched(r / a.2), 1.0 - t),
            (&b.1.stretched(r / b.2), t),
        ])
    }

    /// The lowest and highest factor it spans [-].
    pub fn range(&self) -> (f64, f64) {
        (self.points[0].0, self.points[self.points.len() - 1].0)
    }

    /// The factors of its trajectories [-], rising.
    pub fn factors(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.0).collect()
    }

    /// The gauge curves at `factor` [-] (clamped to its range), and their
    /// estimated error (one standard deviation, per gauge).
    pub fn at(&self, factor: f64) -> (GaugeCurves, GaugeCurves) {
        let (lo, hi) = self.range();
        let f = factor.clamp(lo, hi);
        let n = self.points.len();
        let i = self.points.partition_point(|p| p.0 <= f).clamp(1, n - 1);
        let (a, b) = (&self.points[i - 1], &self.points[i]);
        let t = (f - a.0) / (b.0 - a.0);
        (
            Self::between(a, b, f),
            GaugeCurves::combine(&[(&self.departure, 4.0 * t * (1.0 - t))]),
        )
    }
}

/// A group's fitted factor on its route's flange friction.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionFit {
    /// The factor that fits best [-].
    pub factor: f64,
    /// Its 80 % interval [-] (an end at the range of the factors run
    /// where the likelihood does not fall so far within it).
    pub interval: (f64, f64),
    /// The factors of the surrogate's trajectories [-].
    pub tried: Vec<f64>,
    /// The surrogate's estimated error at the factor, the largest over
    /// the distance, of Sd, Sh, qR [m] ([`FrictionSurrogate`]): not in
    /// the likelihood; where it nears the gauges' noise, run a factor nearer.
    pub surrogate_error: [f64; 3],
}

/// The factor s on a group's flange friction that fits its wheelsets'
/// inspections `by_wheelset` (one list each) best on `surrogate`: every
/// wheelset at its own wear-rate factor, which is profiled out, D(s) =
/// Σ_i min over k_i of D_i(k_i; s), since the wear rate's level is each
/// wheelset's own while the flange friction moves the balance of flange
/// and tread wear (Sd against Sh and qR) the group shares; a flat prior
/// on s over the surrogate's range; its 80 % interval where D(s) − D(ŝ) ≤
/// [`CHI2_1_80`] (the profile likelihood's, as for k).
pub fn fit_flange_mu_factor(
    surrogate: &FrictionSurrogate,
    by_wheelset: &[Vec<Observation>],
    noise: &GaugeNoise,
) -> Result<FrictionFit> {
    if by_wheelset.iter().all(|l| l.is_empty()) {
        return Err(Error::Simulation(
            "a flange-friction fit needs an inspection".into(),
        ));
    }
    let d = |s: f64| {
        let (curves, _) = surrogate.at(s);
        by_wheelset
            .iter()
            .filter(|l| !l.is_empty())
            .map(|obs| least_deviance(&curves, obs, noise))
            .sum::<f64>()
    };
    let (factor, interval) = minimum_and_interval(&d, surrogate.range(), SHAPE_POINTS);
    let (_, error) = surrogate.at(factor);
    let largest = |g: usize| error.steps().map(|(_, e)| e[g]).fold(0.0, f64::max);
    Ok(FrictionFit {
        factor,
        interval,
        tried: surrogate.factors(),
        surrogate_error: std::array::from_fn(largest),
    })
}

/// The minimum of `d` on `range` (a coarse search over `points` even
/// steps, refined by golden section) and the interval about
/// it where `d` has risen less than [`CHI2_1_80`] (each end the first
/// coarse point beyond, refined by bisection; the range's end where `d`
/// does not rise so far).
fn minimum_and_interval(
    d: &dyn Fn(f64) -> f64,
    (lo, hi): (f64, f64),
    points: usize,
) -> (f64, (f64, f64)) {
    let at = |i: usize| lo + (hi - lo) * i as f64 / (points - 1) as f64;
    let coarse: Vec<f64> = (0..points).map(|i| d(at(i))).collect();
    let best = (0..points)
        .min_by(|&a, &b| coarse[a].total_cmp(&coarse[b]))
        .expect("search points");
    let x = golden_minimum(
        d,
        at(best.saturating_sub(1)),
        at((best + 1).min(points - 1)),
    );
    let d_min = d(x).min(coarse[best]);
    let rise = |u: f64| d(u) - d_min - CHI2_1_80;
    let below = (0..=best).rev().find(|&i| coarse[i] - d_min > CHI2_1_80);
    let above = (best..points).find(|&i| coarse[i] - d_min > CHI2_1_80);
    let lower = below.map_or(lo, |i| bisect(&rise, at(i), x));
    let upper = above.map_or(hi, |i| bisect(&rise, x, at(i)));
    (x, (lower, upper))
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
