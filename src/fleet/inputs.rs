//! The fleet's inputs: a fleet file (TOML) naming the vehicle types, the
//! routes (with optional friction-management overrides), the start date,
//! the horizon, the limits and the wheelset list; and the wheelset list
//! itself (CSV or Parquet), one row per wheelset with its vehicle type,
//! axle position, route, annual distance, diameter and state since its
//! last reprofiling (km, or a measured profile, or measured Sd/Sh/qR).
//!
//! Everything is validated before anything runs: a bad value is refused
//! with the file, the row (CSV line, or Parquet row) and the column named,
//! and what was expected. Every input file's SHA-256 is kept for the
//! exports' metadata.

use super::limits::Limits;
use super::route::Route;
use crate::error::{Error, Result};
use crate::profile::{Profile, ProfileKind, import};
use crate::vehicle::Vehicle;
use crate::wear::law::WearLaw;
use serde::Deserialize;
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// The built-in demo fleet: its fleet file, its wheelset list and its
/// measured profiles, embedded so that it runs from any folder.
pub mod demo {
    /// The fleet file.
    pub const FLEET: &str = include_str!("../../datasets/fleet/demo.toml");
    /// The wheelset list.
    pub const WHEELSETS: &str = include_str!("../../datasets/fleet/wheelsets.csv");
    /// The measured profiles the wheelset list names, by file name.
    pub const PROFILES: [(&str, &str); 8] = [
        (
            "profiles/wagon-100k-left.csv",
            include_str!("../../datasets/fleet/profiles/wagon-100k-left.csv"),
        ),
        (
            "profiles/wagon-100k-right.csv",
            include_str!("../../datasets/fleet/profiles/wagon-100k-right.csv"),
        ),
        (
            "profiles/wagon-200k-left.csv",
            include_str!("../../datasets/fleet/profiles/wagon-200k-left.csv"),
        ),
        (
            "profiles/wagon-200k-right.csv",
            include_str!("../../datasets/fleet/profiles/wagon-200k-right.csv"),
        ),
        (
            "profiles/lrv-50k-left.csv",
            include_str!("../../datasets/fleet/profiles/lrv-50k-left.csv"),
        ),
        (
            "profiles/lrv-50k-right.csv",
            include_str!("../../datasets/fleet/profiles/lrv-50k-right.csv"),
        ),
        (
            "profiles/y25-6k-left.csv",
            include_str!("../../datasets/fleet/profiles/y25-6k-left.csv"),
        ),
        (
            "profiles/y25-6k-right.csv",
            include_str!("../../datasets/fleet/profiles/y25-6k-right.csv"),
        ),
    ];
}

/// Default horizon of the forecast [years].
pub const DEFAULT_HORIZON_YEARS: f64 = 10.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FleetFile {
    name: String,
    start_date: String,
    #[serde(default)]
    horizon_years: Option<f64>,
    #[serde(default)]
    limits: Option<String>,
    #[serde(default)]
    wear_law: Option<String>,
    wheelsets: String,
    vehicle_types: BTreeMap<String, String>,
    routes: BTreeMap<String, RouteEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RouteEntry {
    route: String,
    #[serde(default)]
    flange_mu: Option<f64>,
    #[serde(default)]
    gauge_face_mu: Option<f64>,
    #[serde(default)]
    top_of_rail_mu: Option<f64>,
    #[serde(default)]
    speed_factor: Option<f64>,
}

/// Friction management and speeds laid over a route's own (a scenario):
/// where set, it replaces the friction of every section (`flange_mu`) or
/// of every curve (`gauge_face_mu`, `top_of_rail_mu`), and multiplies
/// every section's speed (`speed_factor`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RouteScenario {
    /// Wheel flange friction on every section (on-board flange lubrication) [-].
    pub flange_mu: Option<f64>,
    /// High-rail gauge-face friction in every curve (wayside lubricators) [-].
    pub gauge_face_mu: Option<f64>,
    /// Top-of-rail friction in every curve (a friction modifier) [-].
    pub top_of_rail_mu: Option<f64>,
    /// Every section's speed times this [-] (0.1 to 2).
    pub speed_factor: Option<f64>,
}

/// What a scenario file changes in a fleet (`railwear compare`): vehicle
/// types replaced by other vehicles, and routes' friction and speeds.
/// Its keys are the fleet file's; a key the fleet lacks is an error.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Its name (in the comparison's rows).
    pub name: String,
    /// One line on what it stands for.
    #[serde(default)]
    pub description: String,
    /// Vehicle type name → built-in vehicle or vehicle file, replacing the fleet's.
    #[serde(default)]
    vehicle_types: BTreeMap<String, String>,
    /// Route name → what changes on it.
    #[serde(default)]
    routes: BTreeMap<String, RouteOverlay>,
    /// Where it was read from, and its hash.
    #[serde(skip)]
    input: Option<InputFile>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RouteOverlay {
    #[serde(default)]
    flange_mu: Option<f64>,
    #[serde(default)]
    gauge_face_mu: Option<f64>,
    #[serde(default)]
    top_of_rail_mu: Option<f64>,
    #[serde(default)]
    speed_factor: Option<f64>,
}

impl Scenario {
    /// The scenario that changes nothing, named `name`.
    pub fn unchanged(name: &str) -> Self {
        Self {
            name: name.into(),
            ..Self::default()
        }
    }

    /// A scenario file's text (`file` names it in errors).
    pub fn from_toml(text: &str, file: &str) -> Result<Self> {
        let mut s: Scenario =
            toml::from_str(text).map_err(|e| crate::error::toml_error(text, file, &e))?;
        if s.name.trim().is_empty() || s.name.contains(['/', '@']) {
            return Err(input_error(
                file,
                0,
                "name",
                format!("`{}`: expected a name without `/` or `@`", s.name),
            ));
        }
        s.input = Some(InputFile {
            name: file.to_string(),
            sha256: sha256_hex(text.as_bytes()),
        });
        Ok(s)
    }

    /// Reads a scenario file.
    pub fn from_file(path: &Path) -> Result<Self> {
        Self::from_toml(&crate::error::read_text(path)?, &path.display().to_string())
    }

    /// Lays the scenario over a fleet file's contents.
    fn apply(&self, f: &mut FleetFile, file: &str) -> Result<()> {
        let shown = self
            .input
            .as_ref()
            .map_or(self.name.as_str(), |i| i.name.as_str());
        for (name, src) in &self.vehicle_types {
            let slot = f.vehicle_types.get_mut(name).ok_or_else(|| {
                input_error(
                    shown,
                    0,
                    &format!("vehicle_types.{name}"),
                    format!("the fleet `{file}` has no vehicle type `{name}`"),
                )
            })?;
            *slot = src.clone();
        }
        for (name, o) in &self.routes {
            let entry = f.routes.get_mut(name).ok_or_else(|| {
                input_error(
                    shown,
                    0,
                    &format!("routes.{name}"),
                    format!("the fleet `{file}` has no route `{name}`"),
                )
            })?;
            entry.flange_mu = o.flange_mu.or(entry.flange_mu);
            entry.gauge_face_mu = o.gauge_face_mu.or(entry.gauge_face_mu);
            entry.top_of_rail_mu = o.top_of_rail_mu.or(entry.top_of_rail_mu);
            entry.speed_factor = o.speed_factor.or(entry.speed_factor);
        }
        Ok(())
    }
}

impl RouteScenario {
    fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// Checks every value against its range, naming the field of route `name`.
    fn check(&self, file: &str, name: &str) -> Result<()> {
        for (field, v, lo, hi) in [
            ("flange_mu", self.flange_mu, 0.01, 1.0),
            ("gauge_face_mu", self.gauge_face_mu, 0.01, 1.0),
            ("top_of_rail_mu", self.top_of_rail_mu, 0.01, 1.0),
            ("speed_factor", self.speed_factor, 0.1, 2.0),
        ] {
            if let Some(v) = v
                && !(lo..=hi).contains(&v)
            {
                return Err(input_error(
                    file,
                    0,
                    &format!("routes.{name}.{field}"),
                    format!("{v}; expected {lo} to {hi}"),
                ));
            }
        }
        Ok(())
    }
}

/// A vehicle type of the fleet.
#[derive(Debug, Clone)]
pub struct VehicleType {
    /// The fleet's name for it.
    pub name: String,
    /// What the fleet file named: a built-in vehicle or a vehicle file.
    pub source: String,
    /// The vehicle.
    pub vehicle: Vehicle,
}

/// A route of the fleet, with its scenario applied.
#[derive(Debug, Clone)]
pub struct FleetRoute {
    /// The fleet's name for it.
    pub name: String,
    /// What the fleet file named: a built-in route or a route file.
    pub source: String,
    /// The route, the scenario's curve friction applied.
    pub route: Route,
    /// The scenario.
    pub scenario: RouteScenario,
}

/// What is known of a wheelset's wear since its last reprofiling, beyond the distance.
#[derive(Debug, Clone)]
pub enum Measured {
    /// Nothing: the wheelset sits on its group's trajectory at its distance.
    Nothing,
    /// Measured worn profiles: the wheelset gets its own trajectory.
    Profile {
        /// The files (left, right wheel), as the list names them.
        files: [String; 2],
        /// The profiles (left, right wheel), smoothed.
        profiles: Box<[Profile; 2]>,
    },
    /// Measured gauges: the wheelset is placed at the nearest point of its group's trajectory.
    Gauges {
        /// Flange thickness Sd [m].
        sd: f64,
        /// Flange height Sh [m].
        sh: f64,
        /// Flange slope qR [m].
        qr: f64,
    },
}

/// One wheelset of the fleet.
#[derive(Debug, Clone)]
pub struct Wheelset {
    /// Its id (unique in the fleet).
    pub id: String,
    /// The vehicle it runs under.
    pub vehicle_id: String,
    /// Index into [`Fleet::vehicle_types`].
    pub vehicle_type: usize,
    /// Axle position in its vehicle, 1 = leading [-].
    pub axle_position: usize,
    /// Index into [`Fleet::routes`].
    pub route: usize,
    /// Distance run per year [m].
    pub annual_distance: f64,
    /// Wheel diameter now [m].
    pub diameter: f64,
    /// Distance run since the last reprofiling [m].
    pub since_reprofiling: f64,
    /// What was measured.
    pub measured: Measured,
}

/// An input file and its SHA-256 (for the exports' metadata).
#[derive(Debug, Clone, PartialEq)]
pub struct InputFile {
    /// The file, or `<built-in NAME>`.
    pub name: String,
    /// SHA-256 of its bytes, hexadecimal.
    pub sha256: String,
}

/// A fleet, validated and ready to forecast.
#[derive(Debug, Clone)]
pub struct Fleet {
    /// Its name.
    pub name: String,
    /// First day of the forecast.
    pub start_date: chrono::NaiveDate,
    /// Horizon [years].
    pub horizon_years: f64,
    /// Wheel limits.
    pub limits: Limits,
    /// Wear law of every trajectory.
    pub law: WearLaw,
    /// The vehicle types.
    pub vehicle_types: Vec<VehicleType>,
    /// The routes.
    pub routes: Vec<FleetRoute>,
    /// The wheelsets.
    pub wheelsets: Vec<Wheelset>,
    /// Every input file read, with its hash.
    pub inputs: Vec<InputFile>,
}

/// SHA-256 of `bytes`, hexadecimal.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn input_error(file: &str, line: usize, field: &str, message: String) -> Error {
    Error::Input {
        file: file.to_string(),
        line,
        field: field.to_string(),
        message,
    }
}

/// Where the fleet's files come from: the file system (relative to the
/// fleet file's folder) or the embedded demo.
enum Source {
    Files(PathBuf),
    Demo,
    Memory(std::collections::BTreeMap<String, Vec<u8>>),
}

impl Source {
    /// The bytes of `name` and how errors and metadata name it.
    fn read(&self, name: &str) -> Result<(Vec<u8>, String)> {
        match self {
            Source::Files(dir) => {
                let path = dir.join(name);
                let bytes = std::fs::read(&path).map_err(|source| Error::Io {
                    path: path.clone(),
                    source,
                })?;
                Ok((bytes, path.display().to_string()))
            }
            Source::Demo => {
                let text = match name {
                    "wheelsets.csv" => Some(demo::WHEELSETS),
                    _ => demo::PROFILES.iter().find(|p| p.0 == name).map(|p| p.1),
                };
                let text = text.ok_or_else(|| {
                    input_error(
                        "<built-in demo>",
                        0,
                        "file",
                        format!("`{name}` is not part of the built-in demo"),
                    )
                })?;
                Ok((text.as_bytes().to_vec(), format!("<built-in demo>/{name}")))
            }
            Source::Memory(files) => files
                .get(name)
                .map(|b| (b.clone(), name.to_string()))
                .ok_or_else(|| input_error(name, 0, "file", "not among the files given".into())),
        }
    }
}

impl Fleet {
    /// The built-in demo fleet.
    pub fn demo() -> Result<Self> {
        Self::parse(demo::FLEET, "<built-in demo>/demo.toml", Source::Demo, None)
    }

    /// A fleet from its file's text (`file` names it in errors) and the
    /// files it names, given by name (a service that receives uploads, the fuzz targets).
    pub fn from_memory(
        text: &str,
        file: &str,
        files: std::collections::BTreeMap<String, Vec<u8>>,
    ) -> Result<Self> {
        Self::parse(text, file, Source::Memory(files), None)
    }

    /// Every input file and its SHA-256, as the exports' metadata lists them.
    pub fn input_hashes(&self) -> Vec<(String, String)> {
        self.inputs
            .iter()
            .map(|i| (i.name.clone(), i.sha256.clone()))
            .collect()
    }

    /// Reads a fleet file and everything it names (relative to its folder).
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        let dir = path.parent().map_or(PathBuf::from("."), Path::to_path_buf);
        Self::parse(&text, &path.display().to_string(), Source::Files(dir), None)
    }

    /// The fleet of `path` (the built-in demo without one) under `scenario`.
    pub fn with_scenario(path: Option<&Path>, scenario: &Scenario) -> Result<Self> {
        match path {
            None => Self::parse(
                demo::FLEET,
                "<built-in demo>/demo.toml",
                Source::Demo,
                Some(scenario),
            ),
            Some(path) => {
                let text = crate::error::read_text(path)?;
                let dir = path.parent().map_or(PathBuf::from("."), Path::to_path_buf);
                Self::parse(
                    &text,
                    &path.display().to_string(),
                    Source::Files(dir),
                    Some(scenario),
                )
            }
        }
    }

    fn parse(text: &str, file: &str, source: Source, scenario: Option<&Scenario>) -> Result<Self> {
        let mut f: FleetFile =
            toml::from_str(text).map_err(|e| crate::error::toml_error(text, file, &e))?;
        let mut inputs = vec![InputFile {
            name: file.to_string(),
            sha256: sha256_hex(text.as_bytes()),
        }];
        if let Some(s) = scenario {
            s.apply(&mut f, file)?;
            inputs.extend(s.input.clone());
        }
        let start_date =
            chrono::NaiveDate::parse_from_str(&f.start_date, "%Y-%m-%d").map_err(|e| {
                input_error(
                    file,
                    0,
                    "start_date",
                    format!("`{}`: {e}; expected a date YYYY-MM-DD", f.start_date),
                )
            })?;
        let horizon_years = f.horizon_years.unwrap_or(DEFAULT_HORIZON_YEARS);
        if !(horizon_years > 0.0 && horizon_years <= 50.0) {
            return Err(input_error(
                file,
                0,
                "horizon_years",
                format!("{horizon_years}; expected more than 0 and at most 50 years"),
            ));
        }
        let limits = match f.limits.as_deref() {
            None | Some("en15313") => Limits::default(),
            Some(name) => {
                let (bytes, shown) = source.read(name)?;
                let text = String::from_utf8(bytes)
                    .map_err(|_| input_error(&shown, 0, "limits", "not UTF-8 text".into()))?;
                inputs.push(InputFile {
                    name: shown.clone(),
                    sha256: sha256_hex(text.as_bytes()),
                });
                Limits::from_toml(&text, &shown)?
            }
        };
        let law = match f.wear_law.as_deref() {
            None => WearLaw::Brr,
            Some(name) => WearLaw::from_name(name).map_err(|_| {
                input_error(
                    file,
                    0,
                    "wear_law",
                    format!("`{name}`; expected brr, usfd or archard"),
                )
            })?,
        };
        if f.vehicle_types.is_empty() || f.routes.is_empty() {
            return Err(input_error(
                file,
                0,
                "vehicle_types / routes",
                "a fleet needs at least one vehicle type and one route".into(),
            ));
        }
        let mut vehicle_types = Vec::new();
        for (name, src) in &f.vehicle_types {
            let (vehicle, input) = load_vehicle(src, &source)?;
            inputs.push(input);
            vehicle_types.push(VehicleType {
                name: name.clone(),
                source: src.clone(),
                vehicle,
            });
        }
        let mut routes = Vec::new();
        for (name, entry) in &f.routes {
            let scenario = RouteScenario {
                flange_mu: entry.flange_mu,
                gauge_face_mu: entry.gauge_face_mu,
                top_of_rail_mu: entry.top_of_rail_mu,
                speed_factor: entry.speed_factor,
            };
            scenario.check(file, name)?;
            let (route, input) = load_route(&entry.route, &source, &scenario)?;
            inputs.push(input);
            routes.push(FleetRoute {
                name: name.clone(),
                source: entry.route.clone(),
                route,
                scenario,
            });
        }
        let (bytes, shown) = source.read(&f.wheelsets)?;
        inputs.push(InputFile {
            name: shown.clone(),
            sha256: sha256_hex(&bytes),
        });
        let table = if f.wheelsets.to_ascii_lowercase().ends_with(".parquet") {
            RawTable::from_parquet(bytes, &shown)?
        } else {
            RawTable::from_csv(&bytes, &shown)?
        };
        let wheelsets = wheelset_rows(
            &table,
            &vehicle_types,
            &routes,
            &limits,
            &source,
            &mut inputs,
        )?;
        if wheelsets.is_empty() {
            return Err(input_error(
                &shown,
                0,
                "rows",
                "the wheelset list has no rows".into(),
            ));
        }
        Ok(Self {
            name: f.name,
            start_date,
            horizon_years,
            limits,
            law,
            vehicle_types,
            routes,
            wheelsets,
            inputs,
        })
    }
}

fn load_vehicle(src: &str, source: &Source) -> Result<(Vehicle, InputFile)> {
    if let Some((_, text)) = crate::vehicle::BUILT_IN.iter().find(|(n, _)| *n == src) {
        return Ok((
            Vehicle::built_in(src)?,
            InputFile {
                name: format!("<built-in vehicle {src}>"),
                sha256: sha256_hex(text.as_bytes()),
            },
        ));
    }
    let (bytes, shown) = source.read(src)?;
    let text = String::from_utf8(bytes)
        .map_err(|_| input_error(&shown, 0, "vehicle", "not UTF-8 text".into()))?;
    Ok((
        Vehicle::from_toml(&text, &shown)?,
        InputFile {
            name: shown,
            sha256: sha256_hex(text.as_bytes()),
        },
    ))
}

fn load_route(src: &str, source: &Source, scenario: &RouteScenario) -> Result<(Route, InputFile)> {
    let (text, shown) = match super::route::BUILT_IN.iter().find(|(n, _)| *n == src) {
        Some((_, text)) => (text.to_string(), format!("<built-in route {src}>")),
        None => {
            let (bytes, shown) = source.read(src)?;
            let text = String::from_utf8(bytes)
                .map_err(|_| input_error(&shown, 0, "route", "not UTF-8 text".into()))?;
            (text, shown)
        }
    };
    let input = InputFile {
        name: shown.clone(),
        sha256: sha256_hex(text.as_bytes()),
    };
    // Validated as written first, so that errors point at the file's lines.
    let route = Route::from_toml(&text, &shown)?;
    if scenario.is_empty() {
        return Ok((route, input));
    }
    let mut doc: toml::Table =
        toml::from_str(&text).map_err(|e| crate::error::toml_error(&text, &shown, &e))?;
    if let Some(toml::Value::Array(sections)) = doc.get_mut("section") {
        for sec in sections.iter_mut().filter_map(toml::Value::as_table_mut) {
            if let Some(mu) = scenario.flange_mu {
                sec.insert("flange_mu".into(), toml::Value::Float(mu));
            }
            if let Some(k) = scenario.speed_factor
                && let Some(v) = sec
                    .get("speed_kmh")
                    .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
            {
                sec.insert("speed_kmh".into(), toml::Value::Float(v * k));
            }
            if sec.contains_key("radius_m") {
                if let Some(mu) = scenario.gauge_face_mu {
                    sec.insert("gauge_face_mu".into(), toml::Value::Float(mu));
                }
                if let Some(mu) = scenario.top_of_rail_mu {
                    sec.insert("top_of_rail_mu".into(), toml::Value::Float(mu));
                }
            }
        }
    }
    let edited = toml::to_string(&doc).map_err(|e| {
        input_error(
            &shown,
            0,
            "route",
            format!("could not apply the friction scenario: {e}"),
        )
    })?;
    Ok((
        Route::from_toml(
            &edited,
            &format!("{shown} with the fleet's friction scenario"),
        )?,
        input,
    ))
}

/// One cell of the wheelset list.
#[derive(Debug, Clone, PartialEq)]
enum Cell {
    Text(String),
    Number(f64),
    Null,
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
        use parquet::file::reader::{FileReader, SerializedFileReader};
        use parquet::record::Field;
        let bad = |e: parquet::errors::ParquetError| {
            input_error(file, 0, "file", format!("not a readable Parquet file: {e}"))
        };
        let reader = SerializedFileReader::new(bytes::Bytes::from(bytes)).map_err(bad)?;
        let columns: Vec<String> = reader
            .metadata()
            .file_metadata()
            .schema_descr()
            .columns()
            .iter()
            .map(|c| c.name().to_string())
            .collect();
        let mut rows = Vec::new();
        for (i, row) in reader.get_row_iter(None).map_err(bad)?.enumerate() {
            let row = row.map_err(bad)?;
            let mut cells = vec![Cell::Null; columns.len()];
            for (name, field) in row.get_column_iter() {
                let Some(k) = columns.iter().position(|c| c == name) else {
                    continue;
                };
                cells[k] = match field {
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
                    other => {
                        return Err(input_error(
                            file,
                            i + 1,
                            name,
                            format!(
                                "(row {}) a {other:?} value; expected text or a number",
                                i + 1
                            ),
                        ));
                    }
                };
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

fn wheelset_rows(
    t: &RawTable,
    types: &[VehicleType],
    routes: &[FleetRoute],
    limits: &Limits,
    source: &Source,
    inputs: &mut Vec<InputFile>,
) -> Result<Vec<Wheelset>> {
    let c = |name| t.required(name);
    let (c_id, c_vehicle, c_type, c_axle, c_route, c_annual, c_diameter, c_since) = (
        c("wheelset_id")?,
        c("vehicle_id")?,
        c("vehicle_type")?,
        c("axle_position")?,
        c("route")?,
        c("annual_km")?,
        c("diameter_mm")?,
        c("km_since_reprofiling")?,
    );
    let (c_profile, c_right, c_sd, c_sh, c_qr) = (
        t.column("profile_file"),
        t.column("right_profile_file"),
        t.column("sd_mm"),
        t.column("sh_mm"),
        t.column("qr_mm"),
    );
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut profiles: HashMap<String, Profile> = HashMap::new();
    let mut out = Vec::with_capacity(t.rows.len());
    for row in &t.rows {
        let id = t.text(row, c_id)?.to_string();
        if let Some(first) = seen.insert(id.clone(), row.0) {
            return Err(t.error(
                row.0,
                "wheelset_id",
                format!(
                    "`{id}` again (first at {} {first}); expected unique ids",
                    t.row_word
                ),
            ));
        }
        let vehicle_id = t.text(row, c_vehicle)?.to_string();
        let type_name = t.text(row, c_type)?;
        let vehicle_type = t.lookup(
            row,
            "vehicle_type",
            "vehicle type",
            type_name,
            types.iter().map(|v| v.name.as_str()),
        )?;
        let vehicle = &types[vehicle_type].vehicle;
        let n = vehicle.wheelsets.len();
        let axle = t.ranged(row, c_axle, 1.0, n as f64, "")?;
        if axle.fract() != 0.0 {
            return Err(t.error(
                row.0,
                "axle_position",
                format!("{axle}; expected a whole number 1 to {n}"),
            ));
        }
        let route_name = t.text(row, c_route)?;
        let route = t.lookup(
            row,
            "route",
            "route",
            route_name,
            routes.iter().map(|r| r.name.as_str()),
        )?;
        let annual_km = t.ranged(row, c_annual, 1.0, 1e6, "km")?;
        let nominal = 2e3 * vehicle.wheel_radius;
        let scrap = nominal - limits.diameter_allowance * 1e3;
        let diameter_mm = t.ranged(
            row,
            c_diameter,
            scrap,
            nominal + DIAMETER_OVER_NOMINAL_MM,
            "mm (the vehicle type's scrap to new diameter)",
        )?;
        let since_km = t.ranged(row, c_since, 0.0, 1e7, "km")?;
        let optional_text = |k: Option<usize>| -> Result<Option<String>> {
            match k {
                Some(k) if row.1[k] != Cell::Null => Ok(Some(t.text(row, k)?.to_string())),
                _ => Ok(None),
            }
        };
        let (profile_file, right_file) = (optional_text(c_profile)?, optional_text(c_right)?);
        if right_file.is_some() && profile_file.is_none() {
            return Err(t.error(
                row.0,
                "right_profile_file",
                "given without profile_file; expected profile_file (the left wheel, or both) too"
                    .into(),
            ));
        }
        let gauges = [c_sd, c_sh, c_qr]
            .map(|k| k.map(|k| t.number(row, k)).transpose().map(Option::flatten));
        let measured = if let Some(left) = profile_file {
            let right = right_file.unwrap_or_else(|| left.clone());
            let mut read = |file: &str, column: &str| -> Result<Profile> {
                if let Some(p) = profiles.get(file) {
                    return Ok(p.clone());
                }
                let (bytes, shown) = source.read(file).map_err(|e| {
                    t.error(row.0, column, format!("`{file}` could not be read: {e}"))
                })?;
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
                inputs.push(InputFile {
                    name: shown,
                    sha256: sha256_hex(text.as_bytes()),
                });
                profiles.insert(file.to_string(), p.clone());
                Ok(p)
            };
            let pair = [
                read(&left, "profile_file")?,
                read(&right, "right_profile_file")?,
            ];
            Measured::Profile {
                files: [left, right],
                profiles: Box::new(pair),
            }
        } else {
            let [sd, sh, qr] = gauges;
            match (sd?, sh?, qr?) {
                (None, None, None) => Measured::Nothing,
                (Some(sd), Some(sh), Some(qr)) => {
                    for (name, v, (lo, hi)) in [
                        ("sd_mm", sd, SD_RANGE_MM),
                        ("sh_mm", sh, SH_RANGE_MM),
                        ("qr_mm", qr, QR_RANGE_MM),
                    ] {
                        if !(v >= lo && v <= hi) {
                            return Err(t.error(
                                row.0,
                                name,
                                format!("{v}; expected {lo} to {hi} mm"),
                            ));
                        }
                    }
                    Measured::Gauges {
                        sd: sd * 1e-3,
                        sh: sh * 1e-3,
                        qr: qr * 1e-3,
                    }
                }
                _ => {
                    return Err(t.error(
                        row.0,
                        "sd_mm / sh_mm / qr_mm",
                        "only some of the three; expected all of Sd, Sh and qR, or none".into(),
                    ));
                }
            }
        };
        out.push(Wheelset {
            id,
            vehicle_id,
            vehicle_type,
            axle_position: axle as usize,
            route,
            annual_distance: annual_km * 1e3,
            diameter: diameter_mm * 1e-3,
            since_reprofiling: since_km * 1e3,
            measured,
        });
    }
    Ok(out)
}
