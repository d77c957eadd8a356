//! Contact tables: the contact search tabulated over the wheelset lateral
//! shift, interpolated by the dynamics, with the rolling-radius difference
//! Δr(y) = r_left − r_right that the equivalent conicity is computed from.

use super::Side;
use super::geometry::{
    ContactPoint, ContactSearch, SearchParameters, Track, Wheelset, WheelsetContact,
};
use crate::error::{Error, Result};
use rayon::prelude::*;

/// The row below shift `y` [m] and the share of the way to the next one,
/// for `n` rows from `y0` every `step` (clamped to the table).
pub fn row_position(y0: f64, step: f64, n: usize, y: f64) -> (usize, f64) {
    let u = ((y - y0) / step).clamp(0.0, n.saturating_sub(1) as f64);
    // `as usize` truncates, which is the floor here (u ≥ 0) without a libm call.
    let k = (u as usize).min(n.saturating_sub(2));
    (k, u - k as f64)
}

/// Contacts of a wheelset on a track at evenly spaced lateral shifts.
#[derive(Debug, Clone)]
pub struct ContactTable {
    y0: f64,
    step: f64,
    rows: Vec<WheelsetContact>,
}

impl ContactTable {
    /// Tabulates the contact for shifts `y_from ..= y_to` [m] every `step` [m].
    pub fn build(
        wheelset: &Wheelset,
        track: &Track,
        y_from: f64,
        y_to: f64,
        step: f64,
        params: SearchParameters,
    ) -> Result<Self> {
        if !(step > 0.0) || !(y_to >= y_from) || !y_from.is_finite() || !y_to.is_finite() {
            return Err(Error::Parameter {
                name: "lateral shift range [m]",
                value: step,
                expected: "y_from ≤ y_to and a positive step",
            });
        }
        let n = ((y_to - y_from) / step + 1e-9).floor() as usize;
        if n > 1_000_000 {
            return Err(Error::Parameter {
                name: "lateral shift step [m]",
                value: step,
                expected: "at most 10⁶ shifts in the range",
            });
        }
        let search = ContactSearch::new(wheelset, track, params)?;
        // The rows are independent: solved on every core.
        let rows = (0..=n)
            .into_par_iter()
            .map(|k| search.solve(y_from + k as f64 * step))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            y0: y_from,
            step,
            rows,
        })
    }

    /// The tabulated rows, in increasing shift.
    pub fn rows(&self) -> &[WheelsetContact] {
        &self.rows
    }

    /// The rolling-radius difference Δr(y) [m] at each tabulated shift [m].
    pub fn delta_r(&self) -> Vec<(f64, f64)> {
        self.rows.iter().map(|r| (r.y, r.delta_r())).collect()
    }

    /// The primary contact of one side at shift `y` [m], linearly
    /// interpolated between the tabulated shifts (clamped to the table).
    /// Across a jump of the contact point (tread to flange) the values are
    /// blended over one table step.
    pub fn primary_at(&self, y: f64, side: Side) -> ContactPoint {
        let (k, f) = row_position(self.y0, self.step, self.rows.len(), y);
        let a = &self.rows[k].side(side).primary;
        match self.rows.get(k + 1) {
            Some(next) => a.lerp(&next.side(side).primary, f),
            None => *a,
        }
    }

    /// The rows' first shift [m] and step [m].
    pub fn grid(&self) -> (f64, f64) {
        (self.y0, self.step)
    }

    /// The table as CSV, one row per (shift, side, patch):
    /// `y_mm,side,patch,y_wheel_mm,y_rail_mm,rolling_radius_mm,contact_angle_rad,curv_wheel_lat_per_m,curv_rail_lat_per_m,delta_r_mm`.
    /// Patch 0 is the touching point, patch 1 a second point within the two-point gap.
    pub fn to_csv(&self) -> String {
        let mut out = String::from(
            "y_mm,side,patch,y_wheel_mm,y_rail_mm,rolling_radius_mm,contact_angle_rad,curv_wheel_lat_per_m,curv_rail_lat_per_m,delta_r_mm\n",
        );
        for row in &self.rows {
            for side in Side::BOTH {
                let c = row.side(side);
                for (patch, p) in std::iter::once(&c.primary)
                    .chain(c.secondary.as_ref())
                    .enumerate()
                {
                    out.push_str(&format!(
                        "{:.4},{},{},{:.4},{:.4},{:.4},{:.6},{:.4},{:.4},{:.5}\n",
                        row.y * 1e3,
                        side.name(),
                        patch,
                        p.y_wheel * 1e3,
                        p.y_rail * 1e3,
                        p.rolling_radius * 1e3,
                        p.contact_angle,
                        p.curv_wheel_lat,
                        p.curv_rail_lat,
                        row.delta_r() * 1e3
                    ));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::{rail::RailHead, s1002};

    /// Interpolation returns the rows at the nodes, the mean halfway
    /// between two nodes, and the end rows outside the table.
    #[test]
    fn interpolation_between_rows() {
        let w = s1002::s1002();
        let r = RailHead::Uic60.inclined(Some(40.0)).unwrap();
        let ws = Wheelset::symmetric(w, 1.36, 0.46);
        let tr = Track::symmetric(r, 1.435);
        let t = ContactTable::build(&ws, &tr, 0.001, 0.003, 0.001, SearchParameters::default())
            .unwrap();
        let rows = t.rows();
        assert_eq!(rows.len(), 3);
        let at_node = t.primary_at(0.002, Side::Left);
        assert!((at_node.rolling_radius - rows[1].left.primary.rolling_radius).abs() < 1e-15);
        let mid = t.primary_at(0.0025, Side::Right);
        let mean =
            0.5 * (rows[1].right.primary.contact_angle + rows[2].right.primary.contact_angle);
        assert!((mid.contact_angle - mean).abs() < 1e-12);
        assert_eq!(t.primary_at(-1.0, Side::Left), rows[0].left.primary);
        assert_eq!(
            t.primary_at(1.0, Side::Left).y_wheel,
            rows[2].left.primary.y_wheel
        );
    }
}
