//! The fleet forecast: trajectories shared and run in lockstep (the same
//! result as alone, bit for bit on the CPU), the projection's physics
//! order (sharper curves earlier, lubrication later, cuts lowering the
//! diameter to a replacement, a wheelset part-way along its trajectory due
//! that much earlier), the group's first reprofiling against `railwear
//! wear`, the exports read back by the parquet crate and by pyarrow, and
//! bad fleet inputs refused with row and column named.
//!
//! The test fleet runs the two-axle wagon on short two-section routes with
//! limits close to the new wheel (a limits file), so that every trajectory
//! reaches its limit in a few wear steps of the default 0.1 mm.

use railwear::backend::CpuBackend;
use railwear::export::{Format, ROWS_PER_GROUP, RunMetadata, Values, table_path, write_table};
use railwear::fleet::forecast::{EventKind, FleetForecast, ForecastParameters, Start, forecast};
use railwear::fleet::inputs::Fleet;
use railwear::fleet::wear_loop::{LoopParameters, WearLoop, advance};
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

mod fleet_data;
use fleet_data::write_fleet;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir()
        .join(format!("railwear-fleet-{}", std::process::id()))
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

struct Run {
    dir: PathBuf,
    fleet: Fleet,
    forecast: FleetForecast,
}

/// The test fleet's forecast on the CPU, run once for the tests that read it.
fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = scratch("fleet");
        let fleet = Fleet::from_file(&write_fleet(&dir)).unwrap();
        let forecast =
            forecast(&fleet, &ForecastParameters::default(), &CpuBackend, |_| {}).unwrap();
        Run {
            dir,
            fleet,
            forecast,
        }
    })
}

fn trajectory<'a>(
    f: &'a FleetForecast,
    id: &str,
) -> &'a railwear::fleet::forecast::TrajectoryOutcome {
    f.trajectories
        .iter()
        .find(|t| t.id == id)
        .unwrap_or_else(|| panic!("no trajectory {id}"))
}

fn wheelset<'a>(r: &'a Run, id: &str) -> &'a railwear::fleet::forecast::WheelsetForecast {
    r.forecast
        .wheelsets
        .iter()
        .find(|w| r.fleet.wheelsets[w.wheelset].id == id)
        .unwrap()
}

/// Wheelsets of one type, axle pair and route share one trajectory (the
/// wagon's axles 1 and 2 are one pair): three routes, three trajectories.
/// The sharper curve reaches its limit earlier, flange lubrication (μ 0.1
/// on the flange) later, by more than a tenth.
#[test]
fn shared_trajectories_and_physics_order() {
    let f = &run().forecast;
    assert_eq!(f.trajectories.len(), 3);
    assert!(f.trajectories.iter().all(|t| t.start == Start::Design));
    let km = |id: &str| {
        trajectory(f, id)
            .forecast
            .as_ref()
            .expect("reaches its limit")
            .distance
    };
    let (r300, r150, lubricated) = (
        km("wagon/r300/axle1"),
        km("wagon/r150/axle1"),
        km("wagon/r150-lubricated/axle1"),
    );
    assert!(r150 < 0.9 * r300, "R150 {r150} m vs R300 {r300} m");
    assert!(
        lubricated > 1.1 * r150,
        "lubricated {lubricated} m vs dry {r150} m"
    );
}

/// A wheelset 250 km along its trajectory is due 250 km (to 1 %)
/// sooner than a new one on it; a wheelset with measured Sd/Sh/qR sits at
/// the trajectory's point nearest its gauges, which lie between the new
/// wheel and the limit.
#[test]
fn position_on_the_trajectory() {
    let r = run();
    for tag in ["A", "B", "C"] {
        let new = wheelset(r, &format!("{tag}-new"))
            .next
            .as_ref()
            .unwrap()
            .distance_from_start;
        let half = wheelset(r, &format!("{tag}-half"))
            .next
            .as_ref()
            .unwrap()
            .distance_from_start;
        assert!(
            ((new - half) - 250e3).abs() < 0.01 * 250e3,
            "{tag}: new due in {new} m, 250 km along in {half} m"
        );
    }
    let g = wheelset(r, "B-gauged");
    let t = &r.forecast.trajectories[g.trajectory];
    let limit = t.forecast.as_ref().unwrap().distance;
    assert!(
        g.position > 0.0 && g.position < limit,
        "{} of {limit} m",
        g.position
    );
    // The point it sits at measures close to its gauges (the nearer wheel, within 0.3 mm).
    let k = t
        .steps
        .partition_point(|s| s.distance <= g.position)
        .min(t.steps.len() - 1);
    let near = t.steps[k]
        .wheels
        .iter()
        .map(|w| (w.sd - 0.0323).abs().max((w.qr - 0.0106).abs()))
        .fold(f64::INFINITY, f64::min);
    assert!(near < 0.3e-3, "{near} m off the gauges");
}

/// Repeated reprofilings lower the diameter by twice each cut until the
/// next cut would go below the scrap diameter (1000 − 20 mm): then a
/// replacement, after which the wheel is new again; dates advance.
#[test]
fn reprofilings_until_replacement() {
    let r = run();
    let w = wheelset(r, "B-new");
    assert!(w.events.len() >= 3, "{} events", w.events.len());
    let replace = w
        .events
        .iter()
        .position(|e| e.kind == EventKind::Replace)
        .expect("a replacement within the horizon");
    for e in &w.events[..replace] {
        assert_eq!(e.kind, EventKind::Reprofile);
        assert!((e.diameter_before - e.diameter_after - 2.0 * e.cut).abs() < 1e-9);
        assert!(e.diameter_after >= 0.980 - 1e-9);
    }
    let x = &w.events[replace];
    assert!(x.diameter_before - 2.0 * x.cut < 0.980 && (x.diameter_after - 1.0).abs() < 1e-9);
    assert!(
        w.events
            .windows(2)
            .all(|p| p[1].date >= p[0].date && p[1].diameter_before <= p[0].diameter_after + 1e-9)
    );
    assert_eq!(w.scrap_date, Some(x.date));
}

/// The same trajectory alone (`WearLoop::run`) and inside a lockstep
/// batch with two others of other routes: every step record identical,
/// bit for bit (CPU).
#[test]
fn lockstep_equals_alone() {
    let dir = scratch("lockstep");
    let fleet = Fleet::from_file(&write_fleet(&dir)).unwrap();
    let track = railwear::fleet::forecast::standard_track().unwrap();
    let v = &fleet.vehicle_types[0].vehicle;
    let params = |route: usize| LoopParameters {
        limits: fleet.limits.clone(),
        flange_mu: fleet.routes[route].scenario.flange_mu,
        axle_position: Some(1),
        ..LoopParameters::default()
    };
    let loops: Vec<WearLoop> = (0..3)
        .map(|r| WearLoop::new(v, &fleet.routes[r].route, track.clone(), params(r)).unwrap())
        .collect();
    let alone = loops[1].run(&CpuBackend, |_, _| Ok(())).unwrap();
    let mut ts: Vec<_> = loops.iter().map(|l| l.trajectory().unwrap()).collect();
    while ts.iter().any(|t| !t.done) {
        let mut items: Vec<_> = loops.iter().zip(ts.iter_mut()).collect();
        advance(&mut items, &CpuBackend).unwrap();
    }
    assert!(alone.steps.len() > 2);
    assert_eq!(alone.steps, ts[1].steps);
}

/// The forecast's trajectory of a group reaches its first limit where
/// `railwear wear` on the same vehicle, route and limits does (0.1 %).
#[test]
fn group_equals_railwear_wear() {
    let r = run();
    let out = Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args([
            "wear",
            "--route",
            r.dir.join("r300.toml").to_str().unwrap(),
            "--limits",
            r.dir.join("limits.toml").to_str().unwrap(),
            "--backend",
            "cpu",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("reprofiling due at"))
        .expect(&text);
    let km: f64 = line["reprofiling due at ".len()..]
        .split(" km")
        .next()
        .unwrap()
        .replace(' ', "")
        .parse()
        .unwrap();
    let ours = trajectory(&r.forecast, "wagon/r300/axle1")
        .forecast
        .as_ref()
        .unwrap()
        .distance
        / 1e3;
    assert!(
        (ours / km - 1.0).abs() < 1e-3,
        "forecast {ours} km, railwear wear {km} km"
    );
}

/// Exports streamed as Parquet, read back with the parquet crate: each
/// file's columns are the documented schema's, in order, with its types,
/// in a row group per `ROWS_PER_GROUP` rows, and every value equals the
/// in-memory table's; the metadata names the
/// version, backend, command and input hashes. CSV has the same columns.
#[test]
fn parquet_reads_back() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let r = run();
    let dir = scratch("exports");
    let meta = RunMetadata::new(
        "cpu (test)",
        "railwear forecast --test",
        &[("fleet.toml".into(), "abc".into())],
    );
    let tables = railwear::export::forecast::tables(&r.fleet, &r.forecast).unwrap();
    // Streamed as `railwear forecast` writes them.
    for format in [Format::Parquet, Format::Csv] {
        railwear::export::forecast::stream(&r.fleet, &r.forecast, false, format, &meta, |s| {
            Ok(table_path(&dir, s, format))
        })
        .unwrap();
    }
    let mut groups_seen = 0;
    for table in &tables {
        assert!(!table.is_empty(), "{} is empty", table.schema.name);
        let file = std::fs::File::open(dir.join(format!("{}.parquet", table.schema.name))).unwrap();
        let reader = SerializedFileReader::new(file).unwrap();
        // A row group per ROWS_PER_GROUP rows: what a streamed table holds in memory.
        let groups = reader.metadata().num_row_groups();
        assert_eq!(
            groups,
            table.len().div_ceil(ROWS_PER_GROUP),
            "{}",
            table.schema.name
        );
        groups_seen = groups_seen.max(groups);
        let md = reader.metadata().file_metadata();
        let kv = md.key_value_metadata().unwrap();
        for key in [
            "railwear.version",
            "railwear.backend",
            "railwear.command",
            "railwear.inputs",
        ] {
            assert!(kv.iter().any(|k| k.key == key), "{key} missing");
        }
        let names: Vec<String> = md
            .schema_descr()
            .columns()
            .iter()
            .map(|c| c.name().to_string())
            .collect();
        let expected: Vec<&str> = table.schema.columns.iter().map(|c| c.name).collect();
        assert_eq!(names, expected);
        let csv = std::fs::read_to_string(dir.join(format!("{}.csv", table.schema.name))).unwrap();
        assert_eq!(csv.lines().next().unwrap(), expected.join(","));
        assert_eq!(csv.lines().count(), table.len() + 1);
        let mut n = 0;
        for (i, row) in reader.get_row_iter(None).unwrap().enumerate() {
            let row = row.unwrap();
            for (k, (_, field)) in row.get_column_iter().enumerate() {
                let ok = match (&table.columns[k], field) {
                    (c, Field::Null) => c.is_null(i),
                    (Values::Text(v), Field::Str(s)) => v[i].as_deref() == Some(s.as_str()),
                    (Values::Int(v), Field::Long(x)) => v[i] == Some(*x),
                    (Values::Float(v), Field::Double(x)) => v[i] == Some(*x),
                    (Values::Date(v), Field::Date(d)) => {
                        v[i] == railwear::export::parquet::date_from_days(*d)
                    }
                    (_, f) => panic!("{}: column {k} holds {f:?}", table.schema.name),
                };
                assert!(
                    ok,
                    "{} row {i} column {}",
                    table.schema.name, table.schema.columns[k].name
                );
            }
            n += 1;
        }
        assert_eq!(n, table.len());
    }
    assert!(
        groups_seen > 1,
        "no table is long enough to span row groups"
    );
}

/// pyarrow reads every Parquet file: the row counts, the column names,
/// the date column as a date, and a value. Skips with a reason where
/// Python or pyarrow is missing, except in CI (`CI` set), where it fails.
#[test]
fn pyarrow_reads_the_exports() {
    let r = run();
    let dir = scratch("pyarrow");
    let meta = RunMetadata::new("cpu (test)", "test", &[]);
    let tables = railwear::export::forecast::tables(&r.fleet, &r.forecast).unwrap();
    for t in &tables {
        write_table(t, &dir, Format::Parquet, &meta).unwrap();
    }
    let have = Command::new("python3")
        .args(["-c", "import pyarrow"])
        .output();
    if !have.as_ref().is_ok_and(|o| o.status.success()) {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have python3 with pyarrow (.ci/run installs it)"
        );
        println!("skipped: python3 with pyarrow is not installed (pip install pyarrow)");
        return;
    }
    let wheelsets = &tables[0];
    let first_id = match wheelsets.column("wheelset_id").unwrap() {
        Values::Text(v) => v[0].clone().unwrap(),
        _ => unreachable!(),
    };
    let counts: Vec<String> = tables
        .iter()
        .map(|t| format!("'{}': {}", t.schema.name, t.len()))
        .collect();
    let script = format!(
        r#"
import sys, datetime, pyarrow.parquet as pq, pyarrow as pa
d = sys.argv[1]
counts = {{{counts}}}
for name, n in counts.items():
    t = pq.read_table(f"{{d}}/{{name}}.parquet")
    assert t.num_rows == n, (name, t.num_rows, n)
w = pq.read_table(f"{{d}}/wheelsets.parquet")
assert w.schema.field("next_reprofiling_date").type == pa.date32(), w.schema
assert w.column("wheelset_id")[0].as_py() == "{first_id}"
md = pq.read_metadata(f"{{d}}/plan.parquet").metadata
assert b"railwear.version" in md, md
p = pq.read_table(f"{{d}}/plan.parquet")
assert isinstance(p.column("date")[0].as_py(), datetime.date)
print("pyarrow ok")
"#,
        counts = counts.join(", ")
    );
    let out = Command::new("python3")
        .args(["-c", &script, dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "pyarrow: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The built-in demo fleet: at least 1 000 wheelsets of at least four
/// vehicle types on at least three routes, a few measured profiles and gauges.
#[test]
fn demo_fleet_loads() {
    use railwear::fleet::inputs::Measured;
    let f = Fleet::demo().unwrap();
    assert!(f.wheelsets.len() >= 1000, "{}", f.wheelsets.len());
    assert!(f.vehicle_types.len() >= 4 && f.routes.len() >= 3);
    let profiles = f
        .wheelsets
        .iter()
        .filter(|w| matches!(w.measured, Measured::Profile { .. }))
        .count();
    let gauges = f
        .wheelsets
        .iter()
        .filter(|w| matches!(w.measured, Measured::Gauges { .. }))
        .count();
    assert!(
        profiles >= 3 && gauges >= 5,
        "{profiles} profiles, {gauges} gauged"
    );
}

/// A Parquet wheelset list reads as the same wheelsets as the CSV it was written from.
#[test]
fn parquet_wheelset_list() {
    use railwear::export::{ColumnSpec, ColumnType, Table, TableSchema, Value};
    static LIST: TableSchema = TableSchema {
        name: "wheelsets",
        doc: "wheelset",
        columns: &[
            ColumnSpec {
                name: "wheelset_id",
                kind: ColumnType::Text,
                nullable: false,
                doc: "",
            },
            ColumnSpec {
                name: "vehicle_id",
                kind: ColumnType::Text,
                nullable: false,
                doc: "",
            },
            ColumnSpec {
                name: "vehicle_type",
                kind: ColumnType::Text,
                nullable: false,
                doc: "",
            },
            ColumnSpec {
                name: "axle_position",
                kind: ColumnType::Int,
                nullable: false,
                doc: "",
            },
            ColumnSpec {
                name: "route",
                kind: ColumnType::Text,
                nullable: false,
                doc: "",
            },
            ColumnSpec {
                name: "annual_km",
                kind: ColumnType::Float,
                nullable: false,
                doc: "",
            },
            ColumnSpec {
                name: "diameter_mm",
                kind: ColumnType::Float,
                nullable: false,
                doc: "",
            },
            ColumnSpec {
                name: "km_since_reprofiling",
                kind: ColumnType::Float,
                nullable: false,
                doc: "",
            },
            ColumnSpec {
                name: "sd_mm",
                kind: ColumnType::Float,
                nullable: true,
                doc: "",
            },
            ColumnSpec {
                name: "sh_mm",
                kind: ColumnType::Float,
                nullable: true,
                doc: "",
            },
            ColumnSpec {
                name: "qr_mm",
                kind: ColumnType::Float,
                nullable: true,
                doc: "",
            },
        ],
    };
    let dir = scratch("parquet-list");
    let fleet_file = write_fleet(&dir);
    let csv = Fleet::from_file(&fleet_file).unwrap();
    let mut t = Table::new(&LIST);
    for w in &csv.wheelsets {
        let gauges: [Value; 3] = match w.measured {
            railwear::fleet::inputs::Measured::Gauges { sd, sh, qr } => {
                [sd, sh, qr].map(|g| Value::Float(g * 1e3))
            }
            _ => [Value::Null, Value::Null, Value::Null],
        };
        let mut row: Vec<Value> = vec![
            w.id.as_str().into(),
            w.vehicle_id.as_str().into(),
            csv.vehicle_types[w.vehicle_type].name.as_str().into(),
            w.axle_position.into(),
            csv.routes[w.route].name.as_str().into(),
            (w.annual_distance / 1e3).into(),
            (w.diameter * 1e3).into(),
            (w.since_reprofiling / 1e3).into(),
        ];
        row.extend(gauges);
        t.push(row);
    }
    write_table(&t, &dir, Format::Parquet, &RunMetadata::new("", "", &[])).unwrap();
    let text = std::fs::read_to_string(&fleet_file)
        .unwrap()
        .replace("wheelsets.csv", "wheelsets.parquet");
    let pq_file = dir.join("fleet-parquet.toml");
    std::fs::write(&pq_file, text).unwrap();
    let pq = Fleet::from_file(&pq_file).unwrap();
    assert_eq!(pq.wheelsets.len(), csv.wheelsets.len());
    for (a, b) in pq.wheelsets.iter().zip(&csv.wheelsets) {
        assert_eq!(
            (&a.id, a.axle_position, a.route, a.vehicle_type),
            (&b.id, b.axle_position, b.route, b.vehicle_type)
        );
        assert!(
            (a.annual_distance - b.annual_distance).abs() < 1e-6
                && (a.diameter - b.diameter).abs() < 1e-9
        );
        assert!((a.since_reprofiling - b.since_reprofiling).abs() < 1e-6);
    }
}

/// Bad fleet inputs: one clear error each (file, row and column named),
/// a non-zero exit, no panic, and no output folder left behind.
#[test]
fn bad_inputs_are_refused() {
    let dir = scratch("bad");
    let fleet = write_fleet(&dir);
    let good = std::fs::read_to_string(dir.join("wheelsets.csv")).unwrap();
    let row2 = |edit: &dyn Fn(&str) -> String| {
        let mut lines: Vec<String> = good.lines().map(str::to_string).collect();
        lines[2] = edit(&lines[2]);
        lines.join("\n") + "\n"
    };
    let with_profile: String = good
        .lines()
        .enumerate()
        .map(|(i, l)| match i {
            0 => format!("{l},profile_file"),
            2 => format!("{l},nowhere.csv"),
            _ => format!("{l},"),
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n";
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "unknown route",
            row2(&|l| l.replace("r300", "atlantis")),
            vec!["line 3", "route", "atlantis", "r150"],
        ),
        (
            "unknown vehicle type",
            row2(&|l| l.replace("wagon", "tram")),
            vec!["line 3", "vehicle_type", "tram"],
        ),
        (
            "missing column",
            good.replace("annual_km,", "").replace(",40000,", ","),
            vec!["annual_km", "missing column"],
        ),
        (
            "negative km",
            row2(&|l| l.replace(",1000,250,", ",1000,-250,")),
            vec!["line 3", "km_since_reprofiling", "-250", "expected"],
        ),
        (
            "duplicate id",
            row2(&|l| l.replace("A-half", "A-new")),
            vec!["line 3", "wheelset_id", "A-new", "line 2"],
        ),
        (
            "unreadable profile",
            with_profile,
            vec!["line 3", "profile_file", "nowhere.csv"],
        ),
        (
            "garbage bytes",
            String::from_utf8_lossy(&[0xff, 0xfe, 0x00, 0x12, 0x9c, 0x80]).into_owned(),
            vec!["wheelsets.csv"],
        ),
    ];
    for (what, text, needles) in cases {
        let bytes = if what == "garbage bytes" {
            vec![0xff, 0xfe, 0x00, 0x12, 0x9c, 0x80]
        } else {
            text.into_bytes()
        };
        std::fs::write(dir.join("wheelsets.csv"), bytes).unwrap();
        let out_dir = dir.join(format!("out-{}", what.replace(' ', "-")));
        let out = Command::new(env!("CARGO_BIN_EXE_railwear"))
            .args([
                "forecast",
                "--fleet",
                fleet.to_str().unwrap(),
                "--output-dir",
                out_dir.to_str().unwrap(),
                "--backend",
                "cpu",
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{what}: should fail");
        assert!(!err.contains("panicked"), "{what}: panicked: {err}");
        assert_eq!(
            err.lines().filter(|l| l.starts_with("error")).count(),
            1,
            "{what}: {err}"
        );
        for n in needles {
            assert!(err.contains(n), "{what}: `{n}` not in: {err}");
        }
        assert!(
            !out_dir.exists(),
            "{what}: {} was created",
            out_dir.display()
        );
    }
    // A garbage Parquet list names the file too.
    std::fs::write(dir.join("wheelsets.parquet"), b"PAR1 not really").unwrap();
    let pq_fleet = dir.join("fleet-pq.toml");
    std::fs::write(
        &pq_fleet,
        std::fs::read_to_string(&fleet)
            .unwrap()
            .replace("wheelsets.csv", "wheelsets.parquet"),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_railwear"))
        .args([
            "forecast",
            "--fleet",
            pq_fleet.to_str().unwrap(),
            "--output-dir",
            dir.join("out-pq").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success()
            && err.contains("wheelsets.parquet")
            && err.contains("Parquet")
            && !err.contains("panicked"),
        "{err}"
    );
    assert!(!dir.join("out-pq").exists());
}

/// `docs/guide/schema.md` is what `railwear schema` prints (`railwear
/// schema > docs/guide/schema.md` writes it), and names every column of
/// every table.
#[test]
fn schema_page_is_railwear_schema() {
    let page =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/guide/schema.md"))
            .unwrap();
    assert!(
        page == railwear::export::schema_page(),
        "docs/guide/schema.md is out of date: run `railwear schema > docs/guide/schema.md`"
    );
    use railwear::export::forecast::{ALL, RAIL_SHARES};
    for schema in ALL.iter().copied().chain([&RAIL_SHARES]) {
        for c in schema.columns {
            assert!(page.contains(&format!("| `{}` |", c.name)), "{}", c.name);
        }
    }
}

/// The README's "own fleet in ten lines" is a fleet the engine takes: its
/// fleet file (ten lines) and wheelset list load, every row checked.
#[test]
fn readme_example_fleet_loads() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let block = |lang: &str| {
        let tour = &readme[readme.find("Your own fleet").expect("the example")..];
        let start = tour.find(&format!("```{lang}\n")).expect("its block") + lang.len() + 4;
        tour[start..start + tour[start..].find("```").unwrap()].to_string()
    };
    let (fleet_file, list) = (block("toml"), block("csv"));
    assert!(fleet_file.lines().count() <= 10, "{fleet_file}");
    let files = [("wheelsets.csv".to_string(), list.into_bytes())].into();
    let fleet = Fleet::from_memory(&fleet_file, "my-fleet.toml", files).unwrap();
    assert_eq!((fleet.wheelsets.len(), fleet.routes.len()), (3, 2));
}

/// The forecast with the critical-speed criterion (`critical_speed_factor`
/// in the limits file): a light-rail car on the built-in `metro` route
/// (line speed 50 km/h) is due when its worn treads' linear critical speed
/// falls below 1.2 × 50 km/h, before any gauge limit; the plan names that
/// criterion, and the exports carry its code and each step's critical speed.
#[test]
fn critical_speed_criterion_in_the_plan() {
    let dir = scratch("critical");
    std::fs::write(dir.join("limits.toml"), "critical_speed_factor = 1.2\n").unwrap();
    std::fs::write(
        dir.join("wheelsets.csv"),
        "wheelset_id,vehicle_id,vehicle_type,axle_position,route,annual_km,diameter_mm,km_since_reprofiling,sd_mm,sh_mm,qr_mm\n\
         L1,LRV1,lrv,1,metro,60000,860,0,,,\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("fleet.toml"),
        r#"name = "critical-speed test"
start_date = "2027-01-01"
horizon_years = 1
limits = "limits.toml"
wheelsets = "wheelsets.csv"
[vehicle_types]
lrv = "light-rail-motor-car"
[routes.metro]
route = "metro"
"#,
    )
    .unwrap();
    let fleet = Fleet::from_file(&dir.join("fleet.toml")).unwrap();
    assert_eq!(fleet.limits.critical_speed_factor, Some(1.2));
    let f = forecast(&fleet, &ForecastParameters::default(), &CpuBackend, |_| {}).unwrap();
    let first = f.wheelsets[0]
        .events
        .first()
        .expect("an event in the horizon");
    assert_eq!(
        first.limit,
        railwear::fleet::limits::Limit::CriticalSpeed,
        "{}",
        first.criterion
    );
    assert!(
        first.criterion.contains("critical speed"),
        "{}",
        first.criterion
    );
    let tables = railwear::export::forecast::tables(&fleet, &f).unwrap();
    let plan = tables.iter().find(|t| t.schema.name == "plan").unwrap();
    let codes = plan.columns.iter().find_map(|c| match c {
        Values::Text(v) if v.iter().flatten().any(|s| s == "critical_speed") => Some(()),
        _ => None,
    });
    assert!(codes.is_some(), "no critical_speed code in the plan");
    let evolution = tables
        .iter()
        .find(|t| t.schema.name == "evolution")
        .unwrap();
    let Some(Values::Float(v)) = evolution.column("critical_speed_kmh") else {
        panic!("no critical_speed_kmh column")
    };
    assert!(v.iter().flatten().all(|&x| x > 0.0 && x < 540.0) && v.iter().flatten().count() > 5);
}

/// SHA-256 of the test fleet's five export tables as CSV, on the CPU: the
/// committed value of this version. A change of the physics or of the
/// exports changes it (update it with the value the failure prints, and
/// say why in the commit).
const FORECAST_SHA256: &str = "101ea4496596bc4392dcbc73f92ad223ea746a1d171e819227c560a1f69f3fa9";

/// Determinism as a contract: the test fleet's forecast on the CPU gives
/// byte-identical exports on 1, 2 and 8 threads, and their hash is the
/// committed one.
#[test]
fn forecast_is_bit_identical_on_1_2_and_8_threads() {
    use sha2::{Digest, Sha256};
    let dir = scratch("determinism");
    let fleet = Fleet::from_file(&write_fleet(&dir)).unwrap();
    let hash = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let f = pool
            .install(|| forecast(&fleet, &ForecastParameters::default(), &CpuBackend, |_| {}))
            .unwrap();
        let mut h = Sha256::new();
        for t in railwear::export::forecast::tables(&fleet, &f).unwrap() {
            h.update(t.schema.name.as_bytes());
            h.update(railwear::export::csv::to_bytes(&t).unwrap());
        }
        h.finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect::<String>()
    };
    let one = hash(1);
    assert_eq!(hash(2), one, "2 threads differ from 1");
    assert_eq!(hash(8), one, "8 threads differ from 1");
    assert_eq!(one, FORECAST_SHA256, "the forecast's exports changed");
}
