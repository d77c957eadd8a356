//! Rail-joint dips of jointed track (seed 000, eq. 13): at every joint the
//! rail deviates by `η(x) = (a/2)(1 − cos 2πx/L)` over the dip length L
//! after the joint, vertically (down) and laterally (towards the field
//! side, widening the gauge). Seed 000 measured L_z = 3 m, L_y = 6 m and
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
    /// Seed 000's jointed track: 25 m rails, square joints, dips 3 m / 6 m long.
    pub fn seed000(vertical_depth: f64, lateral_depth: f64) -> Result<Self> {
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

    /// The dip η(x) of depth `a` and length `len` at distance `x` past the last joint.
    fn dip(x: f64, a: f64, len: f64) -> f64 {
        if x < len {
            0.5 * a * (1.0 - (2.0 * std::f64::consts::PI * x / len).cos())
        } else {
            0.0
        }
    }

    /// Rail deviations at distance `s` [m] along the track.
    pub fn at(&self, s: f64) -> RailDeviation {
        let past = |offset: f64| (s - offset).rem_euclid(self.spacing);
        let left = past(0.0);
        let right = past(if self.staggered {
            0.5 * self.spacing
        } else {
            0.0
        });
        RailDeviation {
            lateral_left: Self::dip(left, self.lateral_depth, self.lateral_length),
            lateral_right: -Self::dip(right, self.lateral_depth, self.lateral_length),
            vertical_left: -Self::dip(left, self.vertical_depth, self.vertical_length),
            vertical_right: -Self::dip(right, self.vertical_depth, self.vertical_length),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dip is a full cosine: zero at the joint and after L, depth a at L/2.
    #[test]
    fn cosine_dip() {
        let d = JointDips::seed000(0.004, 0.002).unwrap();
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
        assert!(JointDips::seed000(0.1, 0.0).is_err());
    }
}
