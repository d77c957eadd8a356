//! Equivalent conicity from the rolling-radius difference function Δr(y),
//! by the kinematic-oscillation (Klingel) integration accepted by EN 15302:
//! the free wheelset obeys `y'' = −Δr(y) / (2 e0 r0)` along the track; for
//! an oscillation of amplitude `ŷ` (half its peak-to-peak, which centres
//! asymmetric Δr functions on their own mean) the wavelength λ gives
//! `tan γe = e0 r0 (2π/λ)²`, the conicity of the cone wheelset with the same
//! wavelength (Klingel: λ = 2π √(r0 e0 / γ)). The result does not depend on
//! e0 and r0; they set the reported wavelength.

use crate::error::{Error, Result};

/// The kinematic wheelset the wavelength refers to.
#[derive(Debug, Clone, Copy)]
pub struct KinematicWheelset {
    /// Half the lateral distance between the contact points [m]; EN 15302 uses 2e0 = 1.500 m for standard gauge.
    pub e0: f64,
    /// Nominal rolling radius [m]; 0.46 m in the EN 15302 benchmark.
    pub r0: f64,
}

impl Default for KinematicWheelset {
    fn default() -> Self {
        Self { e0: 0.75, r0: 0.46 }
    }
}

/// Equivalent conicity at one amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquivalentConicity {
    /// Amplitude ŷ [m]: half the peak-to-peak lateral motion.
    pub amplitude: f64,
    /// Equivalent conicity tan γe [-].
    pub conicity: f64,
    /// Kinematic wavelength λ [m]; infinite where the amplitude lies inside a band of zero Δr.
    pub wavelength: f64,
    /// Lateral position of the oscillation's centre [m] (midway between its turning points).
    pub centre: f64,
}

/// A Δr function sampled at increasing y, linearly interpolated.
struct DeltaR<'a> {
    pts: &'a [(f64, f64)],
}

impl DeltaR<'_> {
    fn at(&self, y: f64) -> Option<f64> {
        let p = self.pts;
        if !(y >= p[0].0 && y <= p[p.len() - 1].0) {
            return None;
        }
        let i = p.partition_point(|q| q.0 <= y).clamp(1, p.len() - 1);
        let (a, b) = (p[i - 1], p[i]);
        Some(a.1 + (b.1 - a.1) * (y - a.0) / (b.0 - a.0))
    }
}

/// The lower turning point and the half-period [m of track] of the
/// oscillation released at rest from `y2`, or `None` if it leaves the
/// tabulated range.
fn half_period(dr: &DeltaR, y2: f64, k: f64, step: f64) -> Option<(f64, f64)> {
    let acc = |y: f64| dr.at(y).map(|d| -k * d);
    let rk4 = |y: f64, v: f64, h: f64| -> Option<(f64, f64)> {
        let a1 = acc(y)?;
        let a2 = acc(y + 0.5 * h * v)?;
        let a3 = acc(y + 0.5 * h * v + 0.25 * h * h * a1)?;
        let a4 = acc(y + h * v + 0.5 * h * h * a2)?;
        Some((
            y + h * v + h * h * (a1 + a2 + a3) / 6.0,
            v + h * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0,
        ))
    };
    let (mut y, mut v, mut x) = (y2, 0.0, 0.0);
    for _ in 0..200_000 {
        let (yn, vn) = rk4(y, v, step)?;
        if v < 0.0 && vn >= 0.0 {
            // The velocity returns to zero inside this step: bisect the step length.
            let (mut lo, mut hi) = (0.0, step);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if rk4(y, v, mid)?.1 < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let s = 0.5 * (lo + hi);
            return Some((rk4(y, v, s)?.0, x + s));
        }
        (y, v, x) = (yn, vn, x + step);
    }
    None
}

/// The interval [lo, hi] where Δr, rising through zero nearest to y = 0,
/// is zero (a single point for a strictly rising Δr, a band for wheels with
/// a cylindrical zone).
fn zero_set(p: &[(f64, f64)]) -> Option<(f64, f64)> {
    let root = |a: (f64, f64), b: (f64, f64)| {
        if b.1 == a.1 {
            a.0
        } else {
            a.0 + (b.0 - a.0) * (-a.1) / (b.1 - a.1)
        }
    };
    let mut best: Option<(f64, f64)> = None;
    let mut i = 0;
    while i + 1 < p.len() {
        if p[i].1 < 0.0 && p[i + 1].1 >= 0.0 {
            // Walk over exact zeros to the first positive sample.
            let mut j = i + 1;
            while j < p.len() && p[j].1 == 0.0 {
                j += 1;
            }
            if j == p.len() {
                break;
            }
            let lo = root(p[i], p[i + 1]);
            let hi = root(p[j - 1], p[j]);
            let mid = 0.5 * (lo + hi);
            if best.is_none_or(|(a, b)| mid.abs() < (0.5 * (a + b)).abs()) {
                best = Some((lo, hi));
            }
            i = j;
        } else {
            i += 1;
        }
    }
    best
}

/// Equivalent conicity of Δr function `delta_r` (points (y, Δr) [m],
/// increasing y) at amplitude `amplitude` [m].
pub fn equivalent_conicity(
    delta_r: &[(f64, f64)],
    amplitude: f64,
    ws: KinematicWheelset,
) -> Result<EquivalentConicity> {
    if delta_r.len() < 3 || delta_r.windows(2).any(|w| !(w[1].0 > w[0].0)) {
        return Err(Error::Parameter {
            name: "Δr function",
            value: delta_r.len() as f64,
            expected: "at least 3 points with strictly increasing y",
        });
    }
    if !(amplitude > 0.0) {
        return Err(Error::Parameter {
            name: "amplitude [m]",
            value: amplitude,
            expected: "a positive amplitude",
        });
    }
    let dr = DeltaR { pts: delta_r };
    let k = 1.0 / (2.0 * ws.e0 * ws.r0);
    let (zero_lo, zero_hi) = zero_set(delta_r).ok_or(Error::Parameter {
        name: "Δr function",
        value: delta_r.len() as f64,
        expected: "a Δr that rises through zero (a wheelset that centres itself)",
    })?;
    let centre = 0.5 * (zero_lo + zero_hi);
    if amplitude <= 0.5 * (zero_hi - zero_lo) {
        // Inside a band where Δr vanishes there is no restoring force: no oscillation, zero conicity.
        return Ok(EquivalentConicity {
            amplitude,
            conicity: 0.0,
            wavelength: f64::INFINITY,
            centre,
        });
    }
    let y_max = delta_r[delta_r.len() - 1].0;
    // Half peak-to-peak amplitude of the oscillation released at y2; None when it leaves the table.
    let amp_of = |y2: f64| -> Option<(f64, f64, f64)> {
        let secant = dr.at(y2)? / (2.0 * (y2 - centre));
        if !(secant > 0.0) {
            return None;
        }
        let lambda = 2.0 * std::f64::consts::PI * (1.0 / (2.0 * k * secant)).sqrt();
        let (y1, half) = half_period(&dr, y2, k, lambda / 4000.0)?;
        Some((0.5 * (y2 - y1), y1, half))
    };
    // Bisection on the release point; beyond the table counts as too large.
    let (mut lo, mut hi) = (zero_hi, y_max);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        match amp_of(mid) {
            Some((a, _, _)) if a < amplitude => lo = mid,
            _ => hi = mid,
        }
        if hi - lo < 1e-12 {
            break;
        }
    }
    let (amp, y1, half) = amp_of(lo)
        .filter(|(a, _, _)| (a - amplitude).abs() < 1e-6 * amplitude.max(1e-3))
        .ok_or(Error::Parameter {
            name: "amplitude [m]",
            value: amplitude,
            expected: "an amplitude whose oscillation stays inside the tabulated Δr range",
        })?;
    let wavelength = 2.0 * half;
    let omega = 2.0 * std::f64::consts::PI / wavelength;
    Ok(EquivalentConicity {
        amplitude: amp,
        conicity: ws.e0 * ws.r0 * omega * omega,
        wavelength,
        centre: 0.5 * (lo + y1),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cone wheelset, Δr = 2γy, has γe = γ at every amplitude and
    /// Klingel's wavelength 2π√(r0 e0/γ): 27.1 m at γ = 0.025 with
    /// r0 = 0.61 m and e0 = 0.76 m (the free wheelset of the design notes).
    #[test]
    fn cone_wheelset_is_exact() {
        let gamma = 0.025;
        let pts: Vec<(f64, f64)> = (-150..=150)
            .map(|i| (i as f64 * 1e-4, 2.0 * gamma * i as f64 * 1e-4))
            .collect();
        let ws = KinematicWheelset { e0: 0.76, r0: 0.61 };
        for amp in [1e-3, 3e-3, 6e-3] {
            let c = equivalent_conicity(&pts, amp, ws).unwrap();
            assert!((c.conicity - gamma).abs() < 1e-6, "γe {}", c.conicity);
            assert!((c.wavelength - 27.1).abs() < 0.05, "λ {}", c.wavelength);
        }
        assert!(equivalent_conicity(&pts, 0.02, ws).is_err());
    }
}
