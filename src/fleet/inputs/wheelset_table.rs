//! The wheelset list (CSV with a header, or Parquet), one row per
//! wheelset: its vehicle type, axle position, route, annual distance,
//! diameter and state since its last reprofiling (km, or a measured
//! profile, or measured Sd/Sh/qR). Every cell is checked; a bad one is
//! refused with the file, the row (CSV line, or Parquet row) and the
//! column named, and what was expected.

use super::{
    FleetRoute, InputFile, Measured, Source, VehicleType, Wheelset, input_error, sha256_hex,
};
use crate::error::{Error, Result};
use crate::fleet::limits::Limits;
use crate::parquet_rows::{Field, ParquetFile};
use crate::profile::{Profile, ProfileKind, import};
use std::collections::HashMap;

/// One cell of the wheelset list.
#[derive(Debug, Clone, PartialEq)]
enum Cell {
    Text(String),
    Number(f64),
    Null,
}

impl Cell {
    /// A Parquet field as a cell: text, a number or empty; `None` for
    /// another kind (a list, a date …).
    fn of(field: &Field) -> Option<Self> {
        Some(match field {
            Field::Null => Cell::Null,
            Field::Str(s) => Cell::Text(s.clone()),
            Field::Bool(b) => Cell::Text(b.to_string()),
            Field::Byte(v) => Cell::Number(*v as f64),
            Field::Short(v) => Cell::Number(*v as f64),
            Field::Int(v) => Cell::Number(*v as f64),
            Field::Long(v) => Cell::Number(*v as f64),
            Field::UByte(v) => Cell::Number(*v as f64),
            Field::UShort(v) => Cell::Number(*v as f64),
            Field::UInt(v) => Cell::Number(*v as f64),
            Field::ULong(v) => Cell::Number(*v as f64),
            Field::Float(v) => Cell::Number(*v as f64),
            Field::Double(v) => Cell::Number(*v),
            _ => return None,
        })
    }
}

/// The wheelset list as rows of cells, from CSV or Parquet.
struct RawTable {
    file: String,
    /// What a row number is in this file ("line" for CSV, "row" for Parquet).
    row_word: &'static str,
    columns: Vec<String>,
    /// (row number, cells in column order)
    rows: Vec<(usize, Vec<Cell>)>,
}

impl RawTable {
    fn from_csv(bytes: &[u8], file: &str) -> Result<Self> {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            input_error(
                file,
                0,
                "file",
                format!("not UTF-8 text ({e}); expected a CSV wheelset list or a .parquet file"),
            )
        })?;
        let t = crate::csv::Table::parse(text, file)?;
        let columns = t.columns().to_vec();
        let mut rows = Vec::new();
        for (line, fields) in t.rows() {
            if fields.len() != columns.len() {
                return Err(input_error(
                    file,
                    *line,
                    "row",
                    format!(
                        "{} fields; expected {}, one per column of the header",
                        fields.len(),
                        columns.len()
                    ),
                ));
            }
            rows.push((
                *line,
                fields
                    .iter()
                    .map(|f| {
                        if f.is_empty() {
                            Cell::Null
                        } else {
                            Cell::Text(f.to_string())
                        }
                    })
                    .collect(),
            ));
        }
        Ok(Self {
            file: file.to_string(),
            row_word: "line",
            columns,
            rows,
        })
    }

    fn from_parquet(bytes: Vec<u8>, file: &str) -> Result<Self> {
        let bad = |e: parquet::errors::ParquetError| {
            input_error(file, 0, "file", format!("not a readable Parquet file: {e}"))
        };
        let reader = ParquetFile::open(bytes).map_err(bad)?;
        let columns = reader.columns();
        let mut rows = Vec::new();
        for (i, row) in reader.rows().map_err(bad)?.enumerate() {
            let row = row.map_err(bad)?;
            let mut cells = vec![Cell::Null; columns.len()];
            for (name, field) in row.get_column_iter() {
                let Some(k) = columns.iter().position(|c| c == name) else {
                    continue;
                };
                cells[k] = Cell::of(field).ok_or_else(|| {
                    input_error(
                        file,
                        i + 1,
                        name,
                        format!(
                            "(row {}) a {field:?} value; expected text or a number",
                            i + 1
                        ),
                    )
                })?;
            }
            rows.push((i + 1, cells));
        }
        Ok(Self {
            file: file.to_string(),
            row_word: "row",
            columns,
            rows,
        })
    }

    fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    fn required(&self, name: &str) -> Result<usize> {
        self.column(name).ok_or_else(|| {
            input_error(
                &self.file,
                0,
                name,
                format!("missing column; the list has [{}]", self.columns.join(", ")),
            )
        })
    }

    fn error(&self, row: usize, column: &str, message: String) -> Error {
        input_error(
            &self.file,
            row,
            column,
            format!("({} {row}) {message}", self.row_word),
        )
    }

    fn text<'c>(&self, row: &'c (usize, Vec<Cell>), k: usize) -> Result<&'c str> {
        match &row.1[k] {
            Cell::Text(s) if !s.trim().is_empty() => Ok(s.trim()),
            Cell::Number(_) => {
                Err(self.error(row.0, &self.columns[k], "a number; expected text".into()))
            }
            _ => Err(self.error(row.0, &self.columns[k], "empty; expected a value".into())),
        }
    }

    fn number(&self, row: &(usize, Vec<Cell>), k: usize) -> Result<Option<f64>> {
        let name = &self.columns[k];
        let v = match &row.1[k] {
            Cell::Null => return Ok(None),
            Cell::Number(v) => *v,
            Cell::Text(s) => s
                .trim()
                .parse::<f64>()
                .map_err(|_| self.error(row.0, name, format!("`{s}` is not a number")))?,
        };
        if v.is_finite() {
            Ok(Some(v))
        } else {
            Err(self.error(row.0, name, format!("{v} is not a finite number")))
        }
    }

    /// The index of `name` among `names` (the fleet file's `what`s), or an
    /// error in `column` listing them.
    fn lookup<'n>(
        &self,
        row: &(usize, Vec<Cell>),
        column: &str,
        what: &str,
        name: &str,
        names: impl Iterator<Item = &'n str> + Clone,
    ) -> Result<usize> {
        names.clone().position(|n| n == name).ok_or_else(|| {
            self.error(
                row.0,
                column,
                format!(
                    "unknown {what} `{name}`; the fleet file has [{}]",
                    names.collect::<Vec<_>>().join(", ")
                ),
            )
        })
    }

    /// A required number in `[lo, hi]` (`unit` names the expected unit).
    fn ranged(
        &self,
        row: &(usize, Vec<Cell>),
        k: usize,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> Result<f64> {
        let name = &self.columns[k];
        let v = self
            .number(row, k)?
            .ok_or_else(|| self.error(row.0, name, "empty; expected a number".into()))?;
        if v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(self.error(row.0, name, format!("{v}; expected {lo} to {hi} {unit}")))
        }
    }
}

/// Range of the measured flange thickness Sd accepted [mm].
const SD_RANGE_MM: (f64, f64) = (15.0, 40.0);
/// Range of the measured flange height Sh accepted [mm].
const SH_RANGE_MM: (f64, f64) = (20.0, 45.0);
/// Range of the measured flange slope qR accepted [mm].
const QR_RANGE_MM: (f64, f64) = (2.0, 15.0);
/// Smoothing of measured profiles [m]: the 1 mm the profile commands use
/// (see [`Profile::smoothed`]: gauge noise off the curvatures, Sd moved ~0.01 mm).
pub const MEASURED_SMOOTHING: f64 = 1e-3;
/// A new wheel may measure a little above its nominal diameter [mm].
const DIAMETER_OVER_NOMINAL_MM: f64 = 5.0;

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
    let table = if name.to_ascii_lowercase().ends_with(".parquet") {
        RawTable::from_parquet(bytes, &shown)?
    } else {
        RawTable::from_csv(&bytes, &shown)?
    };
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
    let nominal = 2e3 * vehicle.wheel_radius;
    let scrap = nominal - limits.diameter_allowance * 1e3;
    let diameter_mm = t.ranged(
        row,
        c.diameter,
        scrap,
        nominal + DIAMETER_OVER_NOMINAL_MM,
        "mm (the vehicle type's scrap to new diameter)",
    )?;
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
    let (bytes, shown) = state
        .source
        .read(file)
        .map_err(|e| t.error(row.0, column, format!("`{file}` could not be read: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|_| {
        t.error(
            row.0,
            column,
            format!("`{file}` is not UTF-8 text; expected a profile CSV (y_mm,z_mm)"),
        )
    })?;
    let p = import::parse_csv(&text, &shown, ProfileKind::Wheel)
        .and_then(|p| p.smoothed(MEASURED_SMOOTHING))
        .map_err(|e| t.error(row.0, column, format!("`{file}`: {e}")))?;
    state.inputs.push(InputFile {
        name: shown,
        sha256: sha256_hex(text.as_bytes()),
    });
    state.profiles.insert(file.to_string(), p.clone());
    Ok(p)
}
