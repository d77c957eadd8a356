//! The S1002 wheel profile from its analytic section definition
//! (EN 13715 / UIC 510-2): eight sections A–H of the radial height F(s)
//! [mm] above the taping line, s [mm] lateral from the taping line, field
//! side positive, flange back at s = −70.
//!
//! Coefficients as published with the standard's section formulas (the
//! text credited to H. Netter, DLR, reproduced in several public
//! sources); continuity at the section boundaries is better than 1.2e-4 mm.

use super::{Profile, ProfileKind};

/// Section limits [mm], from the flange back to the field side: H G F E D C B A.
const LIMITS: [f64; 9] = [
    -70.0,
    -62.764705882,
    -49.662510381,
    -39.764473993,
    -38.426669071,
    -35.0,
    -26.0,
    32.15796,
    60.0,
];

/// Radial height F [mm] above the taping line at lateral position `s` [mm]
/// (clamped to the profile's extent −70…60 mm).
pub fn height_mm(s: f64) -> f64 {
    let s = s.clamp(LIMITS[0], LIMITS[8]);
    let arc_convex = |a: f64, b: f64, c: f64| a + (b * b - (s + c) * (s + c)).max(0.0).sqrt();
    if s < LIMITS[1] {
        // H: flange back, arc R20.5.
        arc_convex(9.519259302, 20.5, 49.5)
    } else if s < LIMITS[2] {
        // G: flange tip, arc R12 (F = 28 at s = −55).
        arc_convex(16.0, 12.0, 55.0)
    } else if s < LIMITS[3] {
        // F: arc R20.
        arc_convex(8.834924130, 20.0, 58.558326413)
    } else if s < LIMITS[4] {
        // E: the 70° flange flank.
        -93.576667419 - 2.747477419 * s
    } else if s < LIMITS[5] {
        // D: flange root, concave arc R13.
        16.446
            - (13.0f64 * 13.0 - (s + 26.210665) * (s + 26.210665))
                .max(0.0)
                .sqrt()
    } else if s < LIMITS[6] {
        // C: polynomial of degree 7.
        let c = [
            -4.320221063e3,
            -1.038384026e3,
            -1.065501873e2,
            -6.051367875,
            -2.054332446e-1,
            -4.169739389e-3,
            -4.687195829e-5,
            -2.252755540e-7,
        ];
        c.iter().rev().fold(0.0, |acc, k| acc * s + k)
    } else if s < LIMITS[7] {
        // B: tread, polynomial of degree 8.
        let c = [
            0.0,
            -3.358537058e-2,
            1.565681624e-3,
            -2.810427944e-5,
            5.844240864e-8,
            -1.562379023e-8,
            5.309217349e-15,
            -5.957839843e-12,
            2.646656573e-13,
        ];
        c.iter().rev().fold(0.0, |acc, k| acc * s + k)
    } else {
        // A: outer tread, a 1:15 line.
        1.364323640 - 0.066666667 * s
    }
}

/// Lateral sampling step [mm] of the built-in profile: fine enough that the
/// spline reproduces the 12 mm flange-tip arc to well under a micrometre.
const STEP_MM: f64 = 0.1;

/// The new S1002 wheel profile, sampled every 0.1 mm (section limits included).
pub fn s1002() -> Profile {
    let mut pts = Vec::new();
    for w in LIMITS.windows(2) {
        let n = ((w[1] - w[0]) / STEP_MM).ceil() as usize;
        let first = if pts.is_empty() { 0 } else { 1 };
        for k in first..=n {
            let s = w[0] + (w[1] - w[0]) * k as f64 / n as f64;
            pts.push((s * 1e-3, height_mm(s) * 1e-3));
        }
    }
    Profile::new("S1002", ProfileKind::Wheel, &pts)
        .expect("the S1002 definition is a valid profile")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sections join: jumps below 2e-4 mm (the published coefficients'
    /// rounding; 1.2e-4 mm at D/C per the reference header).
    #[test]
    fn sections_are_continuous() {
        for &s in &LIMITS[1..8] {
            let jump = (height_mm(s - 1e-9) - height_mm(s + 1e-9)).abs();
            assert!(jump < 2e-4, "jump {jump} mm at s = {s}");
        }
    }

    /// Key points of the definition: taping line F = 0, flange tip
    /// F = 28 mm at s = −55, flange back F = 9.519 mm at s = −70.
    #[test]
    fn defining_points() {
        assert!(height_mm(0.0).abs() < 1e-12);
        assert!((height_mm(-55.0) - 28.0).abs() < 1e-9);
        assert!((height_mm(-70.0) - 9.519259302).abs() < 1e-9);
        // The flank of section E rises at 70° (tan 70° = 2.7475).
        assert!((2.747477419f64.atan().to_degrees() - 70.0).abs() < 1e-6);
    }
}
