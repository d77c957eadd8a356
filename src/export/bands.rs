//! The forecast's bands (`railwear forecast --bands`) as tables: per
//! wheelset the P10/P50/P90 of its next event and the probability of each
//! limiting criterion; per month the fleet's reprofilings with their band.

use super::{ColumnType, Table, TableSchema, col};
use crate::fleet::forecast::bands::Bands;
use crate::fleet::inputs::Fleet;
use crate::fleet::limits::Limit;

use ColumnType::{Date, Float, Int, Text};

/// The limits, in the order of the `p_…` columns.
const LIMITS: [Limit; 5] = [
    Limit::SdMin,
    Limit::SdMax,
    Limit::ShMax,
    Limit::QrMin,
    Limit::CriticalSpeed,
];

/// One row per wheelset.
pub static WHEELSET_BANDS: TableSchema = TableSchema {
    name: "bands",
    doc: "wheelset: the P10/P50/P90 of its next reprofiling or replacement over the draws, and the probability of each limiting criterion",
    columns: &[
        col("wheelset_id", Text, false, "the wheelset"),
        col("vehicle_type", Text, false, "its vehicle type"),
        col("route", Text, false, "its route"),
        col(
            "wear_factor",
            Float,
            false,
            "its wear-rate factor (the calibration's, else 1)",
        ),
        col(
            "wear_factor_p10",
            Float,
            false,
            "the factor's P10 drawn from (the calibration's, else the stated prior's)",
        ),
        col("wear_factor_p90", Float, false, "its P90"),
        col(
            "calibrated",
            Int,
            false,
            "1 where a calibration gave the factor, 0 where the prior did",
        ),
        col("draws", Int, false, "draws the band is over"),
        col(
            "next_in_km_p10",
            Float,
            true,
            "distance from the start to its next event: P10 over the draws; empty where more than 10 % reach none",
        ),
        col("next_in_km_p50", Float, true, "its P50"),
        col("next_in_km_p90", Float, true, "its P90"),
        col(
            "next_date_p10",
            Date,
            true,
            "the date of its next event: P10",
        ),
        col("next_date_p50", Date, true, "its P50"),
        col("next_date_p90", Date, true, "its P90"),
        col(
            "p_sd_min",
            Float,
            false,
            "share of draws in which Sd below its minimum triggers the next event",
        ),
        col(
            "p_sd_max",
            Float,
            false,
            "share in which Sd above its maximum does",
        ),
        col("p_sh_max", Float, false, "share in which Sh does"),
        col("p_qr_min", Float, false, "share in which qR does"),
        col(
            "p_critical_speed",
            Float,
            false,
            "share in which the critical speed does",
        ),
        col(
            "p_none",
            Float,
            false,
            "share of draws reaching no next event",
        ),
    ],
};

/// One row per month with an event in a draw.
pub static PLAN_BANDS: TableSchema = TableSchema {
    name: "plan_bands",
    doc: "month within the horizon: the fleet's reprofilings over the draws",
    columns: &[
        col("month", Text, false, "`YYYY-MM`"),
        col(
            "reprofilings_mean",
            Float,
            false,
            "expected reprofilings that month (mean over the draws)",
        ),
        col("reprofilings_p10", Float, false, "their P10 over the draws"),
        col("reprofilings_p50", Float, false, "their P50"),
        col("reprofilings_p90", Float, false, "their P90"),
        col(
            "replacements_mean",
            Float,
            false,
            "expected replacements that month",
        ),
    ],
};

/// Both tables, in the order `railwear schema` lists them.
pub static ALL: [&TableSchema; 2] = [&WHEELSET_BANDS, &PLAN_BANDS];

/// The wheelsets' bands as a table.
pub fn wheelsets(fleet: &Fleet, b: &Bands) -> Table {
    let mut t = Table::new(&WHEELSET_BANDS);
    for wb in &b.wheelsets {
        let ws = &fleet.wheelsets[wb.wheelset];
        let f = ws.wear_factor;
        let (p10, p90) = match f.calibrated {
            true => (f.p10, f.p90),
            false => {
                let z = crate::fleet::inputs::Z_80 * b.params.prior_ln_sd;
                (f.k * (-z).exp(), f.k * z.exp())
            }
        };
        let mut row = vec![
            ws.id.as_str().into(),
            fleet.vehicle_types[ws.vehicle_type].name.as_str().into(),
            fleet.routes[ws.route].name.as_str().into(),
            f.k.into(),
            p10.into(),
            p90.into(),
            i64::from(f.calibrated).into(),
            b.params.draws.into(),
        ];
        row.extend(wb.next_distance.map(|d| d.map(|d| d / 1e3).into()));
        row.extend(wb.next_date.map(Into::into));
        row.extend(LIMITS.map(|l| {
            wb.criteria
                .iter()
                .find(|c| c.0 == l)
                .map_or(0.0, |c| c.1)
                .into()
        }));
        row.push(wb.none.into());
        t.push(row);
    }
    t
}

/// The months' bands as a table.
pub fn months(b: &Bands) -> Table {
    let mut t = Table::new(&PLAN_BANDS);
    for m in &b.months {
        t.push(vec![
            format!("{}-{:02}", m.month.0, m.month.1).into(),
            m.mean.into(),
            m.reprofilings[0].into(),
            m.reprofilings[1].into(),
            m.reprofilings[2].into(),
            m.replacements.into(),
        ]);
    }
    t
}
