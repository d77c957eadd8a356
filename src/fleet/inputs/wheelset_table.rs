//! The wheelset list (CSV with a header, or Parquet), one row per
//! wheelset: its vehicle type, axle position, route, annual distance,
//! diameter and state since its last reprofiling (km, or a measured
//! profile, or measured Sd/Sh/qR). Every cell is checked; a bad one is
//! refused with the file, the row (CSV line, or Parquet row) and the
//! column named, and what was expected.

use super::table::{Cell, RawTable};
use super::{
    FleetRoute, InputFile, Measured, Source, VehicleType, WearFactor, Wheelset, input_error,
    sha256_hex,
};
use crate::error::Result;
use crate::fleet::limits::Limits;
use crate::profile::{Profile, ProfileKind, import};
use std::collections::HashMap;

/// Range of the measured flange thickness Sd accepted [mm].
pub(super) const SD_RANGE_MM: (f64, f64) = (15.0, 40.0);
/// Range of the measured flange height Sh accepted [mm].
pub(super) const SH_RANGE_MM: (f64, f64) = (20.0, 45.0);
/// Range of the measured flange slope qR accepted [mm].
pub(super) const QR_RANGE_MM: (f64, f64) = (2.0, 15.0);
/// Smoothing of measured profiles [m]: the 1 mm the profile commands use
/// (see [`Profile::smoothed`]: gauge noise off the curvatures, Sd moved ~0.01 mm).
pub const MEASURED_SMOOTHING: f64 = 1e-3;
/// A new wheel may measure a little above its nominal diameter [mm].
const DIAMETER_OVER_NOMINAL_MM: f64 = 5.0;
/// What a measured diameter's range is, in an error.
pub(super) const DIAMETER_RANGE: &str = "mm (the vehicle type's scrap to new diameter)";

/// The diameters a wheel of `vehicle` may measure under `limits`: from
/// its scrap diameter to a little over its nominal one [mm].
pub(super) fn diameter_range_mm(vehicle: &crate::vehicle::Vehicle, limits: &Limits) -> (f64, f64) {
    let nominal = 2e3 * vehicle.wheel_radius;
    (
        nominal - limits.diameter_allowance * 1e3,
        nominal + DIAMETER_OVER_NOMINAL_MM,
    )
}

/// The wheelset list `name` (CSV, or Parquet by its extension) from
/// `source`, every row checked against the fleet's vehicle types, routes
/// and limits; its measured profiles read and smoothed. Every file read
/// joins `inputs`.
pub(super) fn read(
    name: &str,
    types: &[VehicleType],
    routes: &[FleetRoute],
    limits: &Limits,
    source: &Source,
    inputs: &mut Vec<InputFile>,
) -> Result<Vec<Wheelset>> {
    let (bytes, shown) = source.read(name)?;
    inputs.push(InputFile {
        name: shown.clone(),
        sha256: sha256_hex(&bytes),
    });
    let table = RawTable::read(bytes, name, &shown)?;
    let wheelsets = wheelset_rows(&table, types, routes, limits, source, inputs)?;
    if wheelsets.is_empty() {
        return Err(input_error(
            &shown,
            0,
            "rows",
            "the wheelset list has no rows".into(),
        ));
    }
    Ok(wheelsets)
}

/// Where the list's columns are: the required ones, then the optional.
struct Columns {
    id: usize,
    vehicle: usize,
    vehicle_type: usize,
    axle: usize,
    route: usize,
    annual: usize,
    diameter: usize,
    since: usize,
    profile: Option<usize>,
    right_profile: Option<usize>,
    gauges: [Option<usize>; 3],
}

impl Columns {
    fn of(t: &RawTable) -> Result<Self> {
        Ok(Self {
            id: t.required("wheelset_id")?,
            vehicle: t.required("vehicle_id")?,
            vehicle_type: t.required("vehicle_type")?,
            axle: t.required("axle_position")?,
            route: t.required("route")?,
            annual: t.required("annual_km")?,
            diameter: t.required("diameter_mm")?,
            since: t.required("km_since_reprofiling")?,
            profile: t.column("profile_file"),
            right_profile: t.column("right_profile_file"),
            gauges: [t.column("sd_mm"), t.column("sh_mm"), t.column("qr_mm")],
        })
    }
}

/// What one list shares between its rows: the ids seen (their rows) and
/// the measured profiles read (by file).
struct ListState<'s> {
    source: &'s Source,
    inputs: &'s mut Vec<InputFile>,
    seen: HashMap<String, usize>,
    profiles: HashMap<String, Profile>,
}

fn wheelset_rows(
    t: &RawTable,
    types: &[VehicleType],
    routes: &[FleetRoute],
    limits: &Limits,
    source: &Source,
    inputs: &mut Vec<InputFile>,
) -> Result<Vec<Wheelset>> {
    let c = Columns::of(t)?;
    let mut state = ListState {
        source,
        inputs,
        seen: HashMap::new(),
        profiles: HashMap::new(),
    };
    t.rows
        .iter()
        .map(|row| wheelset_row(t, row, &c, types, routes, limits, &mut state))
        .collect()
}

/// One row of the list as a wheelset, each cell checked.
fn wheelset_row(
    t: &RawTable,
    row: &(usize, Vec<Cell>),
    c: &Columns,
    types: &[VehicleType],
    routes: &[FleetRoute],
    limits: &Limits,
    state: &mut ListState,
) -> Result<Wheelset> {
    let id = t.text(row, c.id)?.to_string();
    if let Some(first) = state.seen.insert(id.clone(), row.0) {
        return Err(t.error(
            row.0,
            "wheelset_id",
            format!(
                "`{id}` again (first at {} {first}); expected unique ids",
                t.row_word
            ),
        ));
    }
    let vehicle_id = t.text(row, c.vehicle)?.to_string();
    let type_name = t.text(row, c.vehicle_type)?;
    let vehicle_type = t.lookup(
        row,
        "vehicle_type",
        "vehicle type",
        type_name,
        types.iter().map(|v| v.name.as_str()),
    )?;
    let vehicle = &types[vehicle_type].vehicle;
    let n = vehicle.wheelsets.len();
    let axle = t.ranged(row, c.axle, 1.0, n as f64, "")?;
    if axle.fract() != 0.0 {
        return Err(t.error(
            row.0,
            "axle_position",
            format!("{axle}; expected a whole number 1 to {n}"),
        ));
    }
    let route_name = t.text(row, c.route)?;
    let route = t.lookup(
        row,
        "route",
        "route",
        route_name,
        routes.iter().map(|r| r.name.as_str()),
    )?;
    let annual_km = t.ranged(row, c.annual, 1.0, 1e6, "km")?;
    let (scrap, new) = diameter_range_mm(vehicle, limits);
    let diameter_mm = t.ranged(row, c.diameter, scrap, new, DIAMETER_RANGE)?;
    let since_km = t.ranged(row, c.since, 0.0, 1e7, "km")?;
    let measured = measured(t, row, c, state)?;
    Ok(Wheelset {
        id,
        vehicle_id,
        vehicle_type,
        axle_position: axle as usize,
        route,
        annual_distance: annual_km * 1e3,
        diameter: diameter_mm * 1e-3,
        since_reprofiling: since_km * 1e3,
        measured,
        wear_factor: WearFactor::default(),
    })
}

/// What a row measured: its worn profiles (the left wheel's file, or both
/// wheels', read once per file), or all three gauges, or nothing.
fn measured(
    t: &RawTable,
    row: &(usize, Vec<Cell>),
    c: &Columns,
    state: &mut ListState,
) -> Result<Measured> {
    let optional_text = |k: Option<usize>| -> Result<Option<String>> {
        match k {
            Some(k) if row.1[k] != Cell::Null => Ok(Some(t.text(row, k)?.to_string())),
            _ => Ok(None),
        }
    };
    let (profile_file, right_file) = (optional_text(c.profile)?, optional_text(c.right_profile)?);
    if right_file.is_some() && profile_file.is_none() {
        return Err(t.error(
            row.0,
            "right_profile_file",
            "given without profile_file; expected profile_file (the left wheel, or both) too"
                .into(),
        ));
    }
    let gauges = c
        .gauges
        .map(|k| k.map(|k| t.number(row, k)).transpose().map(Option::flatten));
    if let Some(left) = profile_file {
        let right = right_file.unwrap_or_else(|| left.clone());
        let pair = [
            measured_profile(t, row, &left, "profile_file", state)?,
            measured_profile(t, row, &right, "right_profile_file", state)?,
        ];
        return Ok(Measured::Profile {
            files: [left, right],
            profiles: Box::new(pair),
        });
    }
    let [sd, sh, qr] = gauges;
    match (sd?, sh?, qr?) {
        (None, None, None) => Ok(Measured::Nothing),
        (Some(sd), Some(sh), Some(qr)) => {
            for (name, v, (lo, hi)) in [
                ("sd_mm", sd, SD_RANGE_MM),
                ("sh_mm", sh, SH_RANGE_MM),
                ("qr_mm", qr, QR_RANGE_MM),
            ] {
                if !(v >= lo && v <= hi) {
                    return Err(t.error(row.0, name, format!("{v}; expected {lo} to {hi} mm")));
                }
            }
            Ok(Measured::Gauges {
                sd: sd * 1e-3,
                sh: sh * 1e-3,
                qr: qr * 1e-3,
            })
        }
        _ => Err(t.error(
            row.0,
            "sd_mm / sh_mm / qr_mm",
            "only some of the three; expected all of Sd, Sh and qR, or none".into(),
        )),
    }
}

/// The measured profile `file` a row names in `column`, read and smoothed
/// (once per file).
fn measured_profile(
    t: &RawTable,
    row: &(usize, Vec<Cell>),
    file: &str,
    column: &str,
    state: &mut ListState,
) -> Result<Profile> {
    if let Some(p) = state.profiles.get(file) {
        return Ok(p.clone());
    }
    let (p, input) = load_profile(state.source, file).map_err(|e| t.error(row.0, column, e))?;
    state.inputs.push(input);
    state.profiles.insert(file.to_string(), p.clone());
    Ok(p)
}

/// The measured wheel profile `file` of `source` (a profile CSV, y_mm,z_mm),
/// smoothed as the profile commands smooth it, and the file read; what
/// went wrong, in words.
pub(super) fn load_profile(
    source: &Source,
    file: &str,
) -> std::result::Result<(Profile, InputFile), String> {
    let (bytes, shown) = source
        .read(file)
        .map_err(|e| format!("`{file}` could not be read: {e}"))?;
    let text = String::from_utf8(bytes)
        .map_err(|_| format!("`{file}` is not UTF-8 text; expected a profile CSV (y_mm,z_mm)"))?;
    let p = import::parse_csv(&text, &shown, ProfileKind::Wheel)
        .and_then(|p| p.smoothed(MEASURED_SMOOTHING))
        .map_err(|e| format!("`{file}`: {e}"))?;
    let input = InputFile {
        name: shown,
        sha256: sha256_hex(text.as_bytes()),
    };
    Ok((p, input))
}
