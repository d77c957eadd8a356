//! The calibration's report (`railwear calibrate`): its tables (the
//! factors of every group and wheelset, the held-out inspections) and the
//! same as a Markdown page.

use super::{ColumnType, Table, TableSchema, Value, col};
use crate::fleet::calibration::{Calibration, FactorFit};
use crate::fleet::inputs::{Fleet, MeasurementHistory};

use ColumnType::{Date, Float, Int, Text};

/// One row per calibrated group and per calibrated wheelset.
pub static FACTORS: TableSchema = TableSchema {
    name: "calibration",
    doc: "trajectory group and per wheelset with inspections: its wear-rate factor, 80 % interval and residuals",
    columns: &[
        col("level", Text, false, "`group` or `wheelset`"),
        col(
            "trajectory_id",
            Text,
            false,
            "the group's trajectory (`TYPE/ROUTE/axleP`)",
        ),
        col(
            "wheelset_id",
            Text,
            true,
            "the wheelset (empty on a group's row)",
        ),
        col(
            "factor",
            Float,
            false,
            "the factor on every wear rate: a group's fitted to all its inspections, a wheelset's posterior about its group's",
        ),
        col("factor_p10", Float, false, "its 80 % interval's lower end"),
        col("factor_p90", Float, false, "its 80 % interval's upper end"),
        col(
            "own_factor",
            Float,
            true,
            "a wheelset's factor fitted to its own inspections alone (empty on a group's row)",
        ),
        col(
            "spread",
            Float,
            true,
            "a group's spread τ of its wheelsets' factors about it, on the log scale (empty on a wheelset's row)",
        ),
        col("inspections", Int, false, "inspections fitted"),
        col(
            "rmse_sd_mm",
            Float,
            false,
            "root-mean-square residual of Sd at the factor",
        ),
        col(
            "rmse_sh_mm",
            Float,
            false,
            "root-mean-square residual of Sh at the factor",
        ),
        col(
            "rmse_qr_mm",
            Float,
            false,
            "root-mean-square residual of qR at the factor",
        ),
        col(
            "beyond_trajectory",
            Int,
            true,
            "a group's inspections beyond its trajectory's last step at the factor, read along that step (empty on a wheelset's row)",
        ),
        col(
            "flange_mu_factor",
            Float,
            true,
            "a group's fitted factor on its route's flange friction (`calibrate --flange-mu-factors`; empty without one and on a wheelset's row)",
        ),
        col(
            "flange_mu_factor_p10",
            Float,
            true,
            "its 80 % interval's lower end",
        ),
        col(
            "flange_mu_factor_p90",
            Float,
            true,
            "its 80 % interval's upper end",
        ),
    ],
};

/// One row per held-out inspection.
pub static HELD_OUT: TableSchema = TableSchema {
    name: "calibration_holdout",
    doc: "wheelset's last inspection, predicted from its earlier ones (calibrated) and at the law's own rates",
    columns: &[
        col("wheelset_id", Text, false, "the wheelset"),
        col("trajectory_id", Text, false, "its group's trajectory"),
        col("date", Date, false, "the inspection's date"),
        col(
            "km_since_reprofiling",
            Float,
            false,
            "its distance since reprofiling",
        ),
        col(
            "factor",
            Float,
            false,
            "the wheelset's factor from its earlier inspections and its group's others",
        ),
        col("sd_mm", Float, false, "Sd measured"),
        col("sh_mm", Float, false, "Sh measured"),
        col("qr_mm", Float, false, "qR measured"),
        col(
            "sd_calibrated_mm",
            Float,
            false,
            "Sd predicted at the factor",
        ),
        col(
            "sh_calibrated_mm",
            Float,
            false,
            "Sh predicted at the factor",
        ),
        col(
            "qr_calibrated_mm",
            Float,
            false,
            "qR predicted at the factor",
        ),
        col(
            "sd_uncalibrated_mm",
            Float,
            false,
            "Sd predicted at factor 1 (the law's own rates)",
        ),
        col(
            "sh_uncalibrated_mm",
            Float,
            false,
            "Sh predicted at factor 1",
        ),
        col(
            "qr_uncalibrated_mm",
            Float,
            false,
            "qR predicted at factor 1",
        ),
        col(
            "sd_p10_mm",
            Float,
            false,
            "the P10 of Sd predicted: the factor drawn from its posterior, the gauge's noise added",
        ),
        col("sd_p90_mm", Float, false, "its P90"),
        col("sh_p10_mm", Float, false, "the P10 of Sh predicted"),
        col("sh_p90_mm", Float, false, "its P90"),
        col("qr_p10_mm", Float, false, "the P10 of qR predicted"),
        col("qr_p90_mm", Float, false, "its P90"),
    ],
};

/// Both tables, in the order `railwear schema` lists them.
pub static ALL: [&TableSchema; 2] = [&FACTORS, &HELD_OUT];

fn mm(v: [f64; 3]) -> [f64; 3] {
    v.map(|x| x * 1e3)
}

/// The factors' table.
pub fn factors(fleet: &Fleet, c: &Calibration) -> Table {
    let mut t = Table::new(&FACTORS);
    let row = |t: &mut Table, g: usize, ws: Option<&str>, fit: &FactorFit, own: Option<f64>| {
        let group = &c.groups[g];
        let [sd, sh, qr] = mm(fit.rmse);
        let is_group = ws.is_none();
        let shape = group.flange_mu.as_ref().filter(|_| is_group);
        t.push(vec![
            if is_group { "group" } else { "wheelset" }.into(),
            group.id.as_str().into(),
            ws.into(),
            fit.k.into(),
            fit.interval.0.into(),
            fit.interval.1.into(),
            own.into(),
            is_group.then_some(group.spread).into(),
            fit.count.into(),
            sd.into(),
            sh.into(),
            qr.into(),
            is_group.then_some(group.beyond).into(),
            shape.map(|f| f.factor).into(),
            shape.map(|f| f.interval.0).into(),
            shape.map(|f| f.interval.1).into(),
        ]);
    };
    for (g, group) in c.groups.iter().enumerate() {
        row(&mut t, g, None, &group.fit, None);
    }
    for w in &c.wheelsets {
        let id = fleet.wheelsets[w.wheelset].id.as_str();
        let fit = FactorFit {
            count: w.own.count,
            ..w.fit
        };
        row(&mut t, w.group, Some(id), &fit, Some(w.own.k));
    }
    t
}

/// The held-out inspections' table.
pub fn held_out(fleet: &Fleet, history: &MeasurementHistory, c: &Calibration) -> Table {
    let mut t = Table::new(&HELD_OUT);
    for h in &c.held_out {
        let i = &history.inspections[h.inspection];
        let [sd, sh, qr] = mm([i.sd, i.sh, i.qr]);
        let [csd, csh, cqr] = mm(h.calibrated);
        let [usd, ush, uqr] = mm(h.uncalibrated);
        let mut row: Vec<Value> = vec![
            fleet.wheelsets[i.wheelset].id.as_str().into(),
            c.groups[h.group].id.as_str().into(),
            i.date.into(),
            (i.since_reprofiling / 1e3).into(),
            h.factor.into(),
            sd.into(),
            sh.into(),
            qr.into(),
            csd.into(),
            csh.into(),
            cqr.into(),
            usd.into(),
            ush.into(),
            uqr.into(),
        ];
        for (lo, hi) in h.band {
            row.extend([(lo * 1e3).into(), (hi * 1e3).into()]);
        }
        t.push(row);
    }
    t
}

/// The report as a Markdown page: the groups, the hold-out check, the
/// wheelsets furthest from their group.
pub fn markdown(fleet: &Fleet, history: &MeasurementHistory, c: &Calibration) -> String {
    let mut out = format!(
        "# Calibration of fleet `{}`\n\n\
         Measurement history `{}`: {} inspections of {} wheelsets. Gauge noise assumed \
         (one standard deviation): Sd {:.2} mm, Sh {:.2} mm, qR {:.2} mm. A factor k \
         multiplies every wear rate of the law; intervals are 80 % (P10–P90). \
         Method: docs/models/calibration.md.\n\n",
        fleet.name,
        history.file,
        history.inspections.len(),
        c.wheelsets.len(),
        c.noise.sd * 1e3,
        c.noise.sh * 1e3,
        c.noise.qr * 1e3,
    );
    out += "## Groups\n\n\
            | trajectory | wheelsets | inspections | k | P10 | P90 | spread τ | RMSE Sd / Sh / qR [mm] | beyond its trajectory |\n\
            |---|---|---|---|---|---|---|---|---|\n";
    for g in &c.groups {
        let [sd, sh, qr] = mm(g.fit.rmse);
        out += &format!(
            "| `{}` | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {sd:.2} / {sh:.2} / {qr:.2} | {} |\n",
            g.id,
            g.wheelsets,
            g.fit.count,
            g.fit.k,
            g.fit.interval.0,
            g.fit.interval.1,
            g.spread,
            g.beyond
        );
    }
    let shaped: Vec<_> = c
        .groups
        .iter()
        .filter_map(|g| g.flange_mu.as_ref().map(|f| (g, f)))
        .collect();
    if !shaped.is_empty() {
        out += "\n## Flange friction\n\n\
                The factor on each group's route flange friction, fitted on trajectories \
                run at the factors listed (interpolated between them; every wheelset at its \
                own wear-rate factor); the group's and its wheelsets' k above are fitted at it.\n\n\
                | trajectory | flange friction factor | P10 | P90 | factors run |\n|---|---|---|---|---|\n";
        for (g, f) in shaped {
            let tried: Vec<String> = f.tried.iter().map(|t| format!("{t:.2}")).collect();
            out += &format!(
                "| `{}` | {:.3} | {:.3} | {:.3} | {} |\n",
                g.id,
                f.factor,
                f.interval.0,
                f.interval.1,
                tried.join(", ")
            );
        }
    }
    out += "\n## Hold-out check\n\n";
    match c.hold_out_rmse(history) {
        None => out += "No wheelset has two inspections or more: nothing to hold out.\n",
        Some((cal, unc)) => {
            let [a, b, d] = mm(cal);
            let [e, f, g] = mm(unc);
            out += &format!(
                "Each wheelset's last inspection predicted from its earlier ones (its \
                 group refitted without every wheelset's last): {} inspections.\n\n\
                 | prediction | RMSE Sd [mm] | RMSE Sh [mm] | RMSE qR [mm] |\n|---|---|---|---|\n\
                 | calibrated | {a:.3} | {b:.3} | {d:.3} |\n\
                 | uncalibrated (k = 1) | {e:.3} | {f:.3} | {g:.3} |\n",
                c.held_out.len()
            );
            if let Some((inside, n)) = c.hold_out_coverage(history) {
                out += &format!(
                    "\n{inside} of {n} held-out gauges ({:.0} %) fall inside their P10–P90 band \
                     (the factor drawn from its posterior, the gauge's noise added; 80 % expected).\n",
                    100.0 * inside as f64 / n as f64
                );
            }
        }
    }
    out += "\n## Wheelsets furthest from their group\n\n\
            | wheelset | trajectory | inspections | k | P10 | P90 | own fit |\n|---|---|---|---|---|---|---|\n";
    let mut far: Vec<_> = c.wheelsets.iter().collect();
    let off = |w: &&crate::fleet::calibration::WheelsetCalibration| {
        (w.fit.k / c.groups[w.group].fit.k).ln().abs()
    };
    far.sort_by(|a, b| off(b).total_cmp(&off(a)));
    for w in far.iter().take(10) {
        out += &format!(
            "| `{}` | `{}` | {} | {:.3} | {:.3} | {:.3} | {:.3} |\n",
            fleet.wheelsets[w.wheelset].id,
            c.groups[w.group].id,
            w.own.count,
            w.fit.k,
            w.fit.interval.0,
            w.fit.interval.1,
            w.own.k
        );
    }
    out
}
