//! Inputs that cannot crash the engine, as properties: random profile
//! files read back to their points or refused by line; random wheelset
//! lists accepted with finite numbers or refused by row and column; and,
//! for every scalar number of every shipped vehicle, route and track file,
//! an absurd value (NaN, ±∞, ±10³⁰) refused with the field named, never
//! accepted and never a panic.

use proptest::prelude::*;
use railwear::fleet::inputs::Fleet;
use railwear::fleet::route::Route;
use railwear::profile::ProfileKind;
use railwear::profile::import::parse_csv;
use railwear::track::layout::Layout;
use railwear::vehicle::Vehicle;
use std::collections::BTreeMap;
use std::path::Path;

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// A valid profile written with any separator, with or without a
    /// header and comments, reads back to its points (mm → m) to 1e-12.
    #[test]
    fn profile_files_read_back(
        steps in prop::collection::vec(0.05f64..3.0, 8..120),
        heights in prop::collection::vec(-30.0f64..30.0, 120),
        sep in prop::sample::select(vec![",", ";", "\t", " "]),
        header in any::<bool>(),
        comment in any::<bool>(),
    ) {
        let mut y = -60.0;
        let mut points = Vec::new();
        for (i, s) in steps.iter().enumerate() {
            y += s;
            points.push((y, heights[i]));
        }
        prop_assume!(points.last().unwrap().0 - points[0].0 >= 12.0);
        let mut text = String::new();
        if comment { text += "# a measured profile\n"; }
        if header { text += &format!("y_mm{sep}z_mm\n"); }
        for (y, z) in &points { text += &format!("{y}{sep}{z}\n"); }
        let p = parse_csv(&text, "p.csv", ProfileKind::Wheel).unwrap();
        prop_assert_eq!(p.points().len(), points.len());
        for ((a, b), (y, z)) in p.points().iter().zip(&points) {
            prop_assert!((a - y * 1e-3).abs() <= 1e-12 && (b - z * 1e-3).abs() <= 1e-12);
        }
    }

    /// Any text as a profile file: a profile of finite points, or an
    /// error naming the file; never a panic.
    #[test]
    fn profile_files_never_panic(lines in prop::collection::vec("[-0-9eE.,;naif \t]{0,24}", 0..40)) {
        let text = lines.join("\n");
        match parse_csv(&text, "p.csv", ProfileKind::Rail) {
            Ok(p) => prop_assert!(p.points().iter().all(|(y, z)| y.is_finite() && z.is_finite())),
            Err(e) => prop_assert!(e.to_string().contains("p.csv"), "{}", e),
        }
    }

    /// A wheelset list with any cell of its numeric columns replaced:
    /// accepted with finite numbers in range, or refused naming the column.
    #[test]
    fn wheelset_lists(
        row in 0usize..3,
        column in prop::sample::select(vec!["axle_position", "annual_km", "diameter_mm", "km_since_reprofiling"]),
        value in prop::sample::select(vec!["NaN", "inf", "-inf", "-1", "0", "1e30", "x", "", "2.5", "-0"]),
    ) {
        let header = "wheelset_id,vehicle_id,vehicle_type,axle_position,route,annual_km,diameter_mm,km_since_reprofiling";
        let cols: Vec<&str> = header.split(',').collect();
        let k = cols.iter().position(|c| *c == column).unwrap();
        let mut rows: Vec<Vec<String>> = (0..3)
            .map(|i| format!("W-{i},V-{},wagon,{},main,60000,920,1000", i / 2, i % 2 + 1).split(',').map(String::from).collect())
            .collect();
        rows[row][k] = value.to_string();
        let text = std::iter::once(header.to_string())
            .chain(rows.iter().map(|r| r.join(",")))
            .collect::<Vec<_>>()
            .join("\n");
        let fleet = "name = \"p\"\nstart_date = \"2027-01-01\"\nhorizon_years = 2\nwheelsets = \"w.csv\"\n[vehicle_types]\nwagon = \"two-axle-wagon\"\n[routes.main]\nroute = \"mainline\"\n";
        let files = BTreeMap::from([("w.csv".to_string(), text.into_bytes())]);
        match Fleet::from_memory(fleet, "fleet.toml", files) {
            Ok(f) => {
                for w in &f.wheelsets {
                    prop_assert!(w.diameter > 0.0 && w.diameter.is_finite());
                    prop_assert!(w.annual_distance > 0.0 && w.annual_distance.is_finite());
                    prop_assert!(w.since_reprofiling >= 0.0 && w.since_reprofiling.is_finite());
                }
            }
            Err(e) => prop_assert!(e.to_string().contains(column), "{} for {column} = {value:?}", e),
        }
    }
}

/// The scalar numbers of a TOML file: (line index, key).
fn numeric_lines(text: &str) -> Vec<(usize, String)> {
    text.lines()
        .enumerate()
        .filter_map(|(i, l)| {
            let l = l.split('#').next()?.trim();
            let (k, v) = l.split_once('=')?;
            let (k, v) = (k.trim(), v.trim());
            (k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') && v.parse::<f64>().is_ok())
                .then(|| (i, k.to_string()))
        })
        .collect()
}

/// Every scalar number of every file under `dir`, set to each absurd
/// value in turn: `parse` must refuse it, naming the key. Returns the cases.
fn absurd_values_refused(dir: &str, parse: fn(&str) -> railwear::Result<()>) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("datasets")
        .join(dir);
    let mut cases = 0;
    let mut accepted = Vec::new();
    let mut unnamed = Vec::new();
    for entry in std::fs::read_dir(&root).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for (i, key) in numeric_lines(&text) {
            for bad in ["nan", "inf", "-inf", "-1e30", "1e30"] {
                let changed: String = text
                    .lines()
                    .enumerate()
                    .map(|(j, l)| {
                        if j == i {
                            format!("{key} = {bad}")
                        } else {
                            l.to_string()
                        }
                    })
                    .collect::<Vec<_>>()
                    .join("\n");
                cases += 1;
                let file = path.file_name().unwrap().to_string_lossy();
                match parse(&changed) {
                    Ok(()) => accepted.push(format!("{file}: {key} = {bad}")),
                    Err(e) if !e.to_string().contains(&key) => {
                        unnamed.push(format!("{file}: {key} = {bad}: {e}"))
                    }
                    Err(_) => {}
                }
            }
        }
    }
    assert!(accepted.is_empty(), "accepted:\n{}", accepted.join("\n"));
    assert!(
        unnamed.is_empty(),
        "refused without naming the field:\n{}",
        unnamed.join("\n")
    );
    cases
}

#[test]
fn vehicle_fields_have_ranges() {
    let n = absurd_values_refused("vehicles", |t| Vehicle::from_toml(t, "v.toml").map(|_| ()));
    println!("{n} vehicle cases");
}

#[test]
fn route_fields_have_ranges() {
    let n = absurd_values_refused("routes", |t| Route::from_toml(t, "r.toml").map(|_| ()));
    println!("{n} route cases");
}

#[test]
fn track_fields_have_ranges() {
    let n = absurd_values_refused("tracks", |t| Layout::from_toml(t, "t.toml").map(|_| ()));
    println!("{n} track cases");
}
