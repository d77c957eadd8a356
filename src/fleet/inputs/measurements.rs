//! A fleet's measurement history (CSV with a header, or Parquet): the
//! wheel gauges of its wheelsets as measured at inspections, with the
//! distance each wheelset had run since its last reprofiling, over one or
//! more reprofiling cycles — what a calibration fits the wear loop to.
//!
//! Columns: `wheelset_id` and `date` (YYYY-MM-DD) on every row; the
//! distance as `km_since_reprofiling`, or as `odometer_km` with the
//! reprofilings as rows of their own; `sd_mm`, `sh_mm`, `qr_mm`; optional
//! `diameter_mm`, `profile_file` (the measured profile of the left wheel,
//! or both) and `right_profile_file`; and, for reprofiling rows, `event`
//! (`reprofile`, or `replace` for a new wheelset) and `diameter_after_mm`.
//!
//! A row with an empty `event` is an inspection: all three gauges, and its
//! distance since reprofiling — its `km_since_reprofiling`, else its
//! `odometer_km` less the odometer of the wheelset's last reprofiling row
//! (which must then give its `odometer_km`). A reprofiling row starts a
//! new cycle; so does a `km_since_reprofiling` lower than the inspection's
//! before it in the same cycle (a reprofiling the history does not list,
//! its diameter unknown). A wheelset's rows are in the order of their
//! dates, and none lies after the fleet's start date. Every cell is
//! checked; a bad one is refused with the file, the row (CSV line, or
//! Parquet row) and the column named, and what was expected.

use super::table::{Cell, RawTable};
use super::wheelset_table::{
    DIAMETER_RANGE, QR_RANGE_MM, SD_RANGE_MM, SH_RANGE_MM, diameter_range_mm, load_profile,
};
use super::{Fleet, InputFile, Source, input_error, sha256_hex};
use crate::error::Result;
use crate::profile::Profile;
use chrono::NaiveDate;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Largest distance accepted since a reprofiling, or on an odometer [km].
const MAX_KM: f64 = 1e8;

/// One inspection: a wheelset's gauges at a distance since its reprofiling.
#[derive(Debug, Clone)]
pub struct Inspection {
    /// Index into [`Fleet::wheelsets`].
    pub wheelset: usize,
    /// The file's row (CSV line, or Parquet row) it came from.
    pub row: usize,
    /// The day it was measured.
    pub date: NaiveDate,
    /// The wheelset's reprofiling cycle in the history, 0 for the first [-].
    pub cycle: usize,
    /// Distance run since the cycle's reprofiling [m].
    pub since_reprofiling: f64,
    /// Flange thickness Sd [m].
    pub sd: f64,
    /// Flange height Sh [m].
    pub sh: f64,
    /// Flange slope qR [m].
    pub qr: f64,
    /// Wheel diameter measured [m], where given.
    pub diameter: Option<f64>,
    /// The measured worn profiles (left, right), smoothed, where given.
    pub profiles: Option<Box<[Profile; 2]>>,
}

/// A reprofiling (or replacement) the history lists.
#[derive(Debug, Clone, PartialEq)]
pub struct Reprofiling {
    /// Index into [`Fleet::wheelsets`].
    pub wheelset: usize,
    /// The file's row it came from.
    pub row: usize,
    /// The day.
    pub date: NaiveDate,
    /// A new wheelset rather than a reprofiled one.
    pub replaced: bool,
    /// Wheel diameter after it [m].
    pub diameter_after: f64,
    /// The wheelset's odometer then [m], where given.
    pub odometer: Option<f64>,
    /// The cycle it starts [-].
    pub cycle: usize,
}

/// A fleet's measurement history, checked against the fleet.
#[derive(Debug, Clone)]
pub struct MeasurementHistory {
    /// The file, as errors name it.
    pub file: String,
    /// Every inspection, in the file's order.
    pub inspections: Vec<Inspection>,
    /// Every reprofiling row, in the file's order.
    pub reprofilings: Vec<Reprofiling>,
    /// The history and the profiles it names, with their hashes.
    pub inputs: Vec<InputFile>,
}

/// Where the history's columns are.
struct Columns {
    id: usize,
    date: usize,
    since: Option<usize>,
    odometer: Option<usize>,
    gauges: [usize; 3],
    diameter: Option<usize>,
    profile: Option<usize>,
    right_profile: Option<usize>,
    event: Option<usize>,
    diameter_after: Option<usize>,
}

impl Columns {
    fn of(t: &RawTable) -> Result<Self> {
        let (since, odometer) = (t.column("km_since_reprofiling"), t.column("odometer_km"));
        if since.is_none() && odometer.is_none() {
            return Err(input_error(
                &t.file,
                0,
                "km_since_reprofiling",
                format!(
                    "missing column; expected km_since_reprofiling or odometer_km, the history has [{}]",
                    t.columns.join(", ")
                ),
            ));
        }
        Ok(Self {
            id: t.required("wheelset_id")?,
            date: t.required("date")?,
            since,
            odometer,
            gauges: [
                t.required("sd_mm")?,
                t.required("sh_mm")?,
                t.required("qr_mm")?,
            ],
            diameter: t.column("diameter_mm"),
            profile: t.column("profile_file"),
            right_profile: t.column("right_profile_file"),
            event: t.column("event"),
            diameter_after: t.column("diameter_after_mm"),
        })
    }
}

/// One wheelset's history so far, as its rows are read.
#[derive(Default)]
struct Cycle {
    /// The cycle its next row belongs to.
    index: usize,
    /// Its last row's date and row number.
    last: Option<(NaiveDate, usize)>,
    /// The cycle's reprofiling row: its odometer (if given) and row.
    start: Option<(Option<f64>, usize)>,
    /// The cycle's last inspection's distance since reprofiling [km].
    since_km: Option<f64>,
    /// Its last odometer reading and row [km].
    odometer_km: Option<(f64, usize)>,
}

impl MeasurementHistory {
    /// The history in `path` (CSV, or Parquet by its extension), every row
    /// checked against `fleet`'s wheelsets, vehicle types, limits and
    /// start date; profile files are read relative to the history's folder.
    pub fn read(path: &Path, fleet: &Fleet) -> Result<Self> {
        let folder = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::read_from(&Source::Files(folder), &name, fleet)
    }

    /// The built-in demo fleet's history ([`super::demo::MEASUREMENTS`]), of `fleet` (the demo).
    pub fn demo(fleet: &Fleet) -> Result<Self> {
        Self::from_memory(
            "<built-in demo>/measurements.csv",
            super::demo::MEASUREMENTS.as_bytes().to_vec(),
            BTreeMap::new(),
            fleet,
        )
    }

    /// The history `name` held in memory as `bytes` (its profile files
    /// among `files`), checked as [`Self::read`] checks a file.
    pub fn from_memory(
        name: &str,
        bytes: Vec<u8>,
        mut files: BTreeMap<String, Vec<u8>>,
        fleet: &Fleet,
    ) -> Result<Self> {
        files.insert(name.to_string(), bytes);
        Self::read_from(&Source::Memory(files), name, fleet)
    }

    /// The stages: the table and its columns, each row checked and
    /// placed in its wheelset's cycles, then the history as a whole.
    fn read_from(source: &Source, name: &str, fleet: &Fleet) -> Result<Self> {
        let (bytes, shown) = source.read(name)?;
        let input = InputFile {
            name: shown.clone(),
            sha256: sha256_hex(&bytes),
        };
        let t = RawTable::read(bytes, name, &shown)?;
        let mut reader = Reader {
            c: Columns::of(&t)?,
            t: &t,
            fleet,
            source,
            ids: fleet
                .wheelsets
                .iter()
                .enumerate()
                .map(|(i, w)| (w.id.as_str(), i))
                .collect(),
            cycles: HashMap::new(),
            profiles: HashMap::new(),
            history: Self {
                file: shown.clone(),
                inspections: Vec::new(),
                reprofilings: Vec::new(),
                inputs: vec![input],
            },
        };
        for row in &t.rows {
            reader.row(row)?;
        }
        let history = reader.history;
        if history.inspections.is_empty() {
            return Err(input_error(
                &shown,
                0,
                "rows",
                "the history has no inspections; expected rows with Sd, Sh and qR".into(),
            ));
        }
        Ok(history)
    }

    /// The inspections of wheelset `w` in cycle `cycle`, in their order.
    pub fn cycle(&self, w: usize, cycle: usize) -> impl Iterator<Item = &Inspection> {
        self.inspections
            .iter()
            .filter(move |i| i.wheelset == w && i.cycle == cycle)
    }
}

/// A history as its rows are read: the table, the fleet, each
/// wheelset's cycles so far, the profiles read, and the history so far.
struct Reader<'r> {
    t: &'r RawTable,
    c: Columns,
    fleet: &'r Fleet,
    source: &'r Source,
    ids: HashMap<&'r str, usize>,
    cycles: HashMap<usize, Cycle>,
    profiles: HashMap<String, Profile>,
    history: MeasurementHistory,
}

impl Reader<'_> {
    /// One row: its wheelset and date (in order), then a reprofiling or an inspection.
    fn row(&mut self, row: &(usize, Vec<Cell>)) -> Result<()> {
        let (t, c) = (self.t, &self.c);
        let id = t.text(row, c.id)?;
        let &wheelset = self.ids.get(id).ok_or_else(|| {
            t.error(
                row.0,
                "wheelset_id",
                format!("unknown wheelset `{id}`; expected a wheelset of the fleet's list"),
            )
        })?;
        let date = date(t, row, c.date, self.fleet.start_date)?;
        let cycle = self.cycles.entry(wheelset).or_default();
        if let Some((before, at)) = cycle.last
            && date < before
        {
            return Err(t.error(
                row.0,
                "date",
                format!(
                    "{date} before {before} ({} {at}, the same wheelset); expected its rows in the order of their dates",
                    t.row_word
                ),
            ));
        }
        cycle.last = Some((date, row.0));
        let odometer = odometer(t, row, c, cycle)?;
        let w = &self.fleet.wheelsets[wheelset];
        let diameters = diameter_range_mm(
            &self.fleet.vehicle_types[w.vehicle_type].vehicle,
            &self.fleet.limits,
        );
        let event = match c.event {
            Some(k) if row.1[k] != Cell::Null => Some(t.text(row, k)?),
            _ => None,
        };
        let Some(event) = event else {
            return self.inspection(row, wheelset, date, odometer, diameters);
        };
        let (replaced, diameter_after) = reprofiling(t, row, c, event, diameters)?;
        cycle.index += 1;
        cycle.start = Some((odometer, row.0));
        cycle.since_km = None;
        self.history.reprofilings.push(Reprofiling {
            wheelset,
            row: row.0,
            date,
            replaced,
            diameter_after,
            odometer: odometer.map(|km| km * 1e3),
            cycle: cycle.index,
        });
        Ok(())
    }

    /// An inspection row: its distance since reprofiling (a fall starts a
    /// cycle the history does not list), gauges, diameter and profiles.
    fn inspection(
        &mut self,
        row: &(usize, Vec<Cell>),
        wheelset: usize,
        date: NaiveDate,
        odometer: Option<f64>,
        (scrap, new): (f64, f64),
    ) -> Result<()> {
        let (t, c) = (self.t, &self.c);
        let cycle = self.cycles.get_mut(&wheelset).expect("the row's wheelset");
        let since_km = since_km(t, row, c, cycle, odometer)?;
        if cycle.since_km.is_some_and(|before| since_km < before) {
            cycle.index += 1;
            cycle.start = None;
        }
        cycle.since_km = Some(since_km);
        let cycle = cycle.index;
        let [sd, sh, qr] = gauges(t, row, c)?;
        let diameter = match c.diameter {
            Some(k) if row.1[k] != Cell::Null => {
                Some(t.ranged(row, k, scrap, new, DIAMETER_RANGE)? * 1e-3)
            }
            _ => None,
        };
        let profiles = inspection_profiles(
            t,
            row,
            c,
            self.source,
            &mut self.profiles,
            &mut self.history.inputs,
        )?;
        self.history.inspections.push(Inspection {
            wheelset,
            row: row.0,
            date,
            cycle,
            since_reprofiling: since_km * 1e3,
            sd,
            sh,
            qr,
            diameter,
            profiles,
        });
        Ok(())
    }
}

/// A row's date: a day no later than the fleet's `start`.
fn date(t: &RawTable, row: &(usize, Vec<Cell>), k: usize, start: NaiveDate) -> Result<NaiveDate> {
    let date = match &row.1[k] {
        Cell::Date(d) => *d,
        _ => {
            let text = t.text(row, k)?;
            NaiveDate::parse_from_str(text, "%Y-%m-%d").map_err(|_| {
                t.error(
                    row.0,
                    "date",
                    format!("`{text}`; expected a date YYYY-MM-DD"),
                )
            })?
        }
    };
    if date > start {
        return Err(t.error(
            row.0,
            "date",
            format!("{date}, after the fleet's start date {start}; expected measurements before the forecast starts"),
        ));
    }
    Ok(date)
}

/// A row's odometer reading [km], if it gives one: never less than the
/// wheelset's reading before.
fn odometer(
    t: &RawTable,
    row: &(usize, Vec<Cell>),
    c: &Columns,
    cycle: &mut Cycle,
) -> Result<Option<f64>> {
    let Some(k) = c.odometer.filter(|&k| row.1[k] != Cell::Null) else {
        return Ok(None);
    };
    let km = t.ranged(row, k, 0.0, MAX_KM, "km")?;
    if let Some((before, at)) = cycle.odometer_km
        && km < before
    {
        return Err(t.error(
            row.0,
            "odometer_km",
            format!(
                "{km} km, less than {before} km ({} {at}, the same wheelset); expected an odometer that never runs back",
                t.row_word
            ),
        ));
    }
    cycle.odometer_km = Some((km, row.0));
    Ok(Some(km))
}

/// An inspection's distance since its cycle's reprofiling [km].
fn since_km(
    t: &RawTable,
    row: &(usize, Vec<Cell>),
    c: &Columns,
    cycle: &Cycle,
    odometer: Option<f64>,
) -> Result<f64> {
    if let Some(k) = c.since.filter(|&k| row.1[k] != Cell::Null) {
        return t.ranged(row, k, 0.0, MAX_KM, "km");
    }
    let Some(odometer) = odometer else {
        return Err(t.error(
            row.0,
            "km_since_reprofiling",
            "empty; expected the distance since reprofiling, or odometer_km".into(),
        ));
    };
    match cycle.start {
        Some((Some(at_reprofiling), _)) => Ok(odometer - at_reprofiling),
        Some((None, at)) => Err(t.error(
            row.0,
            "km_since_reprofiling",
            format!(
                "empty, and the wheelset's reprofiling ({} {at}) gives no odometer_km; expected one of them",
                t.row_word
            ),
        )),
        None => Err(t.error(
            row.0,
            "km_since_reprofiling",
            "empty, and no reprofiling row of the wheelset comes before; expected km_since_reprofiling, or a reprofiling row with odometer_km before it".into(),
        )),
    }
}

/// An inspection's three gauges, each in its range [m].
fn gauges(t: &RawTable, row: &(usize, Vec<Cell>), c: &Columns) -> Result<[f64; 3]> {
    let ranges = [SD_RANGE_MM, SH_RANGE_MM, QR_RANGE_MM];
    let mut out = [0.0; 3];
    for ((k, (lo, hi)), v) in c.gauges.into_iter().zip(ranges).zip(&mut out) {
        *v = t.ranged(row, k, lo, hi, "mm")? * 1e-3;
    }
    Ok(out)
}

/// A reprofiling row's event (whether the wheelset was replaced) and its
/// diameter after [m]; it carries no gauges.
fn reprofiling(
    t: &RawTable,
    row: &(usize, Vec<Cell>),
    c: &Columns,
    event: &str,
    (scrap, new): (f64, f64),
) -> Result<(bool, f64)> {
    let replaced = match event {
        "reprofile" => false,
        "replace" => true,
        _ => {
            return Err(t.error(
                row.0,
                "event",
                format!("`{event}`; expected reprofile, replace or nothing (an inspection)"),
            ));
        }
    };
    if let Some(k) = c.gauges.into_iter().find(|&k| row.1[k] != Cell::Null) {
        return Err(t.error(
            row.0,
            &t.columns[k],
            "a gauge on a reprofiling row; expected the inspection on a row of its own".into(),
        ));
    }
    let Some(k) = c.diameter_after else {
        return Err(t.error(
            row.0,
            "diameter_after_mm",
            "missing column; expected the diameter after every reprofiling".into(),
        ));
    };
    Ok((
        replaced,
        t.ranged(row, k, scrap, new, DIAMETER_RANGE)? * 1e-3,
    ))
}

/// An inspection's measured profiles, where it names them (read once per file).
fn inspection_profiles(
    t: &RawTable,
    row: &(usize, Vec<Cell>),
    c: &Columns,
    source: &Source,
    read: &mut HashMap<String, Profile>,
    inputs: &mut Vec<InputFile>,
) -> Result<Option<Box<[Profile; 2]>>> {
    let file = |k: Option<usize>| -> Result<Option<String>> {
        match k {
            Some(k) if row.1[k] != Cell::Null => Ok(Some(t.text(row, k)?.to_string())),
            _ => Ok(None),
        }
    };
    let (left, right) = (file(c.profile)?, file(c.right_profile)?);
    let Some(left) = left else {
        return match right {
            Some(_) => Err(t.error(
                row.0,
                "right_profile_file",
                "given without profile_file; expected profile_file (the left wheel, or both) too"
                    .into(),
            )),
            None => Ok(None),
        };
    };
    let right = right.unwrap_or_else(|| left.clone());
    let mut load = |f: &str, column: &str| -> Result<Profile> {
        if let Some(p) = read.get(f) {
            return Ok(p.clone());
        }
        let (p, input) = load_profile(source, f).map_err(|e| t.error(row.0, column, e))?;
        inputs.push(input);
        read.insert(f.to_string(), p.clone());
        Ok(p)
    };
    let pair = [
        load(&left, "profile_file")?,
        load(&right, "right_profile_file")?,
    ];
    Ok(Some(Box::new(pair)))
}
