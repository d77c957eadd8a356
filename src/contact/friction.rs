//! Friction at a wheel–rail contact: one coefficient for tread contact
//! and one for flange / gauge-face contact, blended smoothly by the
//! contact angle. With `flange = tread` this is constant μ. It models a
//! flange coating or flange lubrication (melnik-2020 eq. 11: μ₁ = 0.4 on the
//! tread, μ₂ = 0.1 on the flange) and a friction modifier on the rail's
//! gauge face (friction-modifiers-mining: μ 0.25 dry → 0.05 modified).
//!
//! melnik-2020 switches at 6 mm of wheelset shift, which it takes as contact
//! on the flange root; on S1002/60E1 1:40 the contact angle there is
//! 0.34–0.42 rad (5.5–6 mm), so the blend runs from 0.35 to 0.45 rad. The
//! angle, unlike the shift, tells the tread and flange patches of a
//! two-point contact apart.

use crate::error::{Result, check_range};

/// Contact angle where the blend from tread to flange friction starts [rad].
pub const FLANGE_BLEND_START: f64 = 0.35;
/// Contact angle where flange friction is reached [rad].
pub const FLANGE_BLEND_END: f64 = 0.45;

/// Wheelset shift beyond which melnik-2020's eq. 11 applies the flange coefficient [m].
pub const COATING_SWITCH_SHIFT: f64 = 0.006;
/// Width of the smooth step around that shift [m].
pub const COATING_SWITCH_WIDTH: f64 = 0.001;

/// What decides between tread and flange friction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlangeSwitch {
    /// Each patch by its contact angle (the default): tread and flange
    /// patches of a two-point contact get their own coefficients.
    ContactAngle,
    /// The wheelset's lateral shift relative to the rails, as melnik-2020
    /// eq. 11 writes it: beyond ±6 mm every contact of the wheelset takes
    /// the flange coefficient (smoothed over ±0.5 mm).
    WheelsetShift,
}

/// Friction coefficients of one wheel–rail pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// Coefficient of friction of tread (rail crown) contact [-].
    pub tread: f64,
    /// Coefficient of friction of flange (rail gauge face) contact [-].
    pub flange: f64,
    /// What selects the flange coefficient.
    pub switch: FlangeSwitch,
}

/// Rail surface states and the coefficient of friction each stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RailCondition {
    /// Dry rail: μ = 0.4 (the tread value of melnik-2020, eq. 11).
    Dry,
    /// Wet rail: μ = 0.2, the middle of the 0.1–0.3 usually quoted for wet steel on steel.
    Wet,
    /// Rail treated with a friction modifier: μ = 0.05 (friction-modifiers-mining).
    Modified,
}

impl RailCondition {
    /// The coefficient of friction of this state [-].
    pub fn mu(self) -> f64 {
        match self {
            Self::Dry => 0.4,
            Self::Wet => 0.2,
            Self::Modified => 0.05,
        }
    }
}

impl Friction {
    /// The same coefficient everywhere.
    pub fn constant(mu: f64) -> Result<Self> {
        Self::new(mu, mu)
    }

    /// Tread and flange coefficients, each in (0, 1].
    pub fn new(tread: f64, flange: f64) -> Result<Self> {
        check_range(
            "tread friction coefficient mu [-]",
            tread,
            1e-3,
            1.0,
            "a coefficient in (0, 1]",
        )?;
        check_range(
            "flange friction coefficient [-]",
            flange,
            1e-3,
            1.0,
            "a coefficient in (0, 1]",
        )?;
        Ok(Self {
            tread,
            flange,
            switch: FlangeSwitch::ContactAngle,
        })
    }

    /// This friction where the track lowers it: a top-of-rail friction
    /// modifier caps the tread coefficient, gauge-face lubrication the flange one.
    pub fn limited(self, top_of_rail: Option<f64>, gauge_face: Option<f64>) -> Self {
        Self {
            tread: top_of_rail.map_or(self.tread, |mu| self.tread.min(mu)),
            flange: gauge_face.map_or(self.flange, |mu| self.flange.min(mu)),
            switch: self.switch,
        }
    }

    /// The same coefficients switched as melnik-2020 eq. 11 does (by wheelset shift).
    pub fn switched_by_shift(self) -> Self {
        Self {
            switch: FlangeSwitch::WheelsetShift,
            ..self
        }
    }

    /// μ at a contact of angle `contact_angle` [rad] on a wheelset shifted
    /// `wheelset_shift` [m] relative to the rails (smoothstep blends).
    pub fn at(&self, contact_angle: f64, wheelset_shift: f64) -> f64 {
        let smoothstep = |x: f64, lo: f64, hi: f64| {
            let u = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
            u * u * (3.0 - 2.0 * u)
        };
        let w = match self.switch {
            FlangeSwitch::ContactAngle => {
                smoothstep(contact_angle, FLANGE_BLEND_START, FLANGE_BLEND_END)
            }
            FlangeSwitch::WheelsetShift => {
                let half = 0.5 * COATING_SWITCH_WIDTH;
                smoothstep(
                    wheelset_shift.abs(),
                    COATING_SWITCH_SHIFT - half,
                    COATING_SWITCH_SHIFT + half,
                )
            }
        };
        self.tread + w * (self.flange - self.tread)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// melnik-2020's coating: 0.4 on the tread (1/40 contact angle), 0.1 on
    /// the 70° flank, halfway at the middle of the blend, monotone between.
    #[test]
    fn coating_blend() {
        let f = Friction::new(0.4, 0.1).unwrap();
        assert_eq!(f.at(0.025, 0.0), 0.4);
        assert!((f.at(70f64.to_radians(), 0.0) - 0.1).abs() < 1e-15);
        assert!((f.at(0.4, 0.0) - 0.25).abs() < 1e-12);
        let mut prev = 1.0;
        for k in 0..=100 {
            let mu = f.at(0.3 + 0.002 * k as f64, 0.0);
            assert!(mu <= prev);
            prev = mu;
        }
        assert!(Friction::constant(0.0).is_err());
    }

    /// Track friction management only lowers the wheel's coefficients.
    #[test]
    fn track_limits() {
        let f = Friction::new(0.4, 0.3).unwrap();
        assert_eq!(f.limited(Some(0.05), None), Friction { tread: 0.05, ..f });
        // melnik-2020's literal switch: by wheelset shift, whatever the patch.
        let s = Friction::new(0.4, 0.1).unwrap().switched_by_shift();
        assert_eq!(s.at(1.2, 0.004), 0.4);
        assert!(
            (s.at(0.02, 0.007) - 0.1).abs() < 1e-15 && (s.at(0.02, -0.006) - 0.25).abs() < 1e-12
        );
        assert_eq!(f.limited(None, Some(0.5)), f);
        assert_eq!(RailCondition::Modified.mu(), 0.05);
    }
}
