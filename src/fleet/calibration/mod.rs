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
//! at k·x (smoothed over a few steps, linear between them, extrapolated
//! past its last step along its last slope) on the wheel whose flange
//! wears — the thinner Sd at the trajectory's end, the wheel a history's
//! rows give (docs/guide/fleet-inputs.md) — plus independent Gaussian measurement noise of
//! each gauge's own standard deviation ([`GaugeNoise`]). The fit
//! minimises D(k) = Σ over inspections and gauges of (residual / σ)²
//! (−2 log-likelihood up to a constant) over ln k, with a flat prior on
//! ln k between 1/20 and 20; its 80 % interval is where D(k) − D(k̂) ≤
//! 1.642, the 80 % quantile of χ² with one degree of freedom (the profile
//! likelihood's interval, Wilks).
//!
//! A group's wheelsets have factors of their own about the group's, with
//! a log-normal spread: ln k_i ~ N(ln k, τ²). The group's factor
//! ([`fit_group`]) is the centre of that spread, from its wheelsets' own
//! fits (their random-effects mean, so that their scatter widens its
//! interval), τ estimated from them ([`wheelset_spread`]); where τ is 0,
//! the pooled fit of all their inspections. A wheelset's own factor
//! ([`fit_wheelset_factor`]) has its group's spread as prior: its posterior mode and
//! interval come from its own inspections' D(k_i) plus the prior's
//! ((ln k_i − ln k)/τ)², so a wheelset with few inspections stays near its
//! group and one with many follows its own wheels.
//!
//! `fit.rs` holds the fits, `study.rs` a fleet's calibration to its
//! measurement history (every group and wheelset, the hold-out check)
//! and the calibration file it makes.

mod fit;
mod study;

pub use fit::{
    CHI2_1_80, FACTOR_RANGE, FactorFit, FrictionFit, FrictionSurrogate, GaugeCurves, GaugeNoise,
    GroupFit, Observation, fit_factor, fit_flange_mu_factor, fit_group, fit_wheelset_factor,
    measured_wheel, wheelset_spread,
};
pub use study::{Calibration, GroupCalibration, HeldOut, WheelsetCalibration, calibrate};
