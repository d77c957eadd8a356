//! Resistive torque of an axlebox's tapered-roller bearing unit, by the
//! model of lubricants-2022 (Friction Issues over the Railway Wheels-Axis Assembly Motion, Lubricants 2022, §4.6, after
//! SKF's friction model as given there, Eqs. 10–28):
//! `M = M_rr + M_sl + M_seal + M_drag`, the rolling torque
//! `M_rr = Φ_ish Φ_rs G_rr (ν n)^0.6` (inlet shear heating and
//! starvation), the sliding torque `M_sl = G_sl μ_sl` (boundary and EHL
//! friction weighted by Φ_bl), the seals' `K_S1 d_s^β + K_S2` and a drag
//! torque equal to it. The bearing's load follows the paper: radial
//! `F_R = √(F_z² + T_x²)`, taken at least the static axlebox load `G`,
//! turned into the mean radial and axial loads `K_r = 1.3 F_RG`,
//! `K_a = 0.1 F_RG` (payload, dynamic radial and axial factors 1, 1.3,
//! 0.1) and the corrected radial load `F_RC = K_r + 2 f_c K_a`,
//! `f_c = h D_a / l`; the axial force is the wheel's lateral force Y.
//! The formulae are in the paper's units (N, mm, rpm, N mm); the public
//! API is SI.

use crate::error::{Result, check_range};
use serde::Deserialize;

/// Replenishment/starvation constant for grease lubrication (lubricants-2022, Eq. 21).
const K_RS: f64 = 6e-8;
/// Geometric constant of tapered roller bearings in the starvation factor (Eq. 21).
const K_Z: f64 = 6.0;
/// Rolling-torque geometric constants of tapered roller bearings (Eq. 22).
const R1: f64 = 2.31e-6;
const R2: f64 = 10.9;
/// Sliding-torque geometric constants of tapered roller bearings (Eq. 25).
const S1: f64 = 0.019;
const S2: f64 = 2.0;
/// Sliding friction under boundary lubrication and in full EHL (Eq. 26).
const MU_BL: f64 = 0.12;
const MU_EHL: f64 = 0.002;
/// Seal torque constants `K_S1 d_s^β + K_S2` [N mm] (Eq. 28).
const K_S1: f64 = 0.057;
const K_S2: f64 = 50.0;
const BETA: f64 = 2.0;
/// Limit of K_a / F_RC between the two axial load factors, and the factors (Eq. 23).
const E_LIMIT: f64 = 0.43;
const Y_LOW: f64 = 1.6;
const Y_HIGH: f64 = 2.3;
/// Dynamic radial factor (payload and traction factors are 1) (Eq. 14).
const DYNAMIC_RADIAL: f64 = 1.3;
/// Dynamic axial factor (Eq. 15).
const DYNAMIC_AXIAL: f64 = 0.1;
/// Factor h of a load acting near the bearing's middle plane (Eq. 17).
const H_FACTOR: f64 = 0.1;

/// An axlebox bearing unit: geometry and grease.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bearing {
    /// Bore (shaft) diameter d = D_a [m]; lubricants-2022: 130 mm.
    pub bore: f64,
    /// Outer diameter D [m]; lubricants-2022: 230 mm.
    pub outer: f64,
    /// Seal counterface diameter d_s [m]; lubricants-2022: 152 mm.
    pub seal_diameter: f64,
    /// Distance between the unit's two load centres l [m]; lubricants-2022: 150 mm.
    pub load_centre_distance: f64,
    /// Kinematic viscosity of the grease's base oil ν [m²/s]; lubricants-2022: 130 mm²/s (20 °C).
    pub viscosity: f64,
}

impl Default for Bearing {
    /// The tapered-roller unit of lubricants-2022's Y25 wagon.
    fn default() -> Self {
        Self {
            bore: 0.130,
            outer: 0.230,
            seal_diameter: 0.152,
            load_centre_distance: 0.150,
            viscosity: 130e-6,
        }
    }
}

/// The forces on one axlebox bearing [N].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingLoad {
    /// Vertical wheel load F_z [N].
    pub vertical: f64,
    /// Longitudinal (circumferential) force of the wheel T_x [N].
    pub longitudinal: f64,
    /// Lateral force of the wheel, the bearing's axial force F_a [N].
    pub lateral: f64,
    /// Static axlebox load G = (axle load − wheelset weight)/2 [N], the
    /// least radial load the rating takes (0: none).
    pub static_axlebox: f64,
}

/// The resistive torque of one bearing and its parts [N m].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BearingTorque {
    /// Rotational speed [rpm].
    pub speed_rpm: f64,
    /// Rolling torque M_rr [N m].
    pub rolling_nm: f64,
    /// Sliding torque M_sl [N m].
    pub sliding_nm: f64,
    /// Seal torque M_seal [N m].
    pub seal_nm: f64,
    /// Drag torque M_drag [N m] (taken equal to the seals').
    pub drag_nm: f64,
    /// The sum M [N m].
    pub total_nm: f64,
}

impl BearingTorque {
    /// Power the bearing dissipates [W].
    pub fn power(&self) -> f64 {
        self.total_nm * self.speed_rpm * std::f64::consts::TAU / 60.0
    }
}

/// The optional `[bearing]` table of a vehicle file (lubricants-2022's unit by default).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BearingSpec {
    bore_mm: f64,
    outer_mm: f64,
    seal_diameter_mm: f64,
    load_centre_distance_mm: f64,
    viscosity_mm2_per_s: f64,
}

impl BearingSpec {
    pub(super) fn bearing(&self, file: &str) -> Result<Bearing> {
        let check = |field: &str, v: f64, lo: f64, hi: f64| {
            super::positive(file, &format!("bearing.{field}"), v, lo, hi)
        };
        let bore = check("bore_mm", self.bore_mm, 50.0, 300.0)?;
        let outer = check("outer_mm", self.outer_mm, bore + 10.0, 600.0)?;
        Ok(Bearing {
            bore: bore * 1e-3,
            outer: outer * 1e-3,
            seal_diameter: check("seal_diameter_mm", self.seal_diameter_mm, bore, outer)? * 1e-3,
            load_centre_distance: check(
                "load_centre_distance_mm",
                self.load_centre_distance_mm,
                10.0,
                1000.0,
            )? * 1e-3,
            viscosity: check(
                "viscosity_mm2_per_s",
                self.viscosity_mm2_per_s,
                1.0,
                10_000.0,
            )? * 1e-6,
        })
    }
}

impl Bearing {
    /// The resistive torque at the wheel's angular speed `omega` [rad/s] under `load`.
    pub fn torque(&self, omega: f64, load: &BearingLoad) -> Result<BearingTorque> {
        check_range(
            "wheel angular speed [rad/s]",
            omega,
            0.0,
            1e4,
            "0 to 10 000 rad/s",
        )?;
        check_range("vertical load [N]", load.vertical, 0.0, 1e7, "0 to 10 MN")?;
        check_range(
            "longitudinal force [N]",
            load.longitudinal,
            -1e7,
            1e7,
            "within ±10 MN",
        )?;
        check_range(
            "lateral force [N]",
            load.lateral,
            -1e7,
            1e7,
            "within ±10 MN",
        )?;
        check_range(
            "static axlebox load [N]",
            load.static_axlebox,
            0.0,
            1e7,
            "0 to 10 MN",
        )?;
        // The paper's units: mm, N, rpm, mm²/s, N mm.
        let (d, big_d) = (self.bore * 1e3, self.outer * 1e3);
        let dm = 0.5 * (d + big_d);
        let nu = self.viscosity * 1e6;
        let n = omega * 60.0 / std::f64::consts::TAU;
        let radial = load
            .vertical
            .hypot(load.longitudinal)
            .max(load.static_axlebox);
        let k_r = DYNAMIC_RADIAL * radial;
        let k_a = DYNAMIC_AXIAL * radial;
        let f_c = H_FACTOR * d / (self.load_centre_distance * 1e3);
        let f_rc = k_r + 2.0 * f_c * k_a;
        let y_b = if k_a <= E_LIMIT * f_rc { Y_LOW } else { Y_HIGH };
        let f_a = load.lateral.abs();
        let phi_ish = 1.0 / (1.0 + 1.84e-9 * (n * dm).powf(1.28) * nu.powf(0.64));
        let phi_rs = (-K_RS * nu * n * (d + big_d) * (K_Z / (2.0 * (big_d - d))).sqrt()).exp();
        let g_rr = R1 * dm.powf(2.38) * (f_rc + R2 * y_b * f_a).powf(0.31);
        let rolling = phi_ish * phi_rs * g_rr * (nu * n).powf(0.6);
        let g_sl = S1 * dm.powf(0.82) * (f_rc + S2 * y_b * f_a);
        let phi_bl = (-2.6e-8 * (n * nu).powf(1.4) * dm).exp();
        let sliding = g_sl * (phi_bl * MU_BL + (1.0 - phi_bl) * MU_EHL);
        let seal = K_S1 * (self.seal_diameter * 1e3).powf(BETA) + K_S2;
        let drag = seal;
        Ok(BearingTorque {
            speed_rpm: n,
            rolling_nm: rolling * 1e-3,
            sliding_nm: sliding * 1e-3,
            seal_nm: seal * 1e-3,
            drag_nm: drag * 1e-3,
            total_nm: (rolling + sliding + seal + drag) * 1e-3,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seal torque is the paper's constant: 0.057 · 152² + 50 = 1 367 N mm.
    #[test]
    fn seal_torque_from_the_constants() {
        let load = BearingLoad {
            vertical: 50e3,
            longitudinal: 0.0,
            lateral: 0.0,
            static_axlebox: 0.0,
        };
        let t = Bearing::default().torque(30.0, &load).unwrap();
        assert!((t.seal_nm - 1.366_928).abs() < 1e-6, "{}", t.seal_nm);
        assert_eq!(t.drag_nm, t.seal_nm);
        // At rest only the sliding torque under boundary lubrication is left
        // beside the seals: 0.12 · 0.019 · 180^0.82 · 1.3173 · 50 kN.
        let rest = Bearing::default().torque(0.0, &load).unwrap();
        let f_rc = 1.3 * 50e3 + 2.0 * 0.1 * 130.0 / 150.0 * 0.1 * 50e3;
        let expected = 0.12 * 0.019 * 180f64.powf(0.82) * f_rc * 1e-3;
        assert!(rest.rolling_nm.abs() < 1e-12);
        assert!((rest.sliding_nm - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn bad_speed_is_an_error() {
        let load = BearingLoad {
            vertical: 50e3,
            longitudinal: 0.0,
            lateral: 0.0,
            static_axlebox: 0.0,
        };
        assert!(Bearing::default().torque(f64::NAN, &load).is_err());
        assert!(Bearing::default().torque(-1.0, &load).is_err());
    }
}
