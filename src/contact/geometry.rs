//! Rigid-profile contact search of a wheelset on a track.
//!
//! For a lateral shift `y` (yaw zero) the wheelset roll `φ` and height are
//! solved so that both wheels touch their rails: on each side the vertical
//! gap between wheel and rail surfaces is minimised over the wheel profile
//! (at the minimum the two surfaces share their tangent, so this is the
//! rigid contact point), and `φ` is the root of `gap_left(φ) − gap_right(φ)`.
//! A second local minimum of the gap whose value stays below a small
//! threshold is reported as a second patch (tread and flange at once).
//! Frames and signs: see `crate::contact`.

use super::Side;
use crate::error::{Error, Result, check_range};
use crate::profile::measure::DATUM_FROM_FLANGE_BACK;
use crate::profile::spline::CurvePoint;
use crate::profile::{Profile, ProfileKind};

/// Depth below the top of rail at which the track gauge is measured [m] (EN 13848-1).
pub const GAUGE_DEPTH: f64 = 0.014;

/// A wheelset: its two wheel profiles and how they sit on the axle.
#[derive(Debug, Clone)]
pub struct Wheelset {
    /// Left wheel profile (wheel frame: field side positive).
    pub left: Profile,
    /// Right wheel profile (wheel frame: field side positive).
    pub right: Profile,
    /// Flange-back spacing (back-to-back) [m]; 1.360 m for standard gauge.
    pub flange_back_spacing: f64,
    /// Left wheel's rolling radius at its taping line [m]; 0.46 m for a 920 mm wheel.
    pub left_radius: f64,
    /// Right wheel's rolling radius at its taping line [m].
    pub right_radius: f64,
}

impl Wheelset {
    /// A wheelset with the same profile and radius on both wheels.
    pub fn symmetric(wheel: Profile, flange_back_spacing: f64, nominal_radius: f64) -> Self {
        Self {
            left: wheel.clone(),
            right: wheel,
            flange_back_spacing,
            left_radius: nominal_radius,
            right_radius: nominal_radius,
        }
    }
}

/// A track cross-section: its two rail profiles (as inclined) and the gauge.
#[derive(Debug, Clone)]
pub struct Track {
    /// Left rail profile (rail frame: field side positive), already inclined.
    pub left: Profile,
    /// Right rail profile (rail frame: field side positive), already inclined.
    pub right: Profile,
    /// Track gauge between the gauge faces, 14 mm below the top of rail [m]; 1.435 m standard.
    pub gauge: f64,
    /// Where each rail (left, right) was laid, as the gauge point and top
    /// of its new profile in its rail frame, or `None` for rails placed by
    /// their own profiles (new rails). A worn rail stays where its new
    /// profile was laid: its side wear widens the gauge and its head loss
    /// lowers the wheel ([`Self::worn`]).
    pub seats: Option<[RailSeat; 2]>,
}

/// Where a rail was laid: its new profile's gauge point, in its rail frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailSeat {
    /// Lateral position of the gauge point, 14 mm below the top [m].
    pub gauge_y: f64,
    /// Height of the top of rail [m].
    pub top: f64,
}

impl Track {
    /// A track with the same rail profile on both sides.
    pub fn symmetric(rail: Profile, gauge: f64) -> Self {
        Self {
            left: rail.clone(),
            right: rail,
            gauge,
            seats: None,
        }
    }

    /// This track's rails worn to `left` and `right` (profiles in the same
    /// rail frames), left where the new rails were laid.
    pub fn worn(&self, left: Profile, right: Profile) -> Result<Self> {
        let seats = match self.seats {
            Some(s) => s,
            None => [seat(&self.left)?, seat(&self.right)?],
        };
        Ok(Self {
            left,
            right,
            gauge: self.gauge,
            seats: Some(seats),
        })
    }
}

/// Where `rail`, laid as new, sits: its own gauge point and top.
fn seat(rail: &Profile) -> Result<RailSeat> {
    let (gauge_y, top) = gauge_point(rail)?;
    Ok(RailSeat { gauge_y, top })
}

/// Parameters of the contact search.
#[derive(Debug, Clone, Copy)]
pub struct SearchParameters {
    /// A second local gap minimum below this [m] is reported as a second patch.
    /// 0.05 mm is about the elastic approach of a Hertzian contact under a
    /// 50–100 kN wheel load, so such a gap closes when the wheel is loaded.
    pub two_point_gap: f64,
    /// Roll angle convergence [rad].
    pub roll_tolerance: f64,
}

impl Default for SearchParameters {
    fn default() -> Self {
        Self {
            two_point_gap: 5e-5,
            roll_tolerance: 1e-12,
        }
    }
}

/// One contact point (patch centre) on one wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// Lateral position on the wheel profile [m] (wheel frame, field side positive).
    pub y_wheel: f64,
    /// Lateral position on the rail profile [m] (rail frame, field side positive).
    pub y_rail: f64,
    /// Lateral position in the track frame [m].
    pub y_track: f64,
    /// Rolling radius [m].
    pub rolling_radius: f64,
    /// Contact angle [rad]: slope of the common tangent, positive where it
    /// rises towards the field side (tread ≈ 1/40, flange ≈ 70°).
    pub contact_angle: f64,
    /// Wheel curvature in the rolling direction [1/m] (cos δ / r, convex positive).
    pub curv_wheel_long: f64,
    /// Wheel lateral (profile) curvature [1/m], convex positive.
    pub curv_wheel_lat: f64,
    /// Rail curvature in the rolling direction [1/m] (zero on straight track).
    pub curv_rail_long: f64,
    /// Rail lateral (profile) curvature [1/m], convex positive.
    pub curv_rail_lat: f64,
    /// Vertical gap before loading [m]: zero at the touching point, positive at a second point.
    pub gap: f64,
}

impl ContactPoint {
    /// The point a share `f` (0…1) of the way from `self` to `other`, every field linearly.
    pub fn lerp(&self, other: &Self, f: f64) -> Self {
        let l = |p: f64, q: f64| p + f * (q - p);
        Self {
            y_wheel: l(self.y_wheel, other.y_wheel),
            y_rail: l(self.y_rail, other.y_rail),
            y_track: l(self.y_track, other.y_track),
            rolling_radius: l(self.rolling_radius, other.rolling_radius),
            contact_angle: l(self.contact_angle, other.contact_angle),
            curv_wheel_long: l(self.curv_wheel_long, other.curv_wheel_long),
            curv_wheel_lat: l(self.curv_wheel_lat, other.curv_wheel_lat),
            curv_rail_long: l(self.curv_rail_long, other.curv_rail_long),
            curv_rail_lat: l(self.curv_rail_lat, other.curv_rail_lat),
            gap: l(self.gap, other.gap),
        }
    }
}

impl ContactPoint {
    /// The point whose wheel and rail positions are `y_wheel` and `y_rail`
    /// [m] (profile frames) at rolling radius `rolling_radius` [m], its
    /// angle and curvatures from the two profiles there, as the contact
    /// search gives them (its track position and gap zero); `None` where a
    /// position lies outside its profile.
    pub fn on_profiles(
        wheel: &Profile,
        rail: &Profile,
        y_wheel: f64,
        y_rail: f64,
        rolling_radius: f64,
    ) -> Option<Self> {
        let w = wheel.spline().at_y(y_wheel)?;
        let r = rail.spline().at_y(y_rail)?;
        Some(Self::of_curves(&w, &r, y_rail, rolling_radius))
    }

    /// The point of the wheel's curve point `w` and the rail's `r` at
    /// `y_rail` [m], rolling radius `rolling_radius` [m]; track position and gap zero.
    fn of_curves(w: &CurvePoint, r: &CurvePoint, y_rail: f64, rolling_radius: f64) -> Self {
        // Wheel surface slope towards the field side is −dF/dy (the wheel's z is radial).
        let wheel_angle = (-w.dz).atan2(w.dy);
        Self {
            y_wheel: w.y,
            y_rail,
            y_track: 0.0,
            rolling_radius,
            contact_angle: r.dz.atan2(r.dy),
            curv_wheel_long: wheel_angle.cos() / rolling_radius,
            curv_wheel_lat: -w.curvature(),
            curv_rail_long: 0.0,
            curv_rail_lat: -r.curvature(),
            gap: 0.0,
        }
    }
}

/// The contact of one wheel: the touching point and, in two-point contact, a second one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelContact {
    /// The point where wheel and rail touch.
    pub primary: ContactPoint,
    /// A second point whose gap is below the two-point threshold.
    pub secondary: Option<ContactPoint>,
}

/// The solved position of the wheelset and its contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetContact {
    /// Lateral shift [m], positive towards the left rail.
    pub y: f64,
    /// Roll angle [rad], positive lifting the left wheel.
    pub roll: f64,
    /// Height of the axle centre above the plane of the rail tops [m].
    pub axle_height: f64,
    /// Left wheel contact.
    pub left: WheelContact,
    /// Right wheel contact.
    pub right: WheelContact,
}

impl WheelsetContact {
    /// Contact of one side.
    pub fn side(&self, side: Side) -> &WheelContact {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// Rolling-radius difference r_left − r_right [m] at the touching points.
    pub fn delta_r(&self) -> f64 {
        self.left.primary.rolling_radius - self.right.primary.rolling_radius
    }
}

/// Spacing of the wheel points of the coarse scan [m]: finer than any
/// tread or flange feature that could hold a separate contact point.
const COARSE_STEP: f64 = 2.5e-4;

/// Coarse-scan lookup step of the rail height [m].
const RAIL_TABLE_STEP: f64 = 2e-5;

/// One side's wheel and rail, prepared for fast gap evaluation.
struct SideGeometry<'a> {
    sign: f64,
    wheel: &'a Profile,
    rail: &'a Profile,
    /// Lateral position of the taping line on the axle [m].
    wheel_offset: f64,
    /// Rolling radius at the taping line [m].
    radius: f64,
    /// Track y of the rail frame origin [m] (signed).
    rail_origin: f64,
    /// Height of the top of rail in the rail frame [m].
    rail_top: f64,
    /// Rail height sampled every RAIL_TABLE_STEP from `rail_y0`, for the coarse scan.
    rail_table: Vec<f64>,
    rail_y0: f64,
    /// Wheel points of the coarse scan, about COARSE_STEP apart: (t, y, z).
    wheel_knots: Vec<(f64, f64, f64)>,
}

/// The position of the rail's gauge point: (y, top) in the rail frame.
fn gauge_point(rail: &Profile) -> Result<(f64, f64)> {
    let top = rail
        .points()
        .iter()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    Ok((gauge_face_y(rail, top - GAUGE_DEPTH)?, top))
}

/// Where the gauge face of `rail` (the side of negative y in its rail
/// frame, from its top down) passes height `level` [m]: the gauge point
/// when `level` is 14 mm below the top of the rail as laid.
pub fn gauge_face_y(rail: &Profile, level: f64) -> Result<f64> {
    let pts = rail.points();
    let i_top = pts
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.1.total_cmp(&b.1.1))
        .map(|(i, _)| i)
        .expect("profiles have points");
    let k = (0..i_top).rev().find(|&k| pts[k].1 <= level).ok_or_else(|| Error::Profile {
        source_name: rail.name().to_string(),
        message: format!(
            "the gauge side does not reach {:.1} mm below the top of rail, where the gauge is measured",
            (pts[i_top].1 - level) * 1e3
        ),
    })?;
    let (mut lo, mut hi) = (pts[k].0, pts[k + 1].0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if rail.z_at(mid).unwrap_or(f64::NEG_INFINITY) <= level {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

impl<'a> SideGeometry<'a> {
    fn new(side: Side, wheelset: &'a Wheelset, track: &'a Track) -> Result<Self> {
        let (wheel, rail) = match side {
            Side::Left => (&wheelset.left, &track.left),
            Side::Right => (&wheelset.right, &track.right),
        };
        if wheel.kind() != ProfileKind::Wheel || rail.kind() != ProfileKind::Rail {
            return Err(Error::Profile {
                source_name: format!("{} / {}", wheel.name(), rail.name()),
                message: "expected a wheel profile on the wheelset and a rail profile on the track"
                    .into(),
            });
        }
        let (y_gauge, rail_top) = match track.seats {
            Some(seats) => (seats[side as usize].gauge_y, seats[side as usize].top),
            None => gauge_point(rail)?,
        };
        let (ry0, ry1) = rail.spline().y_range();
        let n = ((ry1 - ry0) / RAIL_TABLE_STEP).floor() as usize;
        let rail_table = (0..=n)
            .map(|k| {
                rail.z_at(ry0 + k as f64 * RAIL_TABLE_STEP)
                    .unwrap_or(f64::NEG_INFINITY)
            })
            .collect();
        let spline = wheel.spline();
        let mut wheel_knots: Vec<(f64, f64, f64)> = Vec::new();
        for (&t, &(y, z)) in spline.knots().iter().zip(wheel.points()) {
            if wheel_knots.last().is_none_or(|k| t - k.0 >= COARSE_STEP) {
                wheel_knots.push((t, y, z));
            }
        }
        Ok(Self {
            sign: side.sign(),
            wheel,
            rail,
            wheel_offset: 0.5 * wheelset.flange_back_spacing + DATUM_FROM_FLANGE_BACK,
            radius: match side {
                Side::Left => wheelset.left_radius,
                Side::Right => wheelset.right_radius,
            },
            rail_origin: side.sign() * (0.5 * track.gauge - y_gauge),
            rail_top,
            rail_table,
            rail_y0: ry0,
            wheel_knots,
        })
    }

    /// Track position (Y, Z) of a wheel profile point for shift `y`, roll `(sin, cos)`, axle at z = 0.
    #[inline]
    fn wheel_to_track(&self, yw: f64, zw: f64, y: f64, (s, c): (f64, f64)) -> (f64, f64) {
        let lat = self.sign * (self.wheel_offset + yw);
        let vert = -(self.radius + zw);
        (y + lat * c - vert * s, lat * s + vert * c)
    }

    /// Rail frame y of a track Y.
    #[inline]
    fn rail_y(&self, track_y: f64) -> f64 {
        self.sign * (track_y - self.rail_origin)
    }

    /// Rail surface height in the track frame from the lookup table (coarse scan).
    #[inline]
    fn rail_height_fast(&self, track_y: f64) -> f64 {
        let u = (self.rail_y(track_y) - self.rail_y0) / RAIL_TABLE_STEP;
        if !(u >= 0.0) || u >= (self.rail_table.len() - 1) as f64 {
            return f64::NEG_INFINITY;
        }
        let k = u as usize;
        let f = u - k as f64;
        self.rail_table[k] * (1.0 - f) + self.rail_table[k + 1] * f - self.rail_top
    }

    /// Exact vertical gap at wheel parameter `t` and its first two
    /// derivatives along t; `None` where the wheel point is beyond the rail.
    fn gap_exact(&self, t: f64, y: f64, (s, c): (f64, f64)) -> Option<[f64; 3]> {
        let p = self.wheel.spline().at(t);
        let (ty, tz) = self.wheel_to_track(p.y, p.z, y, (s, c));
        // Track-frame velocity and acceleration of the wheel point along t.
        let (dy, dz) = (
            self.sign * p.dy * c + p.dz * s,
            self.sign * p.dy * s - p.dz * c,
        );
        let (ddy, ddz) = (
            self.sign * p.ddy * c + p.ddz * s,
            self.sign * p.ddy * s - p.ddz * c,
        );
        let r = self.rail.spline().at_y(self.rail_y(ty))?;
        // Rail height Z(Y) in the track frame: slope σ·dz/dy, second derivative d²z/dy².
        let slope = self.sign * r.slope();
        let second = (r.dy * r.ddz - r.dz * r.ddy) / r.dy.powi(3);
        Some([
            tz - (r.z - self.rail_top),
            dz - slope * dy,
            ddz - second * dy * dy - slope * ddy,
        ])
    }

    /// Coarse gaps at the scan points.
    fn coarse_gaps(&self, y: f64, sc: (f64, f64), out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.wheel_knots.iter().map(|&(_, yw, zw)| {
            let (ty, tz) = self.wheel_to_track(yw, zw, y, sc);
            tz - self.rail_height_fast(ty)
        }));
    }

    /// Refines a gap minimum bracketed by knots `k−1 … k+1`: Newton on
    /// the gap's slope, kept inside a bracket that each step narrows.
    fn refine(&self, k: usize, y: f64, sc: (f64, f64)) -> (f64, f64) {
        let knots = &self.wheel_knots;
        let (mut lo, mut hi) = (
            knots[k.saturating_sub(1)].0,
            knots[(k + 1).min(knots.len() - 1)].0,
        );
        let mut t = knots[k].0;
        let mut best = (t, self.gap_exact(t, y, sc).map_or(f64::INFINITY, |g| g[0]));
        for _ in 0..60 {
            let Some([g, g1, g2]) = self.gap_exact(t, y, sc) else {
                // Beyond the rail: step back towards the coarse minimum.
                t = 0.5 * (t + knots[k].0);
                continue;
            };
            if g < best.1 {
                best = (t, g);
            }
            if g1 > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let newton = t - g1 / g2;
            let next = if g2 > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - t).abs() < 1e-13 || hi - lo < 1e-13 {
                break;
            }
            t = next;
        }
        best
    }

    /// Index of the smallest finite coarse gap.
    fn coarse_min(gaps: &[f64]) -> Option<usize> {
        gaps.iter()
            .enumerate()
            .filter(|g| g.1.is_finite())
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, _)| i)
    }

    /// Minimum gap (refined) for a roll angle.
    fn min_gap(&self, y: f64, roll: f64, scratch: &mut Vec<f64>) -> Result<(f64, f64)> {
        let sc = roll.sin_cos();
        self.coarse_gaps(y, sc, scratch);
        let k = Self::coarse_min(scratch).ok_or_else(|| {
            Error::NoContact(format!(
                "the wheel does not overlap its rail laterally at y = {:.2} mm",
                y * 1e3
            ))
        })?;
        Ok(self.refine(k, y, sc))
    }

    /// The contact point at wheel parameter `t` with the given gap.
    fn point(&self, t: f64, gap: f64, y: f64, roll: f64) -> ContactPoint {
        let w = self.wheel.spline().at(t);
        let (ty, _) = self.wheel_to_track(w.y, w.z, y, roll.sin_cos());
        let y_rail = self.rail_y(ty);
        let r = self
            .rail
            .spline()
            .at_y(y_rail)
            .expect("contact lies on the rail");
        ContactPoint {
            y_track: ty,
            gap,
            ..ContactPoint::of_curves(&w, &r, y_rail, self.radius + w.z)
        }
    }

    /// Primary and (if close) secondary contact at the solved roll, for gap offset `gap0`.
    fn contact(
        &self,
        y: f64,
        roll: f64,
        params: &SearchParameters,
        scratch: &mut Vec<f64>,
    ) -> Result<WheelContact> {
        let sc = roll.sin_cos();
        self.coarse_gaps(y, sc, scratch);
        let gaps = scratch.clone();
        let k0 = Self::coarse_min(&gaps)
            .ok_or_else(|| Error::NoContact(format!("no overlap at y = {:.2} mm", y * 1e3)))?;
        let (t0, g0) = self.refine(k0, y, sc);
        // The best other local minimum, separated from the primary by a real ridge.
        let mut best: Option<usize> = None;
        for k in 1..gaps.len() - 1 {
            let is_min = gaps[k].is_finite() && gaps[k] <= gaps[k - 1] && gaps[k] < gaps[k + 1];
            if !is_min || k.abs_diff(k0) < 2 {
                continue;
            }
            let (a, b) = if k < k0 { (k, k0) } else { (k0, k) };
            let ridge = gaps[a..=b]
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            if ridge > gaps[k] + 1e-6 && best.is_none_or(|j| gaps[k] < gaps[j]) {
                best = Some(k);
            }
        }
        let secondary = best.and_then(|k| {
            let (t1, g1) = self.refine(k, y, sc);
            (g1 - g0 < params.two_point_gap).then(|| self.point(t1, g1 - g0, y, roll))
        });
        Ok(WheelContact {
            primary: self.point(t0, 0.0, y, roll),
            secondary,
        })
    }
}

/// The contact search for one wheelset on one track, set up once and
/// evaluated for many lateral shifts.
pub struct ContactSearch<'a> {
    sides: [SideGeometry<'a>; 2],
    params: SearchParameters,
}

impl<'a> ContactSearch<'a> {
    /// Prepares the search (gauge points, lookup tables).
    pub fn new(wheelset: &'a Wheelset, track: &'a Track, params: SearchParameters) -> Result<Self> {
        check_range(
            "gauge [m]",
            track.gauge,
            0.5,
            2.0,
            "a track gauge between 0.5 and 2 m",
        )?;
        check_range(
            "flange-back spacing [m]",
            wheelset.flange_back_spacing,
            0.4,
            2.0,
            "a back-to-back between 0.4 and 2 m",
        )?;
        for radius in [wheelset.left_radius, wheelset.right_radius] {
            check_range(
                "wheel radius [m]",
                radius,
                0.1,
                1.0,
                "a radius between 0.1 and 1 m",
            )?;
        }
        Ok(Self {
            sides: [
                SideGeometry::new(Side::Left, wheelset, track)?,
                SideGeometry::new(Side::Right, wheelset, track)?,
            ],
            params,
        })
    }

    /// Solves the wheelset position and contacts at lateral shift `y` [m].
    pub fn solve(&self, y: f64) -> Result<WheelsetContact> {
        let mut scratch = Vec::new();
        let [left, right] = &self.sides;
        let mut f = |roll: f64| -> Result<(f64, f64)> {
            let (_, gl) = left.min_gap(y, roll, &mut scratch)?;
            let (_, gr) = right.min_gap(y, roll, &mut scratch)?;
            Ok((gl - gr, gl))
        };
        // Bracket the root of gap_left − gap_right (increasing in roll) and
        // refine by the Illinois variant of regula falsi.
        let half_track = 0.5 * (left.wheel_offset + right.wheel_offset);
        let (f0, _) = f(0.0)?;
        let step = (-f0 / (2.0 * half_track)).abs().max(1e-6) * 1.5;
        let (mut a, mut fa, mut b, mut fb) = if f0 < 0.0 {
            (0.0, f0, step, f(step)?.0)
        } else {
            (-step, f(-step)?.0, 0.0, f0)
        };
        let mut widen = 0;
        while fa > 0.0 || fb < 0.0 {
            widen += 1;
            if widen > 40 {
                return Err(Error::NoContact(format!(
                    "no roll angle puts both wheels on their rails at y = {:.2} mm",
                    y * 1e3
                )));
            }
            let w = b - a;
            if fa > 0.0 {
                a -= w;
                fa = f(a)?.0;
            }
            if fb < 0.0 {
                b += w;
                fb = f(b)?.0;
            }
        }
        let mut side_kept = 0i32;
        let mut roll = 0.5 * (a + b);
        for _ in 0..200 {
            roll = (a * fb - b * fa) / (fb - fa);
            let (fr, _) = f(roll)?;
            if fr == 0.0 || (b - a).abs() < self.params.roll_tolerance {
                break;
            }
            if fr < 0.0 {
                a = roll;
                fa = fr;
                if side_kept == -1 {
                    fb *= 0.5;
                }
                side_kept = -1;
            } else {
                b = roll;
                fb = fr;
                if side_kept == 1 {
                    fa *= 0.5;
                }
                side_kept = 1;
            }
            if fr.abs() < 1e-13 {
                break;
            }
        }
        let (_, gl) = f(roll)?;
        Ok(WheelsetContact {
            y,
            roll,
            axle_height: -gl,
            left: left.contact(y, roll, &self.params, &mut scratch)?,
            right: right.contact(y, roll, &self.params, &mut scratch)?,
        })
    }
}
