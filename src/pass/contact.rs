//! The wheel–rail contact as a pass sees it: the contact table of the
//! wheelset on its track with each patch's Hertzian size precomputed at
//! unit load (a, b ∝ N^(1/3), approach ∝ N^(2/3) at fixed curvatures), the
//! load shared between two patches by their Hertzian approach, and the
//! creep forces of every patch from the wheelset's motion.

use crate::contact::Side;
use crate::contact::creep::CreepMethod;
use crate::contact::geometry::ContactPoint;
use crate::contact::hertz::{Elastic, contact_modulus, hertz};
use crate::contact::kalker::KalkerCoefficients;
use crate::contact::patches::curvatures;
use crate::contact::table::{ContactTable, row_position};
use crate::contact::{CreepForces, CreepInput};
use crate::error::Result;

/// A contact point with its Hertzian patch at 1 N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchGeometry {
    /// The rigid contact point.
    pub point: ContactPoint,
    /// Semi-axis in the rolling direction at 1 N [m].
    pub a1: f64,
    /// Lateral semi-axis at 1 N [m].
    pub b1: f64,
    /// Approach at 1 N [m].
    pub approach1: f64,
    /// Kalker's coefficients of the patch (its axis ratio does not change with load).
    pub kalker: KalkerCoefficients,
}

impl PatchGeometry {
    fn new(point: ContactPoint, e_star: f64, nu: f64) -> Result<Self> {
        let (big_a, big_b) = curvatures(&point);
        let h = hertz(big_a, big_b, 1.0, e_star)?;
        Ok(Self {
            point,
            a1: h.a,
            b1: h.b,
            approach1: h.approach,
            kalker: KalkerCoefficients::new(h.a, h.b, nu),
        })
    }

    fn lerp(a: &Self, b: &Self, f: f64) -> Self {
        let l = |p: f64, q: f64| p + f * (q - p);
        let (ka, kb) = (&a.kalker, &b.kalker);
        Self {
            point: a.point.lerp(&b.point, f),
            a1: l(a.a1, b.a1),
            b1: l(a.b1, b.b1),
            approach1: l(a.approach1, b.approach1),
            kalker: KalkerCoefficients {
                c11: l(ka.c11, kb.c11),
                c22: l(ka.c22, kb.c22),
                c23: l(ka.c23, kb.c23),
                c33: l(ka.c33, kb.c33),
            },
        }
    }
}

/// One or two patches of a wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelGeometry {
    /// The touching point.
    pub primary: PatchGeometry,
    /// A second point within the two-point gap.
    pub secondary: Option<PatchGeometry>,
}

/// The contact table with precomputed patches.
#[derive(Debug, Clone)]
pub struct ContactModel {
    y0: f64,
    step: f64,
    rows: Vec<[WheelGeometry; 2]>,
    /// Shear modulus of the pair [Pa].
    pub g: f64,
    /// Poisson's ratio of the pair [-].
    pub nu: f64,
}

impl ContactModel {
    /// Precomputes the patches of every row of `table` for wheel and rail steel `elastic`.
    pub fn new(table: &ContactTable, elastic: Elastic) -> Result<Self> {
        let e_star = contact_modulus(elastic, elastic);
        let rows = table
            .rows()
            .iter()
            .map(|r| {
                let wheel = |side: Side| -> Result<WheelGeometry> {
                    let c = r.side(side);
                    Ok(WheelGeometry {
                        primary: PatchGeometry::new(c.primary, e_star, elastic.poisson)?,
                        secondary: c
                            .secondary
                            .map(|s| PatchGeometry::new(s, e_star, elastic.poisson))
                            .transpose()?,
                    })
                };
                Ok([wheel(Side::Left)?, wheel(Side::Right)?])
            })
            .collect::<Result<Vec<_>>>()?;
        let (y0, step) = table.grid();
        Ok(Self {
            y0,
            step,
            rows,
            g: elastic.shear_modulus(),
            nu: elastic.poisson,
        })
    }

    /// The first shift [m], the step [m] and the rows (left, right wheel) of the table.
    pub(crate) fn rows(&self) -> (f64, f64, &[[WheelGeometry; 2]]) {
        (self.y0, self.step, &self.rows)
    }

    /// Largest tabulated shift magnitude [m].
    pub fn range(&self) -> (f64, f64) {
        (self.y0, self.y0 + self.step * (self.rows.len() - 1) as f64)
    }

    /// The wheel's patches at relative shift `y` [m]: the primary patch
    /// interpolated, a secondary taken from the nearer row that has one.
    pub fn wheel(&self, y: f64, side: Side) -> WheelGeometry {
        let idx = |s: Side| if s == Side::Left { 0 } else { 1 };
        let (k, f) = row_position(self.y0, self.step, self.rows.len(), y);
        let a = &self.rows[k][idx(side)];
        let Some(next) = self.rows.get(k + 1) else {
            return *a;
        };
        let b = &next[idx(side)];
        let primary = PatchGeometry::lerp(&a.primary, &b.primary, f);
        let secondary = match (a.secondary, b.secondary) {
            (Some(p), Some(q)) => Some(PatchGeometry::lerp(&p, &q, f)),
            (Some(p), None) if f < 0.5 => Some(p),
            (None, Some(q)) if f >= 0.5 => Some(q),
            _ => None,
        };
        WheelGeometry { primary, secondary }
    }

    /// Where the touching point of `side` at shift `y` [m] really lies,
    /// for placing wear: the interpolated point with weight 1 between rows
    /// whose touching points are one point moving; across a jump (tread to
    /// flange), the two rows' own points, weighted by the share of the way
    /// to each. The dynamics take the interpolated patch (a smooth
    /// transfer of the load), but no wheel or rail surface lies between the
    /// two points, and wear placed there would cut a groove where they
    /// never touch.
    pub fn touching_points(&self, y: f64, side: Side) -> [(ContactPoint, f64); 2] {
        let idx = |s: Side| if s == Side::Left { 0 } else { 1 };
        let (k, f) = row_position(self.y0, self.step, self.rows.len(), y);
        let a = self.rows[k][idx(side)].primary.point;
        let Some(next) = self.rows.get(k + 1) else {
            return [(a, 1.0), (a, 0.0)];
        };
        let b = next[idx(side)].primary.point;
        if (a.y_wheel - b.y_wheel).abs() < SAME_POINT {
            [(a.lerp(&b, f), 1.0), (b, 0.0)]
        } else {
            [(a, 1.0 - f), (b, f)]
        }
    }
}

/// Largest move of a contact point on the wheel between neighbouring
/// table rows (0.1 mm of shift apart) that is still the same point moving
/// [m]: a point moves about 0.2 mm per row on S1002/UIC60 (tread, root and
/// flank alike); a larger move is a jump from one part of the profile to
/// another.
pub(crate) const SAME_POINT: f64 = 1e-3;

/// The loads of a wheel's patches [N] (vertical, in the track plane's
/// normal direction) sharing the wheel's vertical load `q`: both patches
/// approach by the same vertical `d` above their own (vertical) gap, which
/// is `(d − gap)·cos δ` along a patch's normal (Hertz: N = ((d − gap) cos δ
/// / approach1)^1.5, its vertical part N cos δ).
pub fn share_load(w: &WheelGeometry, q: f64) -> [f64; 2] {
    let Some(s) = w.secondary else {
        return [q, 0.0];
    };
    let p = &w.primary;
    // Vertical load = c · (d − gap)^1.5 on each patch.
    let c = |g: &PatchGeometry| {
        let cos = g.point.contact_angle.cos();
        cos.powf(2.5) / g.approach1.powf(1.5)
    };
    let (cp, cs) = (c(p), c(&s));
    // Newton on the common approach d from the primary-alone value, above
    // the root: the load is convex and increasing in d, so the iterates
    // fall monotonically onto it.
    let mut d = p.point.gap + (q / cp).powf(2.0 / 3.0);
    for _ in 0..30 {
        let (ep, es) = ((d - p.point.gap).max(0.0), (d - s.point.gap).max(0.0));
        let f = cp * ep.powf(1.5) + cs * es.powf(1.5) - q;
        let df = 1.5 * (cp * ep.sqrt() + cs * es.sqrt());
        if df <= 0.0 {
            break;
        }
        let step = f / df;
        d -= step;
        if step.abs() < 1e-12 * d.abs().max(1e-9) {
            break;
        }
    }
    let load = |g: &PatchGeometry, c: f64| c * (d - g.point.gap).max(0.0).powf(1.5);
    let (qp, qs) = (load(p, cp), load(&s, cs));
    let scale = q / (qp + qs).max(f64::MIN_POSITIVE);
    [qp * scale, qs * scale]
}

/// The motion of a wheelset relative to its rail, for the creepages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetMotion {
    /// Speed along the track [m/s].
    pub speed: f64,
    /// Lateral velocity relative to the rail [m/s].
    pub lateral_rate: f64,
    /// Yaw angle relative to the track tangent [rad].
    pub yaw: f64,
    /// Yaw rate relative to the track tangent [rad/s].
    pub yaw_rate: f64,
    /// Track curvature [1/m].
    pub curvature: f64,
    /// Nominal rolling radius: the wheelset spins at speed / radius [m].
    pub nominal_radius: f64,
    /// Lateral shift relative to the rail [m] (to find the contact's distance from the wheelset centre).
    pub shift: f64,
}

/// One patch's state in track-frame terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchForces {
    /// The patch.
    pub patch: PatchGeometry,
    /// Normal force [N].
    pub normal: f64,
    /// Semi-axes [m].
    pub a: f64,
    /// Lateral semi-axis [m].
    pub b: f64,
    /// Friction coefficient used [-].
    pub mu: f64,
    /// Creepages ξ, η [-] and spin φ [1/m] (Kalker's convention, contact frame).
    pub creepage: [f64; 3],
    /// Creep forces in the contact frame.
    pub creep: CreepForces,
    /// Lateral force on the wheel in the track plane [N].
    pub lateral: f64,
    /// Vertical force on the wheel, normal to the track plane [N].
    pub vertical: f64,
    /// Energy dissipated per distance rolled, −(Fx ξ + Fy η + Mz φ) [N = J/m].
    pub t_gamma: f64,
    /// The wear number of the source papers, −(Fx ξ + Fy η) without the spin term (melnik-2020, lubricants-2022) [N].
    pub t_gamma_without_spin: f64,
}

impl PatchForces {
    /// The tangential-contact input of this patch.
    pub fn creep_input(&self, g: f64, nu: f64) -> CreepInput {
        let [cksi, ceta, cphi] = self.creepage;
        CreepInput {
            a: self.a,
            b: self.b,
            fn_: self.normal,
            mu: self.mu,
            cksi,
            ceta,
            cphi,
            g,
            nu,
        }
    }
}

/// Creepages of a patch on side `side` (Garg & Dukkipati's nonlinear
/// expressions, flange-thickness-curves eqs. 21–28, in the track frame of `crate::contact`):
/// `ξ = 1 − σ l (κ + ψ̇/V) − r/r0`, `η = (ẏ/V − ψ)/cos δ`,
/// `φ = −σ sin δ / r0 + cos δ (κ + ψ̇/V)`, with σ = ±1 for left/right and
/// l the contact's lateral distance from the wheelset centre.
/// `trig` is the contact angle's (sin δ, cos δ), which the patch's forces need too.
pub fn creepages(p: &ContactPoint, trig: (f64, f64), side: Side, m: &WheelsetMotion) -> [f64; 3] {
    let sigma = side.sign();
    let l = sigma * (p.y_track - m.shift);
    let yaw_rate = m.curvature + m.yaw_rate / m.speed;
    let (s, c) = trig;
    [
        1.0 - sigma * l * yaw_rate - p.rolling_radius / m.nominal_radius,
        (m.lateral_rate / m.speed - m.yaw) / c,
        -sigma * s / m.nominal_radius + c * yaw_rate,
    ]
}

/// Forces of one patch carrying vertical load `q` [N] at friction `mu` [-]. The normal force
/// follows from the vertical balance `q = N cos δ + σ Fy sin δ`, with Fy
/// from the creep law at the normal force of the previous estimate (two
/// rounds: the ratio Fy/N changes little between them); `trig` is the
/// contact angle's (sin δ, cos δ).
pub fn patch_forces(
    patch: &PatchGeometry,
    trig: (f64, f64),
    side: Side,
    q: f64,
    creepage: [f64; 3],
    mu: f64,
    method: &CreepMethod,
    g: f64,
    nu: f64,
) -> PatchForces {
    let sigma = side.sign();
    let (s, c) = trig;
    let mut normal = q / c;
    let mut out = PatchForces {
        patch: *patch,
        normal,
        a: 0.0,
        b: 0.0,
        mu,
        creepage,
        creep: CreepForces::default(),
        lateral: 0.0,
        vertical: 0.0,
        t_gamma: 0.0,
        t_gamma_without_spin: 0.0,
    };
    // The patch size scales with N^(1/3): the exact cube root first, then
    // a Newton step from it for the corrected load (which differs by ~10 %).
    let mut scale = normal.max(1.0).cbrt();
    for round in 0..2 {
        if round > 0 {
            let n = normal.max(1.0);
            scale -= (scale * scale * scale - n) / (3.0 * scale * scale);
            scale -= (scale * scale * scale - n) / (3.0 * scale * scale);
        }
        out.normal = normal.max(0.0);
        out.a = patch.a1 * scale;
        out.b = patch.b1 * scale;
        out.creep = if out.normal > 0.0 {
            method.evaluate_with(&out.creep_input(g, nu), &patch.kalker)
        } else {
            CreepForces::default()
        };
        let ratio = if out.normal > 0.0 {
            out.creep.fy / out.normal
        } else {
            0.0
        };
        // A denominator near zero is the flange climbing (Nadal's limit); keep N finite.
        normal = q / (c + sigma * ratio * s).max(0.05);
    }
    let f = &out.creep;
    out.lateral = -sigma * out.normal * s + f.fy * c;
    out.vertical = out.normal * c + sigma * f.fy * s;
    out.t_gamma_without_spin = -(f.fx * creepage[0] + f.fy * creepage[1]);
    out.t_gamma = out.t_gamma_without_spin - f.mz * creepage[2];
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::geometry::{SearchParameters, Track, Wheelset};
    use crate::profile::{rail::RailHead, s1002};

    /// Across the tread-to-flange jump of a new S1002 on UIC60 1:40 (the
    /// touching point leaps from the root, −32.6 mm, to the flank,
    /// −38.8 mm, between 6.2 and 6.3 mm of shift), the interpolated patch
    /// of the dynamics passes between the two, but the wear is placed at
    /// the rows' own points only, with weights adding up to one.
    #[test]
    fn wear_is_placed_at_real_touching_points() {
        let ws = Wheelset::symmetric(s1002::s1002(), 1.36, 0.46);
        let tr = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
        let table =
            ContactTable::build(&ws, &tr, 0.0, 0.01, 1e-4, SearchParameters::default()).unwrap();
        let model = ContactModel::new(&table, Elastic::STEEL).unwrap();
        let between = |y_wheel: f64| y_wheel > -0.0385 && y_wheel < -0.0330;
        let mut interpolated_between = 0;
        for i in 0..=1000 {
            let y = i as f64 * 1e-5;
            if between(model.wheel(y, Side::Left).primary.point.y_wheel) {
                interpolated_between += 1;
            }
            let places = model.touching_points(y, Side::Left);
            assert!((places[0].1 + places[1].1 - 1.0).abs() < 1e-12);
            for (p, w) in places {
                assert!(
                    w == 0.0 || !between(p.y_wheel),
                    "y {y}: {:.2} mm",
                    p.y_wheel * 1e3
                );
            }
        }
        assert!(interpolated_between > 0);
    }

    /// Two-patch load sharing: equal patches at equal gaps share equally;
    /// a second patch whose gap exceeds the first patch's approach gets
    /// nothing; the shares always add up to the wheel load.
    #[test]
    fn load_sharing_by_elastic_approach() {
        let ws = Wheelset::symmetric(s1002::s1002(), 1.36, 0.46);
        let tr = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
        let table =
            ContactTable::build(&ws, &tr, 0.0, 0.0, 1e-4, SearchParameters::default()).unwrap();
        let model = ContactModel::new(&table, Elastic::STEEL).unwrap();
        let p = model.wheel(0.0, Side::Left).primary;
        let q = 100e3;
        let twin = WheelGeometry {
            primary: p,
            secondary: Some(p),
        };
        let [a, b] = share_load(&twin, q);
        assert!(
            (a - 0.5 * q).abs() < 1e-6 * q && (b - 0.5 * q).abs() < 1e-6 * q,
            "{a} {b}"
        );
        let cos = p.point.contact_angle.cos();
        let d_alone = p.approach1 * (q / cos).powf(2.0 / 3.0) / cos;
        // The loads with a second patch like the first but `gap` [m] further away.
        let with_gap = |gap: f64| {
            let second = PatchGeometry {
                point: ContactPoint { gap, ..p.point },
                ..p
            };
            share_load(
                &WheelGeometry {
                    primary: p,
                    secondary: Some(second),
                },
                q,
            )
        };
        let [a, b] = with_gap(1.5 * d_alone);
        assert!((a - q).abs() < 1e-9 * q && b == 0.0);
        let [a, b] = with_gap(0.3 * d_alone);
        assert!(a > b && b > 0.0 && (a + b - q).abs() < 1e-9 * q);
    }
}
