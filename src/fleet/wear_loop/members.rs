//! Members of a trajectory: the same wear history run again with its
//! largest step scaled a little (the loop's numerical spread: a 0.1 %
//! change of the step moves a limit by 2–13 %), and optionally on another
//! realisation of every section's random irregularities (the physical
//! spread of a route known only by its track class). Member 0 is the run
//! itself; the members' first-limit distances give the forecast's spread.

use super::{Forecast, LoopParameters, WearLoop, run_members};
use crate::backend::Backend;
use crate::contact::geometry::Track;
use crate::error::Result;
use crate::fleet::route::Route;
use crate::vehicle::Vehicle;

/// How many members each trajectory has, and what varies between them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Members {
    /// Members per trajectory, member 0 the run itself (1: no members).
    pub count: usize,
    /// Members 1… also run on their own realisation of every section's irregularities.
    pub seeds: bool,
}

impl Default for Members {
    fn default() -> Self {
        Self {
            count: 1,
            seeds: false,
        }
    }
}

/// Most members a trajectory may have.
pub const MAX_MEMBERS: usize = 100;

/// The factor on member `m`'s largest step [-]: 1 + 0.001·m with the sign
/// alternating (1, 1.001, 0.998, 1.003, 0.996, …), so the members straddle
/// the run's own step.
pub fn step_factor(m: usize) -> f64 {
    let sign = if m % 2 == 1 { 1.0 } else { -1.0 };
    1.0 + sign * 1e-3 * m as f64
}

/// Member `m`'s irregularity seed of a section whose own seed is `seed`:
/// the same for member 0, otherwise a seed far from every other section's
/// (a route's sections often take consecutive seeds).
pub fn member_seed(seed: u64, m: usize) -> u64 {
    // 2⁶⁴ / φ: consecutive members land far apart in the seed space.
    seed.wrapping_add((m as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

impl Members {
    /// Checks the count (1 to [`MAX_MEMBERS`]).
    pub fn checked(count: usize, seeds: bool) -> Result<Self> {
        crate::error::check_range(
            "members per trajectory [-]",
            count as f64,
            1.0,
            MAX_MEMBERS as f64,
            "1 to 100",
        )?;
        Ok(Self { count, seeds })
    }

    /// Member `m`'s route: `route` itself, or with `seeds` every section's
    /// irregularities drawn from the member's own seed.
    pub fn route(&self, route: &Route, m: usize) -> Route {
        let mut route = route.clone();
        if self.seeds && m > 0 {
            for sec in &mut route.sections {
                if let Some((_, seed)) = &mut sec.irregularities {
                    *seed = member_seed(*seed, m);
                }
            }
        }
        route
    }

    /// Member `m`'s loop parameters: `params` with the largest step scaled by [`step_factor`].
    pub fn params(&self, params: &LoopParameters, m: usize) -> LoopParameters {
        let mut p = params.clone();
        if m > 0 {
            p.max_step_depth *= step_factor(m);
        }
        p
    }

    /// The loops of every member of `vehicle` on `route` (member 0 first,
    /// exactly the loop of `params`).
    pub fn loops(
        &self,
        vehicle: &Vehicle,
        route: &Route,
        track: &Track,
        params: &LoopParameters,
    ) -> Result<Vec<WearLoop>> {
        (0..self.count)
            .map(|m| {
                WearLoop::new(
                    vehicle,
                    &self.route(route, m),
                    track.clone(),
                    self.params(params, m),
                )
            })
            .collect()
    }

    /// Each member's first limit of `vehicle` on `route` under `params`
    /// (`None`: none before its distance), all members in one lockstep
    /// batch on `backend` ([`run_members`]).
    pub fn first_limits(
        &self,
        vehicle: &Vehicle,
        route: &Route,
        track: &Track,
        params: &LoopParameters,
        backend: &dyn Backend,
    ) -> Result<Vec<Option<Forecast>>> {
        let loops = self.loops(vehicle, route, track, params)?;
        Ok(run_members(&loops, backend, |_, _, _| Ok(()))?
            .into_iter()
            .map(|e| e.forecast)
            .collect())
    }
}

/// The spread of the members' values: min / median / max, or P10 / P50 /
/// P90 where there are ten or more (linear between the order statistics,
/// Hyndman & Fan's type 7). A member without a value (`None`: it reaches
/// no limit) counts as beyond every other; a statistic that falls on one is `None`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Members counted.
    pub members: usize,
    /// The low, middle and high statistic.
    pub values: [Option<f64>; 3],
}

impl Spread {
    /// The spread of `values`, one per member.
    pub fn of(values: &[Option<f64>]) -> Self {
        let mut known: Vec<f64> = values.iter().flatten().copied().collect();
        known.sort_by(f64::total_cmp);
        let n = values.len();
        let quantile = |q: f64| -> Option<f64> {
            if n == 0 {
                return None;
            }
            let h = q * (n - 1) as f64;
            let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
            let (a, b) = (known.get(lo)?, known.get(hi)?);
            Some(a + (h - lo as f64) * (b - a))
        };
        let qs = if n >= 10 {
            [0.1, 0.5, 0.9]
        } else {
            [0.0, 0.5, 1.0]
        };
        Self {
            members: n,
            values: qs.map(quantile),
        }
    }

    /// What the three statistics are: `min/median/max` or `P10/P50/P90`.
    pub fn names(&self) -> [&'static str; 3] {
        if self.members >= 10 {
            ["P10", "P50", "P90"]
        } else {
            ["min", "median", "max"]
        }
    }
}

/// How a run's first limit stands against a reference's members — the
/// test a faster setting must pass (issue 23): its member 0 within the
/// reference members' [min, max] widened by 3 % of their median, on the
/// same limit (or on one of theirs where they disagree), and its own
/// members' spread no wider than 1.5 × the reference's + 2 % of the
/// reference median.
#[derive(Debug, Clone, PartialEq)]
pub struct SpreadCheck {
    /// The reference members' first-limit distances: min, median, max [m].
    pub reference: [f64; 3],
    /// The candidate's member 0 [m].
    pub candidate: f64,
    /// The candidate members' min and max [m].
    pub candidate_range: [f64; 2],
    /// Member 0 within the widened reference range.
    pub inside: bool,
    /// Member 0 on the reference's limit.
    pub same_limit: bool,
    /// The candidate's spread within the allowed width.
    pub narrow: bool,
}

/// Widening of the reference range, as a share of its median [-].
const WINDOW_WIDENING: f64 = 0.03;
/// The candidate's spread may be this many times the reference's …
const WIDTH_FACTOR: f64 = 1.5;
/// … plus this share of the reference median [-].
const WIDTH_ALLOWANCE: f64 = 0.02;

impl SpreadCheck {
    /// The check of `candidate`'s members (member 0 first) against
    /// `reference`'s; `None` where a member of either reaches no limit.
    pub fn of(reference: &[Option<Forecast>], candidate: &[Option<Forecast>]) -> Option<Self> {
        let sorted = |fs: &[Option<Forecast>]| -> Option<Vec<f64>> {
            let mut d: Vec<f64> = fs
                .iter()
                .map(|f| f.as_ref().map(|f| f.distance))
                .collect::<Option<_>>()?;
            d.sort_by(f64::total_cmp);
            Some(d)
        };
        let (r, c) = (sorted(reference)?, sorted(candidate)?);
        let first = candidate.first()?.as_ref()?;
        let median = Spread::of(&r.iter().map(|&x| Some(x)).collect::<Vec<_>>()).values[1]?;
        let (lo, hi) = (r[0], r[r.len() - 1]);
        let widen = WINDOW_WIDENING * median;
        let allowed = WIDTH_FACTOR * (hi - lo) + WIDTH_ALLOWANCE * median;
        let limits: Vec<_> = reference.iter().flatten().map(|f| f.limit).collect();
        Some(Self {
            reference: [lo, median, hi],
            candidate: first.distance,
            candidate_range: [c[0], c[c.len() - 1]],
            inside: (lo - widen..=hi + widen).contains(&first.distance),
            same_limit: limits.contains(&first.limit),
            narrow: c[c.len() - 1] - c[0] <= allowed,
        })
    }

    /// All three hold.
    pub fn passes(&self) -> bool {
        self.inside && self.same_limit && self.narrow
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_straddle_the_step() {
        assert_eq!(step_factor(0), 1.0);
        assert!((step_factor(1) - 1.001).abs() < 1e-15);
        assert!((step_factor(2) - 0.998).abs() < 1e-15);
        assert!((step_factor(3) - 1.003).abs() < 1e-15);
        assert_eq!(member_seed(7, 0), 7);
        assert_ne!(member_seed(7, 1), member_seed(8, 0));
    }

    #[test]
    fn spread_is_min_median_max_then_deciles() {
        let s = Spread::of(&[Some(3.0), Some(1.0), Some(2.0), Some(5.0)]);
        assert_eq!(s.values, [Some(1.0), Some(2.5), Some(5.0)]);
        assert_eq!(s.names(), ["min", "median", "max"]);
        // 1…11: type 7's P10 = 1 + 0.1·10 = 2, P50 = 6, P90 = 10.
        let v: Vec<Option<f64>> = (1..=11).map(|i| Some(f64::from(i))).collect();
        let s = Spread::of(&v);
        assert_eq!(s.values, [Some(2.0), Some(6.0), Some(10.0)]);
        assert_eq!(s.names()[0], "P10");
        // A member reaching no limit lies beyond the others.
        let s = Spread::of(&[Some(1.0), None, Some(2.0)]);
        assert_eq!(s.values, [Some(1.0), Some(2.0), None]);
    }
}
