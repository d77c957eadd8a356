//! Wear laws: how much material a contact removes for the energy it
//! dissipates or the sliding it sees. Every law here gives the **mass worn
//! per metre rolled** [kg/m] of one contact element (local laws) or of a
//! whole patch (the BRR law, which is defined on the patch's T-gamma);
//! the same mass leaves the wheel (spread over its circumference) and the
//! rail (spread over the length rolled), see [`super::distribute`].
//! Density of wheel and rail steel: [`STEEL_DENSITY`].

use crate::error::{Error, Result};

/// Density of wheel and rail steel [kg/m³].
pub const STEEL_DENSITY: f64 = 7850.0;

/// µg per (m · mm²) in kg per (m · m²).
pub const UG_PER_M_MM2: f64 = 1e-9 / 1e-6;
/// µg in kg.
pub const KG_PER_UG: f64 = 1e-9;
/// N/m² in N/mm².
pub const N_MM2_PER_PA: f64 = 1e-6;

/// The wear laws' published breakpoints and coefficients, defined once
/// here for the CPU and, through the generated prelude, for the
/// `fastsim_strips` kernel (their sources: [`WearLaw`]).
pub mod regimes {
    /// USFD: Tγ/A where the mild regime ends [N/mm²].
    pub const USFD_MILD_END: f64 = 10.4;
    /// USFD: slope of the mild regime [µg/m/mm² per N/mm²].
    pub const USFD_MILD_SLOPE: f64 = 5.3;
    /// USFD: the severe plateau [µg/m/mm²].
    pub const USFD_SEVERE: f64 = 55.0;
    /// USFD: Tγ/A where the catastrophic regime starts [N/mm²].
    pub const USFD_CATASTROPHIC_FROM: f64 = 77.2;
    /// USFD: slope of the catastrophic line [µg/m/mm² per N/mm²].
    pub const USFD_CATASTROPHIC_SLOPE: f64 = 61.9;
    /// USFD: offset of the catastrophic line [µg/m/mm²].
    pub const USFD_CATASTROPHIC_OFFSET: f64 = 4778.7;
    /// BRR: T-gamma where the mild regime ends [N].
    pub const BRR_MILD_END: f64 = 100.0;
    /// BRR: slope of the mild regime [µg/m per N].
    pub const BRR_MILD_SLOPE: f64 = 0.25;
    /// BRR: the severe plateau [µg/m].
    pub const BRR_SEVERE: f64 = 25.0;
    /// BRR: T-gamma where the catastrophic regime starts [N].
    pub const BRR_CATASTROPHIC_FROM: f64 = 200.0;
    /// BRR: slope of the catastrophic line [µg/m per N].
    pub const BRR_CATASTROPHIC_SLOPE: f64 = 1.19;
    /// BRR: offset of the catastrophic line [µg/m].
    pub const BRR_CATASTROPHIC_OFFSET: f64 = 154.0;
    /// Archard map: pressure beyond which it seizes, as a share of the hardness [-].
    pub const ARCHARD_SEIZURE_PRESSURE: f64 = 0.8;
    /// Archard map: sliding speed where the low-velocity region ends [m/s].
    pub const ARCHARD_SLIDING_LOW: f64 = 0.2;
    /// Archard map: sliding speed where the oxidative region starts [m/s].
    pub const ARCHARD_SLIDING_HIGH: f64 = 0.7;
}
use regimes::*;

/// A wear law, chosen per run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WearLaw {
    /// The USFD wear function (Lewis & Dwyer-Joyce; Lewis et al., Wear 2010),
    /// published for R8T wheel steel against UIC60 900A rail, applied
    /// element by element: wear rate K [µg per m rolled per mm² of contact]
    /// against Tγ/A [N/mm²] (here the element's frictional power density
    /// divided by the rolling speed):
    /// - mild, Tγ/A < 10.4: K = 5.3 · Tγ/A;
    /// - severe, 10.4 ≤ Tγ/A < 77.2: K = 55.0;
    /// - catastrophic, Tγ/A ≥ 77.2: K = 61.9 · Tγ/A − 4778.7.
    ///
    /// The published catastrophic line starts at ≈ 0 at 77.2, below the
    /// severe plateau: taken literally the wear rate would drop by 55 at
    /// the transition. We keep the plateau until the line overtakes it
    /// (K = max(55, 61.9·Tγ/A − 4778.7), i.e. from Tγ/A = 78.1), so the
    /// function is continuous and never falls with more dissipation.
    Usfd,
    /// The British Rail Research function as flange-thickness-curves Table 1 gives it
    /// (after Pearce & Sherratt, Wear 1991), on the patch's T-gamma Tγ [N]:
    /// mild Tγ < 100: 0.25·Tγ; severe 100 ≤ Tγ < 200: 25; catastrophic
    /// Tγ ≥ 200: 1.19·Tγ − 154. We read the values as Pearce & Sherratt's
    /// wear rate in µg per metre rolled; the table's "area of material loss
    /// on the profile … /D" is that mass spread over the circumference πD,
    /// which the wear distribution does for every law (the table's mild row
    /// lacks the /D, which would make the function jump at Tγ = 100 for
    /// any D ≠ 1 m; dividing all rows alike keeps it continuous there).
    /// The patch's mass is shared between its strips by their FASTSIM
    /// frictional power.
    Brr,
    /// Archard's law with the wear map of Jendel (Wear 253, 2002, after
    /// Lim & Ashby and Olofsson & Telliskivi): worn volume = k · N · sliding
    /// distance / H, per element k · p · |slip velocity| · dA / (H · V) per
    /// metre rolled, with the Hertzian pressure p and the FASTSIM slip
    /// velocity. k by region (the middle of Jendel's ranges):
    /// p > 0.8 H: 350e-4 (seizure); otherwise sliding velocity below
    /// 0.2 m/s: 5e-4; 0.2–0.7 m/s: 35e-4; above 0.7 m/s: 5e-4 (oxidative).
    Archard(ArchardMap),
}

/// Wear coefficients and hardness of the Archard wear map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArchardMap {
    /// Hardness of the softer body [Pa]: 2.45 GPa, wheel steel of 250 HB.
    pub hardness: f64,
    /// k at low sliding velocity, below 0.2 m/s [-].
    pub k_low: f64,
    /// k at 0.2–0.7 m/s [-].
    pub k_mid: f64,
    /// k above 0.7 m/s [-].
    pub k_high: f64,
    /// k where the pressure exceeds 0.8 H [-].
    pub k_seizure: f64,
}

impl Default for ArchardMap {
    fn default() -> Self {
        Self {
            hardness: 2.45e9,
            k_low: 5e-4,
            k_mid: 35e-4,
            k_high: 5e-4,
            k_seizure: 350e-4,
        }
    }
}

/// One FASTSIM element as the local laws see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementLoad {
    /// Frictional power density [W/m²].
    pub power_density: f64,
    /// Hertzian normal pressure [Pa].
    pub pressure: f64,
    /// Magnitude of the slip velocity [m/s].
    pub slip_speed: f64,
    /// Element area [m²].
    pub area: f64,
}

impl WearLaw {
    /// The law named `usfd`, `brr` or `archard`.
    pub fn from_name(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "usfd" => Ok(Self::Usfd),
            "brr" | "t-gamma" => Ok(Self::Brr),
            "archard" => Ok(Self::Archard(ArchardMap::default())),
            other => Err(Error::Input {
                file: "<command line>".into(),
                line: 0,
                field: "wear law".into(),
                message: format!("`{other}`; expected usfd, brr or archard"),
            }),
        }
    }

    /// Whether the law acts on each element (else on the patch's T-gamma).
    pub fn is_local(&self) -> bool {
        !matches!(self, Self::Brr)
    }

    /// Mass worn per metre rolled by one element [kg/m] at rolling speed
    /// `speed` [m/s]; 0 for the patch law.
    pub fn element_mass_rate(&self, e: &ElementLoad, speed: f64) -> f64 {
        match self {
            Self::Usfd => {
                // Tγ/A in N/mm²: W/m² ÷ m/s = N/m².
                let x = e.power_density / speed * N_MM2_PER_PA;
                let k = if x < USFD_MILD_END {
                    USFD_MILD_SLOPE * x
                } else if x < USFD_CATASTROPHIC_FROM {
                    USFD_SEVERE
                } else {
                    (USFD_CATASTROPHIC_SLOPE * x - USFD_CATASTROPHIC_OFFSET).max(USFD_SEVERE)
                };
                k * UG_PER_M_MM2 * e.area
            }
            Self::Archard(m) => {
                let k = if e.pressure > ARCHARD_SEIZURE_PRESSURE * m.hardness {
                    m.k_seizure
                } else if e.slip_speed < ARCHARD_SLIDING_LOW {
                    m.k_low
                } else if e.slip_speed < ARCHARD_SLIDING_HIGH {
                    m.k_mid
                } else {
                    m.k_high
                };
                STEEL_DENSITY * k * e.pressure * e.slip_speed * e.area / (m.hardness * speed)
            }
            Self::Brr => 0.0,
        }
    }

    /// Mass worn per metre rolled by a patch of T-gamma `t_gamma` [N] [kg/m]
    /// (the BRR law; 0 for the local laws).
    pub fn patch_mass_rate(&self, t_gamma: f64) -> f64 {
        let t = t_gamma.max(0.0);
        let ug_per_m = match self {
            Self::Brr if t < BRR_MILD_END => BRR_MILD_SLOPE * t,
            Self::Brr if t < BRR_CATASTROPHIC_FROM => BRR_SEVERE,
            Self::Brr => BRR_CATASTROPHIC_SLOPE * t - BRR_CATASTROPHIC_OFFSET,
            _ => 0.0,
        };
        ug_per_m * KG_PER_UG
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn usfd_k(x: f64) -> f64 {
        let e = ElementLoad {
            power_density: x * 1e6 * 10.0,
            pressure: 0.0,
            slip_speed: 0.0,
            area: 1e-6,
        };
        WearLaw::Usfd.element_mass_rate(&e, 10.0) / 1e-9
    }

    /// The USFD regimes at their published values (µg/m/mm² for 1 mm²),
    /// continuous across both boundaries.
    #[test]
    fn usfd_regimes() {
        assert!((usfd_k(5.0) - 26.5).abs() < 1e-9);
        assert!((usfd_k(40.0) - 55.0).abs() < 1e-9);
        assert!((usfd_k(100.0) - (6190.0 - 4778.7)).abs() < 1e-6);
        assert!((usfd_k(10.4 - 1e-9) - usfd_k(10.4)).abs() < 0.2);
        let mut last = 0.0;
        for i in 0..2000 {
            let k = usfd_k(i as f64 * 0.1);
            assert!(k >= last, "K falls at Tγ/A = {}", i as f64 * 0.1);
            last = k;
        }
    }

    /// BRR at Table 1 of flange-thickness-curves, continuous at Tγ = 100 N.
    #[test]
    fn brr_regimes() {
        let w = |t: f64| WearLaw::Brr.patch_mass_rate(t) * 1e9;
        assert!((w(40.0) - 10.0).abs() < 1e-9);
        assert!((w(150.0) - 25.0).abs() < 1e-9);
        assert!((w(300.0) - 203.0).abs() < 1e-9);
        assert!((w(100.0 - 1e-9) - w(100.0)).abs() < 1e-6);
    }

    /// Archard: a full-sliding element at 0.5 m/s and 1 GPa removes
    /// k·p·v/H of depth per second: volume per metre rolled k p v dA/(H V).
    #[test]
    fn archard_volume() {
        let m = ArchardMap::default();
        let e = ElementLoad {
            power_density: 0.0,
            pressure: 1e9,
            slip_speed: 0.5,
            area: 1e-6,
        };
        let mass = WearLaw::Archard(m).element_mass_rate(&e, 20.0);
        let expect = 35e-4 * 1e9 * 0.5 * 1e-6 / (2.45e9 * 20.0) * STEEL_DENSITY;
        assert!((mass / expect - 1.0).abs() < 1e-12);
        let seized = ElementLoad {
            pressure: 2.1e9,
            ..e
        };
        assert!(WearLaw::Archard(m).element_mass_rate(&seized, 20.0) > 10.0 * mass);
    }
}
