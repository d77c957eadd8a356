//! Rail head profiles 60E1 (UIC60) and 54E1 from their circular arcs
//! (EN 13674-1: crown R300, shoulder R80, gauge corner R13, 1:20 flank),
//! symmetric about the head's centre line, and their inclination in the
//! track (1:20, 1:40, any 1:n).
//!
//! Arc radii and end abscissae from EN 13674-1; arc centres are those that
//! make consecutive arcs tangent (computed for the project's reference
//! table). The R3 fillet under the head and the flank below 20 mm are left
//! out: no wheel reaches them.

use super::{Profile, ProfileKind};
use crate::error::{Result, check_range};

/// A rail head section: one of the built-in designs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RailHead {
    /// 60E1 (UIC60), head width 72 mm.
    Uic60,
    /// 54E1 (UIC54), head width 70 mm.
    Uic54,
}

/// One gauge-side element: a circular arc (radius [mm], centre (y, z) [mm])
/// or the straight flank, from `start` to `end` (y, z) [mm].
struct Element {
    radius: f64,
    centre: (f64, f64),
    start: (f64, f64),
    end: (f64, f64),
}

/// The gauge-side elements of each head, crown first (upright rail,
/// crown at (0, 0), y towards the field side, so the gauge side is y < 0).
fn elements(head: RailHead) -> [Element; 4] {
    let e = |radius, centre, start, end| Element {
        radius,
        centre,
        start,
        end,
    };
    match head {
        RailHead::Uic60 => [
            e(300.0, (0.0, -300.0), (0.0, 0.0), (-10.2280, -0.17440)),
            e(
                80.0,
                (-7.5005, -80.1279),
                (-10.2280, -0.17440),
                (-26.0265, -2.30252),
            ),
            e(
                13.0,
                (-23.0160, -14.9491),
                (-26.0265, -2.30252),
                (-35.9998, -14.29996),
            ),
            e(
                f64::INFINITY,
                (0.0, 0.0),
                (-35.9998, -14.29996),
                (-36.2853, -20.0),
            ),
        ],
        RailHead::Uic54 => [
            e(300.0, (0.0, -300.0), (0.0, 0.0), (-10.0120, -0.16711)),
            e(
                80.0,
                (-7.3421, -80.1225),
                (-10.0120, -0.16711),
                (-24.8635, -2.06487),
            ),
            e(
                13.0,
                (-22.0163, -14.7492),
                (-24.8635, -2.06487),
                (-35.0001, -14.10005),
            ),
            e(
                f64::INFINITY,
                (0.0, 0.0),
                (-35.0001, -14.10005),
                (-35.2951, -20.0),
            ),
        ],
    }
}

/// Largest arc length between samples [mm].
const STEP_MM: f64 = 0.1;

impl RailHead {
    /// Parses the CLI name (`uic60`, `60e1`, `uic54`, `54e1`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "uic60" | "60e1" => Some(Self::Uic60),
            "uic54" | "54e1" => Some(Self::Uic54),
            _ => None,
        }
    }

    /// The standard's designation.
    pub fn designation(self) -> &'static str {
        match self {
            Self::Uic60 => "60E1",
            Self::Uic54 => "54E1",
        }
    }

    /// The upright head profile, both sides, points in [m].
    pub fn upright(self) -> Profile {
        // Gauge side from the crown outwards, in mm.
        let mut half = vec![(0.0, 0.0)];
        for el in elements(self) {
            if el.radius.is_finite() {
                let a0 = (el.start.1 - el.centre.1).atan2(el.start.0 - el.centre.0);
                let a1 = (el.end.1 - el.centre.1).atan2(el.end.0 - el.centre.0);
                let n = ((a1 - a0).abs() * el.radius / STEP_MM).ceil().max(1.0) as usize;
                for k in 1..=n {
                    let a = a0 + (a1 - a0) * k as f64 / n as f64;
                    half.push((
                        el.centre.0 + el.radius * a.cos(),
                        el.centre.1 + el.radius * a.sin(),
                    ));
                }
            } else {
                let len = (el.end.0 - el.start.0).hypot(el.end.1 - el.start.1);
                let n = (len / (5.0 * STEP_MM)).ceil() as usize;
                for k in 1..=n {
                    let f = k as f64 / n as f64;
                    half.push((
                        el.start.0 + f * (el.end.0 - el.start.0),
                        el.start.1 + f * (el.end.1 - el.start.1),
                    ));
                }
            }
        }
        // Gauge side (y < 0) in increasing y, then the mirrored field side.
        let mut pts: Vec<(f64, f64)> = half
            .iter()
            .rev()
            .map(|&(y, z)| (y * 1e-3, z * 1e-3))
            .collect();
        pts.extend(half.iter().skip(1).map(|&(y, z)| (-y * 1e-3, z * 1e-3)));
        Profile::new(self.designation(), ProfileKind::Rail, &pts)
            .expect("built-in rail heads are valid profiles")
    }

    /// The head as it stands in the track, inclined 1:`n` towards the track
    /// centre (`n` = 20 or 40 in most networks; `None` for an upright rail).
    pub fn inclined(self, n: Option<f64>) -> Result<Profile> {
        incline(&self.upright(), n)
    }
}

/// Rotates a rail profile so its head leans 1:`n` towards the track centre
/// (the gauge side, y < 0, goes down); `None` leaves it upright.
pub fn incline(rail: &Profile, n: Option<f64>) -> Result<Profile> {
    match n {
        None => Ok(rail.clone()),
        Some(n) => {
            check_range(
                "inclination 1:n",
                n,
                5.0,
                1e6,
                "n between 5 and 1e6 (1:20, 1:40, …)",
            )?;
            rail.rotated((1.0 / n).atan(), format!("{} 1:{n}", rail.name()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The head is 72 mm wide at the end of the R13 gauge corner
    /// (EN 13674-1 head width of 60E1), and the crown is the R300 arc.
    #[test]
    fn uic60_dimensions() {
        let rail = RailHead::Uic60.upright();
        let corner = rail
            .points()
            .iter()
            .find(|p| (p.1 + 0.01429996).abs() < 1e-7)
            .expect("corner end");
        assert!((corner.0 + 0.0359998).abs() < 1e-6);
        let crown = rail.spline().at_y(0.005).unwrap();
        assert!(
            (crown.curvature() + 1.0 / 0.3).abs() < 0.01,
            "crown curvature {}",
            crown.curvature()
        );
        let z = rail.z_at(-0.005).unwrap();
        assert!(
            (z - ((0.3f64.powi(2) - 0.005f64.powi(2)).sqrt() - 0.3)).abs() < 1e-7,
            "z {z}"
        );
    }

    /// Inclined 1:40, the crown's slope at the origin is 1/40.
    #[test]
    fn inclination_tilts_the_crown() {
        let rail = RailHead::Uic60.inclined(Some(40.0)).unwrap();
        let p = rail.spline().at_y(0.0).unwrap();
        assert!((p.slope() - 1.0 / 40.0).abs() < 1e-6, "slope {}", p.slope());
        // 1:20 makes the gauge-side 1:20 flank vertical: the head is cut there.
        let r20 = RailHead::Uic60.inclined(Some(20.0)).unwrap();
        assert!(r20.points()[0].1 > -0.0165);
    }
}
