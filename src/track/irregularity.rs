//! Rail-joint dips of jointed track (friction-modifiers-mining, eq. 13): at every joint the
//! rail deviates by `η(x) = (a/2)(1 − cos 2πx/L)` over the dip length L
//! after the joint, vertically (down) and laterally (towards the field
//! side, widening the gauge). friction-modifiers-mining measured L_z = 3 m, L_y = 6 m and
//! depths of 1–8 mm vertically, 1–4 mm laterally on small-radius curves.
//! Continuously welded rail has none.

use crate::error::{Result, check_range};

/// Joint dips on both rails, joints facing each other (square joints) or staggered by half a rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointDips {
    /// Rail length between joints [m]; 25 m is the common standard rail.
    pub spacing: f64,
    /// Vertical dip depth a_z [m].
    pub vertical_depth: f64,
    /// Vertical dip length L_z [m].
    pub vertical_length: f64,
    /// Lateral dip depth a_y [m].
    pub lateral_depth: f64,
    /// Lateral dip length L_y [m].
    pub lateral_length: f64,
    /// Joints of the right rail half a rail length behind the left's.
    pub staggered: bool,
}

/// Deviations of both rails from their design position at one place.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailDeviation {
    /// Lateral deviation of the left rail [m], positive towards +y (its field side).
    pub lateral_left: f64,
    /// Lateral deviation of the right rail [m], positive towards +y (its gauge side).
    pub lateral_right: f64,
    /// Vertical deviation of the left rail [m], positive up.
    pub vertical_left: f64,
    /// Vertical deviation of the right rail [m], positive up.
    pub vertical_right: f64,
}

impl RailDeviation {
    /// Lateral alignment: the mean lateral deviation of the two rails [m].
    pub fn alignment(&self) -> f64 {
        0.5 * (self.lateral_left + self.lateral_right)
    }

    /// Gauge deviation: widening of the gauge [m].
    pub fn gauge(&self) -> f64 {
        self.lateral_left - self.lateral_right
    }
}

impl JointDips {
    /// friction-modifiers-mining's jointed track: 25 m rails, square joints, dips 3 m / 6 m long.
    pub fn jointed_track(vertical_depth: f64, lateral_depth: f64) -> Result<Self> {
        let d = Self {
            spacing: 25.0,
            vertical_depth,
            vertical_length: 3.0,
            lateral_depth,
            lateral_length: 6.0,
            staggered: false,
        };
        d.validate()?;
        Ok(d)
    }

    /// Checks the dimensions.
    pub fn validate(&self) -> Result<()> {
        check_range(
            "joint spacing [m]",
            self.spacing,
            1.0,
            1000.0,
            "a rail length between 1 and 1000 m",
        )?;
        check_range(
            "vertical dip depth [m]",
            self.vertical_depth,
            0.0,
            0.05,
            "0 to 50 mm",
        )?;
        check_range(
            "lateral dip depth [m]",
            self.lateral_depth,
            0.0,
            0.05,
            "0 to 50 mm",
        )?;
        check_range(
            "vertical dip length [m]",
            self.vertical_length,
            0.1,
            self.spacing,
            "a dip shorter than the rail",
        )?;
        check_range(
            "lateral dip length [m]",
            self.lateral_length,
            0.1,
            self.spacing,
            "a dip shorter than the rail",
        )?;
        Ok(())
    }

    /// The dip η(x) of depth `a` and length `len` at distance `x` past the
    /// last joint, with its first and second derivatives along the track.
    fn dip(x: f64, a: f64, len: f64) -> [f64; 3] {
        if x >= len {
            return [0.0; 3];
        }
        let w = 2.0 * std::f64::consts::PI / len;
        let (sin, cos) = (w * x).sin_cos();
        [
            0.5 * a * (1.0 - cos),
            0.5 * a * w * sin,
            0.5 * a * w * w * cos,
        ]
    }

    /// Distances [m] past the last joint of the left and right rails at `s` [m].
    fn past_joint(&self, s: f64) -> [f64; 2] {
        let right_offset = if self.staggered {
            0.5 * self.spacing
        } else {
            0.0
        };
        [
            s.rem_euclid(self.spacing),
            (s - right_offset).rem_euclid(self.spacing),
        ]
    }

    /// Vertical deviation [m] of the left and right rails and its second
    /// derivative along the track [1/m] at `s` [m].
    pub fn vertical(&self, s: f64) -> ([f64; 2], [f64; 2]) {
        let d = self
            .past_joint(s)
            .map(|x| Self::dip(x, self.vertical_depth, self.vertical_length));
        ([-d[0][0], -d[1][0]], [-d[0][2], -d[1][2]])
    }

    /// Lateral deviation [m] of the left and right rails (positive towards
    /// +y) and its slope along the track [-] at `s` [m].
    pub fn lateral(&self, s: f64) -> ([f64; 2], [f64; 2]) {
        let d = self
            .past_joint(s)
            .map(|x| Self::dip(x, self.lateral_depth, self.lateral_length));
        ([d[0][0], -d[1][0]], [d[0][1], -d[1][1]])
    }

    /// Rail deviations at distance `s` [m] along the track.
    pub fn at(&self, s: f64) -> RailDeviation {
        let ((lateral, _), (vertical, _)) = (self.lateral(s), self.vertical(s));
        RailDeviation {
            lateral_left: lateral[0],
            lateral_right: lateral[1],
            vertical_left: vertical[0],
            vertical_right: vertical[1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dip is a full cosine: zero at the joint and after L, depth a at L/2.
    #[test]
    fn cosine_dip() {
        let d = JointDips::jointed_track(0.004, 0.002).unwrap();
        assert_eq!(d.at(0.0), RailDeviation::default());
        let mid = d.at(25.0 * 3.0 + 1.5);
        assert!(
            (mid.vertical_left + 0.004).abs() < 1e-15 && (mid.vertical_right + 0.004).abs() < 1e-15
        );
        let lat = d.at(3.0);
        assert!(
            (lat.lateral_left - 0.002).abs() < 1e-15
                && (lat.gauge() - 0.004).abs() < 1e-15
                && lat.alignment().abs() < 1e-15
        );
        assert_eq!(d.at(10.0), RailDeviation::default());
        assert!(JointDips::jointed_track(0.1, 0.0).is_err());
        // The vertical curvature is the second derivative of the dip.
        let (z, zz) = d.vertical(25.0 + 1.2);
        let h = 1e-4;
        let numeric = (d.vertical(25.0 + 1.2 + h).0[0] - 2.0 * z[0]
            + d.vertical(25.0 + 1.2 - h).0[0])
            / (h * h);
        assert!((numeric - zz[0]).abs() < 1e-5 && (z[0] - d.at(26.2).vertical_left).abs() < 1e-15);
        // The lateral slope is the first derivative of the lateral dip, both rails.
        let (_, slope) = d.lateral(52.0);
        for k in 0..2 {
            let numeric = (d.lateral(52.0 + h).0[k] - d.lateral(52.0 - h).0[k]) / (2.0 * h);
            assert!(
                (numeric - slope[k]).abs() < 1e-8,
                "rail {k}: {numeric} vs {}",
                slope[k]
            );
        }
        assert!(slope[0] > 0.0 && slope[1] < 0.0);
    }
}

/// Track quality classes of the US Federal Railroad Administration, whose
/// PSDs of alignment (lateral) irregularity are
/// `S(Ω) = k A Ω_c² / (Ω² (Ω² + Ω_c²))` with k = 0.25, Ω_c = 0.8245 rad/m
/// and A per class (V.K. Garg & R.V. Dukkipati, *Dynamics of Railway
/// Vehicle Systems*, 1984, Table 11.1; A in cm²·rad/m). Class 6 is the best
/// track. Over 1–70 m the alignment's standard deviation is 2.8 mm for
/// class 6, 4.2 mm for class 5 and 8.4 mm for class 4; melnik-2020's
/// medium-quality track has 3.0 mm (its Table 3). The levels `low`,
/// `medium` and `high` are classes 6, 5 and 4.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FraClass(pub u8);

/// Alignment roughness A_a of FRA classes 1–6 [cm²·rad/m].
const FRA_ALIGNMENT_A: [f64; 6] = [3.3634, 1.2107, 0.4128, 0.3027, 0.0762, 0.0339];
/// Cut-off wavenumber of the FRA spectra [rad/m].
const FRA_OMEGA_C: f64 = 0.8245;

impl FraClass {
    /// The class for a level name: `fra1`…`fra6`, or `low` (6), `medium` (5), `high` (4).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "low" => Some(Self(6)),
            "medium" => Some(Self(5)),
            "high" => Some(Self(4)),
            n => n
                .strip_prefix("fra")
                .and_then(|c| c.parse().ok())
                .filter(|c| (1..=6).contains(c))
                .map(Self),
        }
    }

    /// One-sided PSD of alignment [m²/(rad/m)] at wavenumber `omega` [rad/m].
    pub fn alignment_psd(self, omega: f64) -> f64 {
        let a = FRA_ALIGNMENT_A[(self.0.clamp(1, 6) - 1) as usize] * 1e-4;
        0.25 * a * FRA_OMEGA_C * FRA_OMEGA_C
            / (omega * omega * (omega * omega + FRA_OMEGA_C * FRA_OMEGA_C))
    }

    /// Variance of alignment between wavelengths `lambda_min` and `lambda_max` [m²] (the PSD's integral).
    pub fn alignment_variance(self, lambda_min: f64, lambda_max: f64) -> f64 {
        let (w1, w2) = (
            2.0 * std::f64::consts::PI / lambda_max,
            2.0 * std::f64::consts::PI / lambda_min,
        );
        let c = FRA_OMEGA_C;
        let primitive = |w: f64| -1.0 / (w * c * c) - (w / c).atan() / (c * c * c);
        let a = FRA_ALIGNMENT_A[(self.0.clamp(1, 6) - 1) as usize] * 1e-4;
        0.25 * a * c * c * (primitive(w2) - primitive(w1))
    }
}

/// Shortest and longest wavelengths of the random irregularity [m]: the
/// EN 13848 D1 and D2 bands (3–70 m) and the short waves down to 1 m.
pub const RANDOM_WAVELENGTHS: (f64, f64) = (1.0, 70.0);

/// A lateral alignment of both rails, tabulated and interpolated (cubic
/// Hermite) so that the lateral rate is continuous: a seeded random one
/// ([`Alignment::generate`]: a sum of cosines with random phases whose
/// amplitudes follow the FRA spectrum, every 0.25 m), or one sine wave on
/// straight track ([`Alignment::single_wave`], a stability run's kick).
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    step: f64,
    values: Vec<f64>,
}

/// Number of harmonics of the random alignment: fine enough that the
/// spectrum is sampled every 0.0065 rad/m.
const HARMONICS: usize = 960;
/// Grid of the tabulated alignment [m].
const GRID: f64 = 0.25;

impl Alignment {
    /// Alignment over `length` [m] for `class`, reproducible for a `seed`.
    pub fn generate(class: FraClass, length: f64, seed: u64) -> Result<Self> {
        use rand_chacha::rand_core::{Rng, SeedableRng};
        check_range("irregularity length [m]", length, 1.0, 1e5, "1 m to 100 km")?;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut uniform = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let (lmin, lmax) = RANDOM_WAVELENGTHS;
        let (w1, w2) = (
            2.0 * std::f64::consts::PI / lmax,
            2.0 * std::f64::consts::PI / lmin,
        );
        let dw = (w2 - w1) / HARMONICS as f64;
        // One wavenumber per band, jittered inside it so the sum does not repeat.
        let harmonics: Vec<(f64, f64, f64)> = (0..HARMONICS)
            .map(|k| {
                let w = w1 + (k as f64 + uniform()) * dw;
                let amplitude = (2.0 * class.alignment_psd(w) * dw).sqrt();
                (w, amplitude, 2.0 * std::f64::consts::PI * uniform())
            })
            .collect();
        let n = (length / GRID).ceil() as usize + 2;
        let values = (0..n)
            .map(|i| {
                let s = i as f64 * GRID;
                harmonics
                    .iter()
                    .map(|&(w, a, phase)| a * (w * s + phase).cos())
                    .sum()
            })
            .collect();
        Ok(Self { step: GRID, values })
    }

    /// One full sine wave `amplitude · sin(2π (s − start) / wavelength)` of
    /// both rails from `start` [m], aligned track elsewhere, over `length`
    /// [m], tabulated at a twentieth of the wavelength: lubricants-2022's kinematic
    /// excitation (a 1 m wave of 1–7 mm after 30 m).
    pub fn single_wave(start: f64, wavelength: f64, amplitude: f64, length: f64) -> Result<Self> {
        check_range("wave start [m]", start, 0.0, 1e5, "0 to 100 km")?;
        check_range("wavelength [m]", wavelength, 0.1, 100.0, "0.1 to 100 m")?;
        check_range(
            "wave amplitude [m]",
            amplitude,
            -0.02,
            0.02,
            "within ±20 mm",
        )?;
        check_range(
            "irregularity length [m]",
            length,
            start + wavelength,
            1e5,
            "beyond the wave's end, at most 100 km",
        )?;
        let step = wavelength / 20.0;
        let n = (length / step).ceil() as usize + 2;
        let values = (0..n)
            .map(|i| {
                let x = (i as f64 * step - start) / wavelength;
                if (0.0..=1.0).contains(&x) {
                    amplitude * (std::f64::consts::TAU * x).sin()
                } else {
                    0.0
                }
            })
            .collect();
        Ok(Self { step, values })
    }

    /// Lateral displacement of both rails [m] and its slope along the track [-] at `s` [m].
    pub fn at(&self, s: f64) -> (f64, f64) {
        let n = self.values.len();
        let u = (s / self.step).clamp(0.0, (n - 2) as f64);
        let i = (u as usize).min(n - 2); // u ≥ 0: truncation is the floor
        let f = u - i as f64;
        let v = |k: isize| self.values[k.clamp(0, n as isize - 1) as usize];
        let i = i as isize;
        let (p0, p1) = (v(i), v(i + 1));
        // Catmull–Rom tangents.
        let (m0, m1) = (0.5 * (v(i + 1) - v(i - 1)), 0.5 * (v(i + 2) - v(i)));
        let (f2, f3) = (f * f, f * f * f);
        let value = (2.0 * f3 - 3.0 * f2 + 1.0) * p0
            + (f3 - 2.0 * f2 + f) * m0
            + (-2.0 * f3 + 3.0 * f2) * p1
            + (f3 - f2) * m1;
        let slope = ((6.0 * f2 - 6.0 * f) * p0
            + (3.0 * f2 - 4.0 * f + 1.0) * m0
            + (-6.0 * f2 + 6.0 * f) * p1
            + (3.0 * f2 - 2.0 * f) * m1)
            / self.step;
        (value, slope)
    }

    /// The grid step [m] and the tabulated displacements [m] that `at` interpolates.
    pub(crate) fn samples(&self) -> (f64, &[f64]) {
        (self.step, &self.values)
    }

    /// Standard deviation of the tabulated alignment [m].
    pub fn std_dev(&self) -> f64 {
        let n = self.values.len() as f64;
        let mean = self.values.iter().sum::<f64>() / n;
        (self.values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
    }
}

#[cfg(test)]
mod random_tests {
    use super::*;

    /// The generated alignment has the spectrum's variance: over 20 km of
    /// the medium level (FRA class 5) its standard deviation is within 5 % of
    /// √∫S dΩ over 1–70 m (4.2 mm); the same seed gives the same track,
    /// another seed another.
    #[test]
    fn variance_matches_the_psd() {
        let class = FraClass::from_name("medium").unwrap();
        let track = Alignment::generate(class, 20_000.0, 1).unwrap();
        let expected = class.alignment_variance(1.0, 70.0).sqrt();
        assert!(
            (expected * 1e3 - 4.2).abs() < 0.05,
            "class 5 σ {} mm",
            expected * 1e3
        );
        assert!(
            (track.std_dev() / expected - 1.0).abs() < 0.05,
            "σ {} vs {}",
            track.std_dev(),
            expected
        );
        assert_eq!(
            Alignment::generate(class, 100.0, 1).unwrap().at(37.3),
            Alignment::generate(class, 100.0, 1).unwrap().at(37.3)
        );
        assert_ne!(
            Alignment::generate(class, 100.0, 2).unwrap().at(37.3),
            track.at(37.3)
        );
        assert_eq!(FraClass::from_name("fra6"), Some(FraClass(6)));
        assert_eq!(FraClass::from_name("fra7"), None);
    }

    /// The interpolated slope is the derivative of the interpolated value.
    #[test]
    fn slope_is_the_derivative() {
        let t = Alignment::generate(FraClass(4), 50.0, 3).unwrap();
        for s in [1.1, 7.77, 20.0, 33.3] {
            let h = 1e-5;
            let numeric = (t.at(s + h).0 - t.at(s - h).0) / (2.0 * h);
            assert!((numeric - t.at(s).1).abs() < 1e-6 * (1.0 + numeric.abs()) + 1e-9);
        }
    }
}
