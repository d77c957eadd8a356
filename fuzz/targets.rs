//! What each fuzz target feeds the engine, shared by the targets in
//! `fuzz_targets/` and by `tests/fuzz_regressions.rs`, which runs every
//! saved input of `fuzz/regressions/TARGET/` through the same function in
//! `cargo test`. A reader may refuse its input (an error naming the file
//! and field) but never panic, and what it accepts holds finite numbers.

use railwear::fleet::inputs::{Fleet, MeasurementHistory};
use railwear::fleet::limits::Limits;
use railwear::fleet::route::Route;
use railwear::profile::ProfileKind;
use railwear::profile::import::parse_csv;
use railwear::track::layout::Layout;
use railwear::vehicle::Vehicle;
use std::collections::BTreeMap;

/// What a target does with one input.
pub type Target = fn(&[u8]);

/// The targets by name, as `cargo fuzz run NAME` knows them.
pub const TARGETS: [(&str, Target); 7] = [
    ("profile_csv", profile_csv),
    ("vehicle_toml", vehicle_toml),
    ("route_toml", route_toml),
    ("fleet_toml", fleet_toml),
    ("wheelset_list", wheelset_list),
    ("measurement_history", measurement_history),
    ("calibration_file", calibration_file),
];

fn text(data: &[u8]) -> String {
    String::from_utf8_lossy(data).into_owned()
}

/// An error's words: never empty.
fn said(e: railwear::Error) {
    assert!(!e.to_string().is_empty(), "an error without words: {e:?}");
}

/// A profile file (wheel and rail).
pub fn profile_csv(data: &[u8]) {
    let t = text(data);
    for kind in [ProfileKind::Wheel, ProfileKind::Rail] {
        match parse_csv(&t, "fuzz.csv", kind) {
            Ok(p) => assert!(
                p.points()
                    .iter()
                    .all(|(y, z)| y.is_finite() && z.is_finite()),
                "a profile with a non-finite point"
            ),
            Err(e) => said(e),
        }
    }
}

/// A vehicle file.
pub fn vehicle_toml(data: &[u8]) {
    if let Err(e) = Vehicle::from_toml(&text(data), "fuzz.toml") {
        said(e);
    }
}

/// A route file; the same text as a limits file and a track layout.
pub fn route_toml(data: &[u8]) {
    let t = text(data);
    if let Err(e) = Route::from_toml(&t, "fuzz.toml") {
        said(e);
    }
    if let Err(e) = Limits::from_toml(&t, "fuzz.toml") {
        said(e);
    }
    if let Err(e) = Layout::from_toml(&t, "fuzz.toml") {
        said(e);
    }
}

/// A small valid wheelset list, for the fleet files.
pub const WHEELSETS: &str = "wheelset_id,vehicle_id,vehicle_type,axle_position,route,annual_km,diameter_mm,km_since_reprofiling\nW-1,V-1,wagon,1,main,60000,920,1000\nW-2,V-1,wagon,2,main,60000,918,1000\n";

/// A fleet file (its wheelset list [`WHEELSETS`]).
pub fn fleet_toml(data: &[u8]) {
    let files = BTreeMap::from([
        ("wheelsets.csv".to_string(), WHEELSETS.as_bytes().to_vec()),
        ("wheelsets.parquet".to_string(), Vec::new()),
    ]);
    if let Err(e) = Fleet::from_memory(&text(data), "fleet.toml", files) {
        said(e);
    }
}

/// The fleet file of the wheelset-list target.
pub const FLEET: &str = "name = \"fuzz\"\nstart_date = \"2027-01-01\"\nhorizon_years = 2\nwheelsets = \"LIST\"\n[vehicle_types]\nwagon = \"two-axle-wagon\"\n[routes.main]\nroute = \"mainline\"\n";

/// A wheelset list, read as CSV and as Parquet.
pub fn wheelset_list(data: &[u8]) {
    for name in ["wheelsets.csv", "wheelsets.parquet"] {
        let files = BTreeMap::from([(name.to_string(), data.to_vec())]);
        match Fleet::from_memory(&FLEET.replace("LIST", name), "fleet.toml", files) {
            Ok(f) => assert!(
                f.wheelsets
                    .iter()
                    .all(|w| w.diameter.is_finite() && w.annual_distance.is_finite()),
                "a wheelset with a non-finite number"
            ),
            Err(e) => said(e),
        }
    }
}

/// The wheelset list of the measurement-history target's fleet.
pub const MEASURED: &str = "wheelset_id,vehicle_id,vehicle_type,axle_position,route,annual_km,diameter_mm,km_since_reprofiling\nW-1,V-1,wagon,1,main,60000,990,1000\nW-2,V-1,wagon,2,main,60000,985,1000\n";

/// A measurement history of the fleet [`FLEET`] with [`MEASURED`], read
/// as CSV and as Parquet.
pub fn measurement_history(data: &[u8]) {
    let list = BTreeMap::from([("wheelsets.csv".to_string(), MEASURED.as_bytes().to_vec())]);
    let fleet = Fleet::from_memory(&FLEET.replace("LIST", "wheelsets.csv"), "fleet.toml", list)
        .expect("the fuzz fleet");
    for name in ["history.csv", "history.parquet"] {
        match MeasurementHistory::from_memory(name, data.to_vec(), BTreeMap::new(), &fleet) {
            Ok(h) => assert!(
                h.inspections
                    .iter()
                    .all(|i| [i.since_reprofiling, i.sd, i.sh, i.qr]
                        .iter()
                        .chain(&i.diameter)
                        .all(|v| v.is_finite())),
                "an inspection with a non-finite number"
            ),
            Err(e) => said(e),
        }
    }
}

/// A calibration file applied to the fleet [`FLEET`] with [`MEASURED`]
/// (its group `wagon/main/axle1`): refused, or every wheelset's factor
/// finite, above 0, inside its P10–P90.
pub fn calibration_file(data: &[u8]) {
    let list = BTreeMap::from([("wheelsets.csv".to_string(), MEASURED.as_bytes().to_vec())]);
    let mut fleet = Fleet::from_memory(&FLEET.replace("LIST", "wheelsets.csv"), "fleet.toml", list)
        .expect("the fuzz fleet");
    match fleet.apply_calibration(&text(data), "calibration.toml") {
        Ok(()) => assert!(
            fleet.wheelsets.iter().all(|w| {
                let f = w.wear_factor;
                f.k.is_finite() && f.k > 0.0 && f.p10 <= f.k && f.k <= f.p90 && f.shared.is_finite()
            }),
            "a wheelset with a factor out of its interval"
        ),
        Err(e) => said(e),
    }
}
