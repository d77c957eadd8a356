//! The measurement history a calibration reads: inspections of the test
//! fleet's wheelsets over two reprofiling cycles, their distances since
//! reprofiling as given, from an odometer less the reprofiling's, or in a
//! cycle the history does not list; the same history from Parquet; and
//! bad histories refused with the file, row and column named.

use railwear::fleet::inputs::{Fleet, MeasurementHistory, Reprofiling};
use std::path::Path;

mod fleet_data;
use fleet_data::{scratch, write_fleet};

const HEADER: &str = "wheelset_id,date,km_since_reprofiling,odometer_km,sd_mm,sh_mm,qr_mm,diameter_mm,event,diameter_after_mm\n";

/// A-new over two cycles: its distance since reprofiling, then its
/// odometer less the reprofiling row's,
/// B-new over two by its distance since reprofiling (which falls: a
/// reprofiling the history does not list).
const HISTORY: &str = "\
A-new,2026-02-01,120,10120,32.4,28.1,10.6,999.5,,
A-new,2026-04-01,300,10300,32.2,28.2,10.4,,,
A-new,2026-05-02,,10350,,,,,reprofile,994
A-new,2026-08-01,,10800,32.45,28.0,10.7,994.0,,
B-new,2026-03-01,500,,32.1,28.3,10.35,,,
B-new,2026-09-01,40,,32.48,28.0,10.75,,,
";

fn history_in(dir: &Path, rows: &str) -> std::path::PathBuf {
    let path = dir.join("history.csv");
    std::fs::write(&path, format!("{HEADER}{rows}")).unwrap();
    path
}

#[test]
fn a_history_reads_its_cycles_and_distances() {
    let dir = scratch("measurements", "good");
    let fleet = Fleet::from_file(&write_fleet(&dir)).unwrap();
    let h = MeasurementHistory::read(&history_in(&dir, HISTORY), &fleet).unwrap();
    let a = fleet
        .wheelsets
        .iter()
        .position(|w| w.id == "A-new")
        .unwrap();
    let b = fleet
        .wheelsets
        .iter()
        .position(|w| w.id == "B-new")
        .unwrap();
    let seen: Vec<(usize, usize, f64)> = h
        .inspections
        .iter()
        .map(|i| (i.wheelset, i.cycle, i.since_reprofiling))
        .collect();
    assert_eq!(
        seen,
        vec![
            (a, 0, 120e3),
            (a, 0, 300e3),
            (a, 1, 450e3),
            (b, 0, 500e3),
            (b, 1, 40e3),
        ]
    );
    let first = &h.inspections[0];
    assert_eq!(first.date.to_string(), "2026-02-01");
    assert!((first.sd - 32.4e-3).abs() < 1e-12 && (first.qr - 10.6e-3).abs() < 1e-12);
    assert_eq!(first.diameter, Some(0.9995));
    assert_eq!(h.inspections[1].diameter, None);
    assert_eq!(
        h.reprofilings,
        vec![Reprofiling {
            wheelset: a,
            row: 4,
            date: chrono::NaiveDate::from_ymd_opt(2026, 5, 2).unwrap(),
            replaced: false,
            diameter_after: 0.994,
            odometer: Some(10_350e3),
            cycle: 1,
        }]
    );
    assert_eq!(h.cycle(a, 1).count(), 1);
    assert_eq!(h.inputs.len(), 1);
}

/// The same history as Parquet reads as the same inspections.
#[test]
fn a_parquet_history_reads_as_its_csv() {
    use railwear::export::{
        ColumnSpec, ColumnType, Format, RunMetadata, Table, TableSchema, Value, write_table,
    };
    const fn column(name: &'static str, kind: ColumnType) -> ColumnSpec {
        ColumnSpec {
            name,
            kind,
            nullable: true,
            doc: "",
        }
    }
    static HISTORY_TABLE: TableSchema = TableSchema {
        name: "history",
        doc: "inspection",
        columns: &[
            column("wheelset_id", ColumnType::Text),
            column("date", ColumnType::Date),
            column("km_since_reprofiling", ColumnType::Float),
            column("odometer_km", ColumnType::Float),
            column("sd_mm", ColumnType::Float),
            column("sh_mm", ColumnType::Float),
            column("qr_mm", ColumnType::Float),
            column("diameter_mm", ColumnType::Float),
            column("event", ColumnType::Text),
            column("diameter_after_mm", ColumnType::Float),
        ],
    };
    let dir = scratch("measurements", "parquet");
    let fleet = Fleet::from_file(&write_fleet(&dir)).unwrap();
    let csv = MeasurementHistory::read(&history_in(&dir, HISTORY), &fleet).unwrap();
    let mut t = Table::new(&HISTORY_TABLE);
    for line in HISTORY.lines() {
        t.push(
            line.split(',')
                .enumerate()
                .map(|(k, cell)| match (cell, k) {
                    ("", _) => Value::Null,
                    (_, 1) => chrono::NaiveDate::parse_from_str(cell, "%Y-%m-%d")
                        .unwrap()
                        .into(),
                    (_, 0 | 8) => cell.into(),
                    _ => cell.parse::<f64>().unwrap().into(),
                })
                .collect(),
        );
    }
    write_table(&t, &dir, Format::Parquet, &RunMetadata::new("", "", &[])).unwrap();
    let pq = MeasurementHistory::read(&dir.join("history.parquet"), &fleet).unwrap();
    let key = |h: &MeasurementHistory| -> Vec<String> {
        h.inspections
            .iter()
            .map(|i| {
                format!(
                    "{} {} {} {:.6} {:.9} {:.9} {:.9} {:?}",
                    i.wheelset, i.date, i.cycle, i.since_reprofiling, i.sd, i.sh, i.qr, i.diameter
                )
            })
            .collect()
    };
    assert_eq!(key(&pq), key(&csv));
    assert_eq!(pq.reprofilings.len(), 1);
    assert_eq!(pq.reprofilings[0].cycle, 1);
}

/// Bad histories: one clear error each, naming the file, the line and
/// the column, and what was expected.
#[test]
fn bad_histories_are_refused_with_row_and_column() {
    let dir = scratch("measurements", "bad");
    let fleet = Fleet::from_file(&write_fleet(&dir)).unwrap();
    let cases: [(&str, &str, &str, &str); 10] = [
        (
            "X-9,2026-02-01,120,,32.4,28.1,10.6,,,\n",
            ":2:",
            "wheelset_id",
            "unknown wheelset `X-9`",
        ),
        (
            "A-new,2026-02-01,-5,,32.4,28.1,10.6,,,\n",
            ":2:",
            "km_since_reprofiling",
            "expected 0 to",
        ),
        (
            "A-new,2026-02-01,120,,32.4,28.1,1.5,,,\n",
            ":2:",
            "qr_mm",
            "expected 2 to 15 mm",
        ),
        (
            "A-new,2026-02-01,120,,32.4,28.1,10.6,,,\nA-new,2026-01-15,150,,32.3,28.1,10.5,,,\n",
            ":3:",
            "date",
            "2026-01-15 before 2026-02-01 (line 2",
        ),
        (
            "A-new,2026-02-01,120,,32.4,28.1,10.6,,,\nA-new,2026-03-01,,,,,,,reprofile,\n",
            ":3:",
            "diameter_after_mm",
            "empty; expected a number",
        ),
        (
            "A-new,2026-02-01,120,,32.4,28.1,10.6,,,\nA-new,2026-03-01,,,,,,,turned,990\n",
            ":3:",
            "event",
            "expected reprofile, replace",
        ),
        (
            "A-new,2027-02-01,120,,32.4,28.1,10.6,,,\n",
            ":2:",
            "date",
            "after the fleet's start date 2027-01-01",
        ),
        (
            "A-new,2026-02-01,,5000,32.4,28.1,10.6,,,\n",
            ":2:",
            "km_since_reprofiling",
            "no reprofiling row of the wheelset comes before",
        ),
        (
            "A-new,2026-02-01,,,,,,,reprofile,995\nA-new,2026-03-01,,5000,32.4,28.1,10.6,,,\n",
            ":3:",
            "km_since_reprofiling",
            "gives no odometer_km",
        ),
        (
            "A-new,2026-02-01,100,5000,32.4,28.1,10.6,,,\nA-new,2026-03-01,200,4000,32.3,28.1,10.6,,,\n",
            ":3:",
            "odometer_km",
            "less than 5000 km (line 2",
        ),
    ];
    for (rows, line, column, says) in cases {
        let err = MeasurementHistory::read(&history_in(&dir, rows), &fleet)
            .unwrap_err()
            .to_string();
        for part in ["history.csv", line, &format!("field `{column}`"), says] {
            assert!(
                err.contains(part),
                "`{part}` not in: {err}\nfor rows:\n{rows}"
            );
        }
    }
    // A column missing, and a history of reprofilings alone.
    std::fs::write(
        dir.join("history.csv"),
        "wheelset_id,date,sd_mm,sh_mm,qr_mm\n",
    )
    .unwrap();
    let err = MeasurementHistory::read(&dir.join("history.csv"), &fleet)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("expected km_since_reprofiling or odometer_km"),
        "{err}"
    );
    let err = MeasurementHistory::read(
        &history_in(&dir, "A-new,2026-02-01,,,,,,,reprofile,995\n"),
        &fleet,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("no inspections"), "{err}");
}

#[test]
fn the_demos_history_reads_over_several_cycles() {
    let fleet = Fleet::demo().unwrap();
    let h = MeasurementHistory::demo(&fleet).unwrap();
    let mut by: std::collections::BTreeMap<usize, (usize, usize)> = Default::default();
    for i in &h.inspections {
        let e = by.entry(i.wheelset).or_default();
        e.0 += 1;
        e.1 = e.1.max(i.cycle);
    }
    println!(
        "{} inspections of {} wheelsets",
        h.inspections.len(),
        by.len()
    );
    // Part of the fleet, each over two cycles or more (the current one
    // where it has run far enough for an inspection), eight inspections or more.
    assert!(by.len() > fleet.wheelsets.len() / 5 && by.len() < fleet.wheelsets.len() / 2);
    assert!(
        by.values()
            .all(|&(n, last_cycle)| n >= 8 && last_cycle >= 1)
    );
    assert!(h.inspections.iter().all(|i| i.date <= fleet.start_date));
}
