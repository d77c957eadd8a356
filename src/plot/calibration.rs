//! A calibration's figure: a group's (or one wheelset's) measured Sd, Sh
//! and qR against the distance since reprofiling, over the group's
//! trajectory at its calibrated factor (smoothed as the fit has it, at
//! its fitted flange friction where it has one), at the law's own rates,
//! and at the P10 and P90 of the factor, with the limits drawn.

use super::{Figure, Level, Panel, Series, SeriesKind, file_stem};
use crate::fleet::calibration::{Calibration, measured_wheel};
use crate::fleet::forecast::TrajectoryOutcome;
use crate::fleet::inputs::{Fleet, MeasurementHistory, Z_80};

/// The figure of group `group` of `c` (its trajectory `t`), or of its
/// wheelset `wheelset` (an index into the fleet) where given: the
/// inspections as points; the trajectory's worn wheel at the factor k (its
/// distances divided by k), at 1, and at the factor's P10 and P90 — for a
/// group, those of a wheelset of it not yet measured (its uncertainty and
/// its wheelsets' spread τ); for a wheelset, its posterior's.
pub fn calibration(
    fleet: &Fleet,
    history: &MeasurementHistory,
    c: &Calibration,
    t: &TrajectoryOutcome,
    group: usize,
    wheelset: Option<usize>,
) -> Figure {
    let g = &c.groups[group];
    let (k, p10, p90, who) =
        match wheelset.and_then(|w| c.wheelsets.iter().find(|x| x.wheelset == w)) {
            Some(w) => (
                w.fit.k,
                w.fit.interval.0,
                w.fit.interval.1,
                format!("wheelset `{}`", fleet.wheelsets[w.wheelset].id),
            ),
            None => {
                let se = (g.fit.interval.1 / g.fit.interval.0).ln() / (2.0 * Z_80);
                let sd = se.hypot(g.spread);
                (
                    g.fit.k,
                    g.fit.k * (-Z_80 * sd).exp(),
                    g.fit.k * (Z_80 * sd).exp(),
                    format!("group `{}`", g.id),
                )
            }
        };
    // The fits' curves (smoothed; at the group's flange friction where
    // fitted) stretched by each factor; the law's own rates on the
    // trajectory's own steps.
    let curve = |factor: f64, gauge: usize| -> Vec<(f64, f64)> {
        g.curves
            .steps()
            .map(|(x, v)| (x / factor / 1e3, v[gauge] * 1e3))
            .collect()
    };
    let side = measured_wheel(&t.steps);
    let unscaled = |gauge: usize| -> Vec<(f64, f64)> {
        t.steps
            .iter()
            .map(|s| {
                let w = &s.wheels[side];
                (s.distance / 1e3, [w.sd, w.sh, w.qr][gauge] * 1e3)
            })
            .collect()
    };
    let measured: Vec<_> = history
        .inspections
        .iter()
        .filter(|i| match wheelset {
            Some(w) => i.wheelset == w,
            None => c
                .wheelsets
                .iter()
                .any(|x| x.wheelset == i.wheelset && x.group == group),
        })
        .collect();
    let limits = &fleet.limits;
    let nominal = 2.0 * fleet.vehicle_types[t.vehicle_type].vehicle.wheel_radius;
    let levels = [
        ("Sd min", limits.sd_min_at(nominal)),
        ("Sh max", limits.sh_max),
        ("qR min", limits.qr_min),
    ];
    let panels = ["Sd", "Sh", "qR"]
        .iter()
        .enumerate()
        .map(|(gauge, name)| {
            let mut p = Panel::new(
                format!("{name}: {} inspections", measured.len()),
                "distance since reprofiling [km]",
                &format!("{name} [mm]"),
            );
            p.series.push(Series {
                label: "measured".into(),
                points: measured
                    .iter()
                    .map(|i| (i.since_reprofiling / 1e3, [i.sd, i.sh, i.qr][gauge] * 1e3))
                    .collect(),
                kind: SeriesKind::Points,
            });
            let friction = g.flange_mu.as_ref().map_or(String::new(), |f| {
                format!(", flange friction x{:.2}", f.factor)
            });
            for (label, factor) in [
                (format!("calibrated, k = {k:.3}{friction}"), k),
                (format!("P10 of k ({p10:.3})"), p10),
                (format!("P90 of k ({p90:.3})"), p90),
            ] {
                p.series.push(Series {
                    label,
                    points: curve(factor, gauge),
                    kind: SeriesKind::Line,
                });
            }
            p.series.push(Series {
                label: "the law's rates, k = 1".to_string(),
                points: unscaled(gauge),
                kind: SeriesKind::Line,
            });
            p.levels.push(Level {
                label: format!("{} {:.1} mm", levels[gauge].0, levels[gauge].1 * 1e3),
                y: levels[gauge].1 * 1e3,
            });
            p
        })
        .collect();
    let name = match wheelset {
        Some(w) => format!("calibration-{}", file_stem(&fleet.wheelsets[w].id)),
        None => format!("calibration-{}", file_stem(&g.id)),
    };
    Figure {
        name,
        title: format!("calibration of {who} (trajectory `{}`)", g.id),
        panels,
        columns: 3,
    }
}
