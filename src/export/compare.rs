//! The comparison of scenarios (`railwear compare`) as a table.

use super::{ColumnType, Table, TableSchema, col};
use crate::fleet::compare::{Comparison, change};

use ColumnType::{Float, Int, Text};

/// One row per (scenario, vehicle type, route).
pub static COMPARE: TableSchema = TableSchema {
    name: "compare",
    doc: "(scenario, vehicle type, route): reprofiling interval, shop visits and rail life, and their change against the first scenario",
    columns: &[
        col(
            "scenario",
            Text,
            false,
            "the scenario's name (the first is the base)",
        ),
        col(
            "vehicle_type",
            Text,
            false,
            "the vehicle type (the fleet file's name)",
        ),
        col("route", Text, false, "the route (the fleet file's name)"),
        col(
            "wheelsets",
            Int,
            false,
            "wheelsets of that type on that route",
        ),
        col(
            "reprofiling_interval_km",
            Float,
            true,
            "mean distance from a new or reprofiled wheel to its first limit; empty where none reaches one",
        ),
        col(
            "interval_change_pct",
            Float,
            true,
            "its change against the first scenario",
        ),
        col(
            "reprofilings_per_year",
            Float,
            false,
            "reprofilings per year over the horizon, all those wheelsets",
        ),
        col(
            "reprofilings_change_pct",
            Float,
            true,
            "its change against the first scenario",
        ),
        col(
            "replacements_per_year",
            Float,
            false,
            "replacements (cut below the scrap diameter) per year over the horizon",
        ),
        col(
            "rail_life_years",
            Float,
            true,
            "years until the route's first rail section reaches the side-wear limit under the scenario's traffic",
        ),
        col(
            "rail_life_change_pct",
            Float,
            true,
            "its change against the first scenario",
        ),
        col("rail_section", Text, true, "that section"),
    ],
};

/// The comparison's table.
pub fn table(c: &Comparison) -> Table {
    let mut t = Table::new(&COMPARE);
    for r in &c.rows {
        let base = c.base_of(r);
        t.push(vec![
            r.scenario.as_str().into(),
            r.vehicle_type.as_str().into(),
            r.route.as_str().into(),
            r.wheelsets.into(),
            r.interval.map(|v| v / 1e3).into(),
            change(r.interval, base.and_then(|b| b.interval)).into(),
            r.reprofilings_per_year.into(),
            change(
                Some(r.reprofilings_per_year),
                base.map(|b| b.reprofilings_per_year),
            )
            .into(),
            r.replacements_per_year.into(),
            r.rail_life.into(),
            change(r.rail_life, base.and_then(|b| b.rail_life)).into(),
            r.rail_section.clone().into(),
        ]);
    }
    t
}

/// The comparison as text, one line per row.
pub fn text(c: &Comparison) -> String {
    let pct = |v: Option<f64>| v.map_or("      ".into(), |v| format!("{v:+5.0}%"));
    let mut out = format!(
        "{:<14} {:<14} {:<14} {:>9} {:>13} {:>6} {:>14} {:>6} {:>14} {:>6}\n",
        "scenario",
        "vehicle type",
        "route",
        "wheelsets",
        "interval km",
        "Δ",
        "reprofilings/y",
        "Δ",
        "rail life y",
        "Δ"
    );
    for r in &c.rows {
        let base = c.base_of(r);
        out += &format!(
            "{:<14} {:<14} {:<14} {:>9} {:>13} {} {:>14.1} {} {:>14} {}\n",
            r.scenario,
            r.vehicle_type,
            r.route,
            r.wheelsets,
            r.interval
                .map_or("none".into(), |v| format!("{:.0}", v / 1e3)),
            pct(change(r.interval, base.and_then(|b| b.interval))),
            r.reprofilings_per_year,
            pct(change(
                Some(r.reprofilings_per_year),
                base.map(|b| b.reprofilings_per_year)
            )),
            r.rail_life.map_or("none".into(), |v| format!("{v:.1}")),
            pct(change(r.rail_life, base.and_then(|b| b.rail_life))),
        );
    }
    out
}
