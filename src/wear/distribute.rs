//! The wear distribution: the strips of a patch (their worn mass from
//! FASTSIM and a wear law, `crate::wear::strips::strip_wear`) laid
//! onto a fixed lateral grid of the wheel or rail profile ([`ProfileWear`]).
//!
//! A strip `j` of a patch with semi-axis `b` and `n` strips lies an arc
//! length `t_j = −b + (j + ½)·2b/n` from the contact point along the
//! profile (orientation: [`crate::pass::WearSample`]) and is `2b/n` wide;
//! on the lateral coordinate of the profile it covers `cos δ` times that,
//! δ the contact angle. Its worn mass per metre rolled `M_j` [kg/m] is
//! spread over that band:
//! - on the **wheel**, over the circumference: per metre travelled the
//!   band loses the cross-section area `M_j / (ρ · 2π r)` [m²];
//! - on the **rail**, over the length rolled: per wheel passing, each
//!   metre of rail loses the cross-section area `M_j / ρ` [m²].
//!
//! Each grid cell holds the cross-section area removed from it [m²]; the
//! radial (wheel) or vertical (rail) depth of a cell is its area over the
//! cell width, and the depth normal to the surface that times `cos` of the
//! local slope, so areas and removed volume are conserved exactly.

use super::law::STEEL_DENSITY;
use crate::error::{Error, Result};
use crate::profile::{Profile, ProfileKind};
use std::f64::consts::PI;

/// Spacing of the wear grid [m] (0.25 mm).
pub const GRID_STEP: f64 = 0.25e-3;

/// Cross-section area removed from the wheel per metre travelled by a
/// strip of worn mass `mass` per metre rolled [kg/m] at rolling radius `r` [m].
pub fn wheel_area_per_metre(mass: f64, r: f64) -> f64 {
    mass / (STEEL_DENSITY * 2.0 * PI * r)
}

/// Cross-section area removed from the rail per wheel passing by a strip
/// of worn mass `mass` per metre rolled [kg/m].
pub fn rail_area_per_passage(mass: f64) -> f64 {
    mass / STEEL_DENSITY
}

/// Share of the elastic approach that bounds the contact band: Kik &
/// Piotrowski's virtual penetration (Vehicle System Dynamics 1996), ε = 0.55.
pub const VIRTUAL_PENETRATION: f64 = 0.55;
/// Step of the band search [m].
pub(crate) const BAND_STEP: f64 = 0.05e-3;
/// Widest band searched on each side [m].
pub(crate) const BAND_REACH: f64 = 20e-3;

/// A profile's heights sampled every `BAND_STEP`, for the many gap
/// evaluations of the band search (linear between samples).
#[derive(Debug, Clone)]
pub struct Heights {
    y0: f64,
    z: Vec<f64>,
}

impl Heights {
    /// Samples `profile` over its extent.
    pub fn new(profile: &Profile) -> Self {
        let pts = profile.points();
        let (lo, hi) = (pts[0].0, pts[pts.len() - 1].0);
        let n = ((hi - lo) / BAND_STEP).floor() as usize + 1;
        let z = (0..n)
            .map(|i| profile.z_at(lo + i as f64 * BAND_STEP).unwrap_or(f64::NAN))
            .collect();
        Self { y0: lo, z }
    }

    /// The first position [m] and the heights every band step [m] (NaN outside the profile).
    pub(crate) fn samples(&self) -> (f64, &[f64]) {
        (self.y0, &self.z)
    }

    /// Height at `y` [m], `None` outside the profile.
    pub fn at(&self, y: f64) -> Option<f64> {
        let u = (y - self.y0) / BAND_STEP;
        if !(u >= 0.0) {
            return None;
        }
        let i = u as usize; // u ≥ 0: truncation is the floor, without a libm call
        let (a, b) = (*self.z.get(i)?, *self.z.get(i + 1)?);
        let z = a + (b - a) * (u - i as f64);
        z.is_finite().then_some(z)
    }

    /// Slope dz/dy at `y` [-], over ± one grid step; `None` outside the profile.
    pub fn slope(&self, y: f64) -> Option<f64> {
        let h = 0.5 * GRID_STEP;
        Some((self.at(y + h)? - self.at(y - h)?) / (2.0 * h))
    }
}

/// The gaps between the undeformed wheel and rail surfaces beside a
/// contact point [m], normal to the contact plane, at lateral offsets
/// `k·BAND_STEP` (k = 1, 2, …) on the side `sign` (±1, frame y) of the
/// wheel point `y_wheel` and rail point `y_rail` (both frames point to
/// the field side, so one offset moves both alike). The search goes only
/// as far as asked ([`GapSearch::reach`]) and is extended when a later
/// question reaches further: the gaps found are the same whatever the
/// order of the questions.
#[derive(Debug, Clone)]
pub struct GapSearch<'h> {
    /// The wheel's and the rail's heights.
    wheel: &'h Heights,
    rail: &'h Heights,
    /// Wheel and rail heights at the contact point [m]; `None` outside a profile.
    start: Option<(f64, f64)>,
    /// The contact point on the wheel and on the rail [m].
    y_wheel: f64,
    y_rail: f64,
    /// |cos| of the contact angle [-]: vertical gaps to normal ones.
    cos: f64,
    /// The side searched (±1).
    sign: f64,
    /// The gaps found [m], at offsets 1, 2, … band steps.
    gaps: Vec<f64>,
    /// A profile or the search's reach has ended.
    ended: bool,
}

impl<'h> GapSearch<'h> {
    /// The search beside the wheel point `y_wheel` and rail point `y_rail`
    /// [m] of a contact at `angle` [rad], on the side `sign`.
    pub fn new(
        wheel: &'h Heights,
        rail: &'h Heights,
        y_wheel: f64,
        y_rail: f64,
        angle: f64,
        sign: f64,
    ) -> Self {
        let start = wheel.at(y_wheel).zip(rail.at(y_rail));
        Self {
            wheel,
            rail,
            start,
            y_wheel,
            y_rail,
            cos: angle.cos().abs(),
            sign,
            // Room for a Hertzian band's search (a few millimetres) without regrowing.
            gaps: Vec::with_capacity(128),
            ended: start.is_none(),
        }
    }

    /// Extends the gaps until one exceeds `up_to` [m] or a profile or the reach ends.
    pub fn reach(&mut self, up_to: f64) {
        let Some((zw, zr)) = self.start else { return };
        if self.gaps.last().is_some_and(|&g| g > up_to) {
            return;
        }
        let steps = (BAND_REACH / BAND_STEP) as usize;
        while !self.ended {
            let k = self.gaps.len() + 1;
            if k > steps {
                self.ended = true;
                break;
            }
            let d = self.sign * k as f64 * BAND_STEP;
            let (Some(w), Some(r)) = (
                self.wheel.at(self.y_wheel + d),
                self.rail.at(self.y_rail + d),
            ) else {
                self.ended = true;
                break;
            };
            // A larger wheel z is a lower wheel surface: the vertical gap
            // opens as the wheel's z falls and the rail's rises less.
            let gap = ((zw - w) + (zr - r)) * self.cos;
            self.gaps.push(gap);
            if gap > up_to {
                break;
            }
        }
    }

    /// The gaps found so far, at offsets 1, 2, … band steps.
    pub fn gaps(&self) -> &[f64] {
        &self.gaps
    }
}

/// The contact band of a patch [m]: the lateral offsets (lo < 0 < hi)
/// between which the undeformed surfaces lie closer than ε times the
/// elastic approach `approach` [m], from the gaps beside the contact point
/// on each side (`below`, `above`, see [`GapSearch`]). In a Hertzian
/// contact the band matches the patch; in a conformal one (a worn flange
/// root on the gauge corner) it is wider, and the wear spreads over it.
pub fn conformal_band(below: &[f64], above: &[f64], approach: f64) -> (f64, f64) {
    let limit = VIRTUAL_PENETRATION * approach;
    let reach = |gaps: &[f64]| gaps.iter().take_while(|&&g| g < limit).count() as f64 * BAND_STEP;
    (-reach(below), reach(above))
}

/// tan 80°: the steepest local contact angle the rigid-approach shares use.
pub(crate) const MAX_TAN_ANGLE: f64 = 5.671_281_819_617_709;

/// Where a patch lies on a profile, for [`ProfileWear::add_patch`].
#[derive(Debug, Clone, Copy)]
pub struct Placement<'a> {
    /// The contact point on the profile [m].
    pub y_centre: f64,
    /// Centre of the strips' span from the contact point, in the contact plane [m].
    pub offset: f64,
    /// Half-width of the strips' span across the rolling direction, in the contact plane [m].
    pub b: f64,
    /// Contact angle at the centre [rad].
    pub angle: f64,
    /// The strips' profile direction: +1 towards +y of the profile frame, −1 towards −y.
    pub direction: f64,
    /// The conformal band of an ellipse's strips: lateral offsets from
    /// the centre, lo ≤ 0 ≤ hi [m] (see [`conformal_band`]); `None` for a
    /// non-Hertzian patch's own strips, laid as they are.
    pub band: Option<(f64, f64)>,
    /// The profile's heights and the sign that turns their slope into the
    /// tangent of the local contact angle: −1 for a wheel (its z is
    /// radial, outwards), +1 for a rail.
    pub surface: (&'a Heights, f64),
}

/// A fixed lateral grid over a profile: nodes `y0 + i·step`, cell `i`
/// spanning the node ± step/2.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LateralGrid {
    /// First node [m].
    pub y0: f64,
    /// Node spacing [m].
    pub step: f64,
    /// Number of nodes.
    pub n: usize,
}

impl LateralGrid {
    /// The nodes at `step` [m] from the profile's first point, all inside it.
    pub fn covering(profile: &Profile, step: f64) -> Self {
        let (lo, hi) = (
            profile.points()[0].0,
            profile.points()[profile.points().len() - 1].0,
        );
        Self {
            y0: lo,
            step,
            n: ((hi - lo) / step + 1e-9).floor() as usize + 1,
        }
    }

    /// Node `i` [m].
    pub fn y(&self, i: usize) -> f64 {
        self.y0 + i as f64 * self.step
    }

    /// Adds `amount` spread evenly over `lo..hi` [m] to `cells`, cell by
    /// overlap; what falls beyond the grid goes to the end cells.
    pub fn deposit(&self, cells: &mut [f64], lo: f64, hi: f64, amount: f64) {
        let (lo, hi) = (lo.min(hi), lo.max(hi));
        let last = self.n - 1;
        let cell = |y: f64| {
            // Clamped to 0 ≤ v ≤ last first, truncation is the floor.
            ((y - self.y0) / self.step + 0.5).clamp(0.0, last as f64) as usize
        };
        let (i0, i1) = (cell(lo), cell(hi));
        if i0 == i1 || hi - lo < 1e-12 {
            cells[i0] += amount;
            return;
        }
        let width = hi - lo;
        for (i, c) in cells.iter_mut().enumerate().take(i1 + 1).skip(i0) {
            let (c_lo, c_hi) = (
                if i == 0 {
                    f64::NEG_INFINITY
                } else {
                    self.y(i) - 0.5 * self.step
                },
                if i == last {
                    f64::INFINITY
                } else {
                    self.y(i) + 0.5 * self.step
                },
            );
            let overlap = hi.min(c_hi) - lo.max(c_lo);
            if overlap > 0.0 {
                *c += amount * overlap / width;
            }
        }
    }
}

/// Material removed from one profile, cell by cell of its grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileWear {
    /// The grid.
    pub grid: LateralGrid,
    /// Cross-section area removed from each cell [m²] (or its rate, per
    /// metre travelled or per wheel passing, where the owner says so).
    pub area: Vec<f64>,
}

impl ProfileWear {
    /// Nothing removed yet, on `grid`.
    pub fn new(grid: LateralGrid) -> Self {
        let n = grid.n;
        Self {
            grid,
            area: vec![0.0; n],
        }
    }

    /// Lays the strips of one patch onto the grid, each adding `area_of(M_j)`
    /// [m²] for its mass `M_j` (strip `j` of `mass.len()` across `−b…b`; see
    /// [`Placement`]). A non-Hertzian patch's strips are laid as they are,
    /// each at its place along the plane. Where an ellipse's band reaches
    /// beyond the Hertz patch, each
    /// half of the patch is stretched over its side of the band, and the
    /// strips' shares follow a rigid approach of the bodies along the
    /// centre's normal, the wear that keeps a conformal pair conformal: a
    /// local normal depth ∝ cos(δ − δ₀), a radial (or vertical) depth ∝
    /// cos δ₀ + sin δ₀ · tan δ at the local contact angle δ (clamped to
    /// ±80°). On a flange patch this puts the wear on the flank rather than
    /// on the root side of the band; the patch's total is kept.
    pub fn add_patch(&mut self, at: &Placement, mass: &[f64], area_of: impl Fn(f64) -> f64) {
        let n = mass.len() as f64;
        let cos_abs = at.angle.cos().abs();
        let tan_centre = at.angle.tan();
        let half = at.b * cos_abs;
        let (below, above) = match at.band {
            Some((lo, hi)) => ((-lo).max(half) / half, hi.max(half) / half),
            None => (1.0, 1.0),
        };
        let (surface, sign) = at.surface;
        let (c0, s0) = (at.angle.cos(), at.angle.sin());
        // (centre, width, mass, rigid-approach share) of each strip on the profile.
        let strips: Vec<(f64, f64, f64, f64)> = mass
            .iter()
            .enumerate()
            .filter(|m| *m.1 > 0.0)
            .map(|(j, &m)| {
                let t = -at.b + (j as f64 + 0.5) * 2.0 * at.b / n;
                let u = at.direction * t * cos_abs;
                let stretch = if u < 0.0 { below } else { above };
                let y = at.y_centre + at.direction * at.offset * cos_abs + u * stretch;
                let tan = surface.slope(y).map_or(tan_centre, |d| {
                    (sign * d).clamp(-MAX_TAN_ANGLE, MAX_TAN_ANGLE)
                });
                (y, 2.0 * half / n * stretch, m, (c0 + s0 * tan).max(0.0))
            })
            .collect();
        let total: f64 = strips.iter().map(|s| s.2).sum();
        let weighted: f64 = strips.iter().map(|s| s.2 * s.3).sum();
        for (y, width, m, share) in strips {
            // Without any positive share (or on a patch's own strips) the strips keep their own masses.
            let m = if weighted > 0.0 && at.band.is_some() {
                m * share * total / weighted
            } else {
                m
            };
            self.grid
                .deposit(&mut self.area, y - 0.5 * width, y + 0.5 * width, area_of(m));
        }
    }

    /// Adds `other` times `factor`.
    pub fn add_scaled(&mut self, other: &ProfileWear, factor: f64) {
        for (a, b) in self.area.iter_mut().zip(&other.area) {
            *a += factor * b;
        }
    }

    /// Total removed area [m²].
    pub fn total(&self) -> f64 {
        self.area.iter().sum()
    }

    /// Radial (wheel) or vertical (rail) depth of each node [m].
    pub fn depth(&self) -> Vec<f64> {
        self.area.iter().map(|a| a / self.grid.step).collect()
    }

    /// Depth normal to the surface of each node [m] on `profile`.
    pub fn normal_depth(&self, profile: &Profile) -> Vec<f64> {
        self.depth()
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let slope = profile
                    .spline()
                    .at_y(self.grid.y(i))
                    .map_or(0.0, |p| p.slope());
                d / (1.0 + slope * slope).sqrt()
            })
            .collect()
    }

    /// The distribution smoothed by a Gaussian of standard deviation
    /// `sigma` [m], cut at 3σ: every cell's area is shared among its
    /// neighbours with weights that sum to one (renormalised at the grid's
    /// ends), so the total is kept to rounding and no cell turns negative.
    pub fn smoothed(&self, sigma: f64) -> Self {
        let reach = (3.0 * sigma / self.grid.step).ceil() as isize;
        if sigma <= 0.0 || reach == 0 {
            return self.clone();
        }
        let weights: Vec<f64> = (-reach..=reach)
            .map(|k| (-0.5 * (k as f64 * self.grid.step / sigma).powi(2)).exp())
            .collect();
        let n = self.grid.n as isize;
        let mut out = vec![0.0; self.grid.n];
        for (i, &a) in self.area.iter().enumerate() {
            if a == 0.0 {
                continue;
            }
            let i = i as isize;
            let (lo, hi) = ((i - reach).max(0), (i + reach).min(n - 1));
            let norm: f64 = (lo..=hi).map(|j| weights[(j - i + reach) as usize]).sum();
            for j in lo..=hi {
                out[j as usize] += a * weights[(j - i + reach) as usize] / norm;
            }
        }
        Self {
            grid: self.grid.clone(),
            area: out,
        }
    }
}

/// `profile` resampled on `grid`: the starting point of a wear loop, whose
/// profile updates move the grid nodes' heights.
pub fn resampled(profile: &Profile, grid: &LateralGrid) -> Result<Profile> {
    let points: Vec<(f64, f64)> = (0..grid.n)
        .map(|i| {
            let y = grid.y(i);
            profile
                .z_at(y)
                .map(|z| (y, z))
                .ok_or_else(|| Error::Profile {
                    source_name: profile.name().to_string(),
                    message: format!("no height at the grid node y = {:.2} mm", y * 1e3),
                })
        })
        .collect::<Result<_>>()?;
    Profile::new(profile.name(), profile.kind(), &points)
}

/// `profile` (resampled on the grid of `wear`) with `wear` removed: each
/// node moves down (wheel: towards the axle) by its depth.
pub fn worn(profile: &Profile, wear: &ProfileWear, name: impl Into<String>) -> Result<Profile> {
    if profile.points().len() != wear.grid.n {
        return Err(Error::Profile {
            source_name: profile.name().to_string(),
            message: format!(
                "has {} points, the wear grid {} nodes: resample it first",
                profile.points().len(),
                wear.grid.n
            ),
        });
    }
    let depth = wear.depth();
    let points: Vec<(f64, f64)> = profile
        .points()
        .iter()
        .zip(&depth)
        .map(|(&(y, z), d)| (y, z - d))
        .collect();
    let kind = profile.kind();
    debug_assert!(matches!(kind, ProfileKind::Wheel | ProfileKind::Rail));
    Profile::new(name, kind, &points)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::s1002::s1002;

    /// Crown radius of the test rail [m].
    const CROWN_RADIUS: f64 = 0.3;

    /// A rail crowned to CROWN_RADIUS (its points, and as a profile) and a flat wheel.
    fn crown_and_flat() -> (Vec<(f64, f64)>, Profile, Profile) {
        let r = CROWN_RADIUS;
        let crown: Vec<(f64, f64)> = (-150..=150)
            .map(|i| {
                let y = i as f64 * 2e-4;
                (y, (r * r - y * y).sqrt() - r)
            })
            .collect();
        let rail = Profile::new("crown", ProfileKind::Rail, &crown).unwrap();
        let flat = Profile::new(
            "flat",
            ProfileKind::Wheel,
            &[(-0.06, 0.0), (-0.02, 0.0), (0.02, 0.0), (0.06, 0.0)],
        )
        .unwrap();
        (crown, rail, flat)
    }

    /// The gaps beside the contact point at y = 0 on side `sign`, up to `up_to` [m].
    fn gaps_to(wheel: &Heights, rail: &Heights, sign: f64, up_to: f64) -> Vec<f64> {
        let mut search = GapSearch::new(wheel, rail, 0.0, 0.0, 0.0, sign);
        search.reach(up_to);
        search.gaps().to_vec()
    }

    /// The band of a Hertzian contact is the patch (a circular patch of a
    /// flat wheel on a 300 mm crown: gap d²/2R reaches 0.55 δ at
    /// √1.1 · b, within 2 %); a wheel worn to the rail's shape (conformal)
    /// spreads it over the search's whole reach, 20 mm each side.
    #[test]
    fn band_of_hertzian_and_conformal_contact() {
        use crate::contact::hertz::{Elastic, contact_modulus, hertz};
        let r = CROWN_RADIUS;
        let (crown, rail, flat) = crown_and_flat();
        let h = hertz(
            0.5 / r,
            0.5 / r,
            80e3,
            contact_modulus(Elastic::STEEL, Elastic::STEEL),
        )
        .unwrap();
        let (w, rl) = (Heights::new(&flat), Heights::new(&rail));
        let band = |w: &Heights| {
            conformal_band(
                &gaps_to(w, &rl, -1.0, 2e-4),
                &gaps_to(w, &rl, 1.0, 2e-4),
                h.approach,
            )
        };
        let (lo, hi) = band(&w);
        let expect = 1.1f64.sqrt() * h.b;
        assert!(
            (hi / expect - 1.0).abs() < 0.02 && (-lo / expect - 1.0).abs() < 0.02,
            "{lo} {hi} vs {expect}"
        );
        let groove: Vec<(f64, f64)> = crown.iter().map(|&(y, z)| (y, -z)).collect();
        let worn = Profile::new("worn", ProfileKind::Wheel, &groove).unwrap();
        let (lo, hi) = band(&Heights::new(&worn));
        assert!(
            hi >= BAND_REACH - 1e-9 && lo <= -BAND_REACH + 1e-9,
            "{lo} {hi}"
        );
    }

    /// A search asked for a short reach first and extended later finds the
    /// gaps, to the bit, that one search to the farther reach finds, and
    /// stops at the first gap beyond each reach (a flat wheel on a 300 mm
    /// crown, both sides).
    #[test]
    fn gap_search_extends_to_the_same_gaps() {
        let (_, rail, flat) = crown_and_flat();
        let (rail, wheel) = (Heights::new(&rail), Heights::new(&flat));
        for sign in [-1.0, 1.0] {
            let once = gaps_to(&wheel, &rail, sign, 2e-4);
            let mut search = GapSearch::new(&wheel, &rail, 0.0, 0.0, 0.0, sign);
            search.reach(2e-5);
            let short = search.gaps().len();
            // gap = d²/2R: 2e-5 m at 3.5 mm, 2e-4 m at 11 mm.
            assert!(
                (60..80).contains(&short) && once.len() > 200,
                "{short} {}",
                once.len()
            );
            assert!(search.gaps()[short - 1] > 2e-5);
            assert!(search.gaps()[..short - 1].iter().all(|&g| g <= 2e-5));
            search.reach(1e-5);
            assert_eq!(search.gaps().len(), short);
            search.reach(2e-4);
            assert_eq!(search.gaps(), &once[..]);
        }
    }

    /// Deposits keep every bit of area, wherever the band falls.
    #[test]
    fn deposit_conserves_area() {
        let wheel = s1002();
        let grid = LateralGrid::covering(&wheel, GRID_STEP);
        let mut w = ProfileWear::new(grid);
        let heights = Heights::new(&wheel);
        let at = |y_centre, b, angle, direction, band| Placement {
            y_centre,
            offset: 0.0,
            b,
            angle,
            direction,
            band: Some(band),
            surface: (&heights, -1.0),
        };
        w.add_patch(&at(-0.030, 0.004, 1.2, -1.0, (0.0, 0.0)), &[1.0; 20], |m| m);
        w.add_patch(&at(0.0, 0.006, 0.02, 1.0, (-0.01, 0.0)), &[0.5; 20], |m| m);
        w.add_patch(
            &at(0.0599, 0.006, 0.02, 1.0, (0.0, 0.02)),
            &[0.5; 20],
            |m| m,
        );
        w.add_patch(
            &at(-0.036, 0.003, 1.1, -1.0, (-0.015, 0.004)),
            &[0.5; 20],
            |m| m,
        );
        assert!((w.total() - 50.0).abs() < 1e-9, "{}", w.total());
        assert!(w.area.iter().all(|&a| a >= 0.0));
    }

    /// A patch spread over a conformal band wears the profile as a rigid
    /// approach along the centre's normal would: on a wheel worn to a
    /// 15 mm circular groove, a patch centred where the groove is at 60°
    /// with a band over 20°…75° gives mean radial depths around 30° and 52°
    /// (on one side of the centre, so one stretch) in the ratio of
    /// cos δ₀ + sin δ₀ tan δ over the same nodes, within 2 % (the strips'
    /// discreteness), and keeps its area.
    #[test]
    fn band_wear_follows_a_rigid_approach() {
        let r = 0.015;
        // The wheel surface (−z) is the groove: the local contact angle
        // atan(−dz/dy) at y = r sin t is t.
        let arc: Vec<(f64, f64)> = (-85..=85)
            .map(|i| {
                let t = (i as f64).to_radians();
                (r * t.sin(), r * t.cos() - r)
            })
            .collect();
        let wheel = Profile::new("groove", ProfileKind::Wheel, &arc).unwrap();
        let heights = Heights::new(&wheel);
        let y_at = |deg: f64| r * deg.to_radians().sin();
        let mut w = ProfileWear::new(LateralGrid::covering(&wheel, GRID_STEP));
        let angle = 60f64.to_radians();
        let centre = y_at(60.0);
        let at = Placement {
            y_centre: centre,
            offset: 0.0,
            b: 1e-3,
            angle,
            direction: 1.0,
            band: Some((y_at(20.0) - centre, y_at(75.0) - centre)),
            surface: (&heights, -1.0),
        };
        w.add_patch(&at, &[1.0; 400], |m| m * 1e-9);
        assert!((w.total() / 400e-9 - 1.0).abs() < 1e-9);
        let depth = w.depth();
        // Nodes within ±0.5 mm of a place: the mean depth and the mean share.
        let around = |deg: f64| {
            let k = ((y_at(deg) - w.grid.y0) / w.grid.step).round() as usize;
            let nodes = k - 2..=k + 2;
            let share = |i: usize| angle.cos() + angle.sin() * (w.grid.y(i) / r).asin().tan();
            (
                nodes.clone().map(|i| depth[i]).sum::<f64>(),
                nodes.map(share).sum::<f64>(),
            )
        };
        let ((steep, s_steep), (shallow, s_shallow)) = (around(52.0), around(30.0));
        let expect = s_steep / s_shallow;
        assert!(
            (steep / shallow / expect - 1.0).abs() < 0.02,
            "{steep:e} / {shallow:e} vs {expect}"
        );
    }

    /// Smoothing keeps the removed area within 1e-12 (the test of the
    /// wear loop's smoothing step: "area conserved within 1 %") and
    /// spreads a spike over about ±3σ.
    #[test]
    fn smoothing_conserves_area() {
        let wheel = s1002();
        let grid = LateralGrid::covering(&wheel, GRID_STEP);
        let mut w = ProfileWear::new(grid);
        w.area[3] = 2.0;
        w.area[200] = 1.0;
        w.area[w.grid.n - 1] = 0.5;
        let s = w.smoothed(1e-3);
        assert!((s.total() - w.total()).abs() < 1e-12 * w.total());
        assert!(s.area[200] < 0.2 && s.area[212] > 0.0 && s.area[213] == 0.0);
        assert!(s.area.iter().all(|&a| a >= 0.0));
    }

    /// The resampled S1002 measures like the design (Sd, Sh, qR within
    /// 0.005 mm), and a uniform radial wear of 1 mm lowers every node by 1 mm.
    #[test]
    fn resample_and_wear() {
        let wheel = s1002();
        let grid = LateralGrid::covering(&wheel, GRID_STEP);
        let r = resampled(&wheel, &grid).unwrap();
        let (m, m0) = (
            crate::profile::measure::measure(&r).unwrap(),
            crate::profile::measure::measure(&wheel).unwrap(),
        );
        assert!(
            (m.sd - m0.sd).abs() < 5e-6
                && (m.sh - m0.sh).abs() < 5e-6
                && (m.qr - m0.qr).abs() < 5e-6,
            "{m:?} vs {m0:?}"
        );
        let mut w = ProfileWear::new(grid.clone());
        w.area.iter_mut().for_each(|a| *a = 1e-3 * grid.step);
        let worn = worn(&r, &w, "worn").unwrap();
        for (p, q) in worn.points().iter().zip(r.points()) {
            assert!((q.1 - p.1 - 1e-3).abs() < 1e-12);
        }
    }
}
