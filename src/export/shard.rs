//! A sharded forecast's files, and their merge.
//!
//! Shard k of n writes each of its tables as one partition of a
//! Hive-partitioned Parquet dataset, `DIR/TABLE/shard=k/part.parquet`
//! (`wheelsets`, `plan`, `evolution`, `profiles`, and `rail_shares` for the
//! rails), so that pyarrow, polars or DuckDB read `DIR/TABLE` as one
//! table. [`merge`] reads every partition of every shard and writes
//! exactly the tables of one unsharded run: rows in the unsharded order,
//! and the rails summed from the shares in the unsharded order (bit for
//! bit the same sums).

use super::forecast::{
    EVOLUTION, PLAN, PROFILES, RAIL_PROFILES, RAIL_SHARES, RAILS, WHEELSETS, rail_profile_rows,
    rail_rows,
};
use super::{Format, RunMetadata, Table, TableSchema, Values};
use crate::error::{Error, Result};
use crate::fleet::forecast::{
    FleetForecast, ForecastParameters, RailShare, rails_from_shares, trajectory_ids,
};
use crate::fleet::inputs::Fleet;
use crate::fleet::shard::Shard;
use crate::wear::distribute::{LateralGrid, ProfileWear};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// The tables a shard writes, in order.
pub static SHARD_TABLES: [&TableSchema; 5] =
    [&WHEELSETS, &PLAN, &EVOLUTION, &PROFILES, &RAIL_SHARES];

/// The metadata key of a shard's `k/n`.
pub const SHARD_KEY: &str = "railwear.shard";

/// Where shard `shard` writes table `name` under `dir`.
pub fn partition_path(dir: &Path, name: &str, shard: Shard) -> PathBuf {
    dir.join(name)
        .join(format!("shard={}", shard.index))
        .join("part.parquet")
}

/// Streams shard `shard`'s tables of forecast `f` (in [`SHARD_TABLES`]
/// order) under `dir`, each atomically, with `meta` and the shard's `k/n`.
/// Returns the files.
pub fn write(
    fleet: &Fleet,
    f: &FleetForecast,
    dir: &Path,
    shard: Shard,
    meta: &RunMetadata,
) -> Result<Vec<PathBuf>> {
    let mut meta = meta.clone();
    meta.entries.push((SHARD_KEY.into(), shard.to_string()));
    super::forecast::stream(fleet, f, true, Format::Parquet, &meta, |schema| {
        let path = partition_path(dir, schema.name, shard);
        let parent = path.parent().expect("a partition folder");
        std::fs::create_dir_all(parent).map_err(|source| Error::Io {
            path: parent.to_path_buf(),
            source,
        })?;
        Ok(path)
    })
}

/// The merged tables, and what the shards' metadata says about them.
#[derive(Debug, Clone)]
pub struct Merged {
    /// The tables of an unsharded run, in the order of [`super::forecast::ALL`].
    pub tables: Vec<Table>,
    /// The shards' backends (one name where they all ran on one kind).
    pub backend: String,
    /// How many shards there were.
    pub shards: usize,
}

fn entry<'a>(meta: &'a RunMetadata, key: &str) -> Option<&'a str> {
    meta.entries
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| v.as_str())
}

/// Merges the partitions found under `dirs` (every shard exactly once,
/// all of one run of `fleet`) into the tables of one unsharded run: the
/// partitions gathered and checked, their rows put in the unsharded order,
/// the rails mixed from the shares.
pub fn merge(fleet: &Fleet, dirs: &[PathBuf]) -> Result<Merged> {
    let parts = Partitions::gather(fleet, dirs)?;
    let n = parts.complete(dirs)?;
    let mut tables = in_unsharded_order(fleet, &parts.tables)?;
    let shares = shares_of(fleet, &parts.tables[4])?;
    let rails = rails_from_shares(fleet, &ForecastParameters::default(), &shares)?;
    let (mut rail_table, mut rail_profiles) = (Table::new(&RAILS), Table::new(&RAIL_PROFILES));
    rail_rows(fleet, &rails, &mut rail_table)?;
    rail_profile_rows(fleet, &rails, &mut rail_profiles)?;
    tables.extend([rail_table, rail_profiles]);
    Ok(Merged {
        tables,
        backend: parts.backends.join(" + "),
        shards: n,
    })
}

/// Every shard partition found, per table by shard index.
struct Partitions {
    /// Per table of [`SHARD_TABLES`], its partitions by shard index: the file and its table.
    tables: Vec<BTreeMap<usize, (PathBuf, Table)>>,
    /// The shard count and the first partition that gave it.
    count: Option<(usize, PathBuf)>,
    /// The backends the shards ran on.
    backends: Vec<String>,
}

impl Partitions {
    /// Reads every partition `TABLE/shard=k/part.parquet` under `dirs`,
    /// each checked to be of `fleet`'s inputs, of one shard count, and the
    /// only one of its shard.
    fn gather(fleet: &Fleet, dirs: &[PathBuf]) -> Result<Self> {
        let fleet_inputs = RunMetadata::new("", "", &fleet.input_hashes());
        let inputs = entry(&fleet_inputs, "railwear.inputs").unwrap_or_default();
        let mut parts = Self {
            tables: vec![BTreeMap::new(); SHARD_TABLES.len()],
            count: None,
            backends: Vec::new(),
        };
        for dir in dirs {
            if !dir.is_dir() {
                return Err(Error::Simulation(format!(
                    "{}: not a folder of shard outputs",
                    dir.display()
                )));
            }
            for (t, schema) in SHARD_TABLES.iter().enumerate() {
                let Ok(entries) = std::fs::read_dir(dir.join(schema.name)) else {
                    continue;
                };
                let mut found: Vec<PathBuf> = entries
                    .filter_map(|e| e.ok().map(|e| e.path().join("part.parquet")))
                    .filter(|p| p.is_file())
                    .collect();
                found.sort();
                for path in found {
                    parts.add(t, schema, path, inputs)?;
                }
            }
        }
        Ok(parts)
    }

    /// Reads the partition `path` of table `t` (`schema`), made from `inputs`.
    fn add(
        &mut self,
        t: usize,
        schema: &'static TableSchema,
        path: PathBuf,
        inputs: &str,
    ) -> Result<()> {
        let name = path.display().to_string();
        let bytes = std::fs::read(&path).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        let (table, meta) = super::parquet::read(bytes, schema, &name)?;
        let shard: Shard = entry(&meta, SHARD_KEY)
            .ok_or_else(|| {
                Error::Simulation(format!(
                    "{name}: no `{SHARD_KEY}` in its metadata; not written by `railwear forecast --shard`"
                ))
            })?
            .parse()?;
        if entry(&meta, "railwear.inputs") != Some(inputs) {
            return Err(Error::Simulation(format!(
                "{name}: made from other inputs than the fleet given to the merge (its `railwear.inputs` {}; the fleet's {inputs})",
                entry(&meta, "railwear.inputs").unwrap_or("missing")
            )));
        }
        match &self.count {
            None => self.count = Some((shard.count, path.clone())),
            Some((n, first)) if *n != shard.count => {
                return Err(Error::Simulation(format!(
                    "{name}: shard {shard}, but {} is of {n} shards",
                    first.display()
                )));
            }
            Some(_) => {}
        }
        if let Some(b) = entry(&meta, "railwear.backend")
            && !self.backends.iter().any(|x| x == b)
        {
            self.backends.push(b.to_string());
        }
        if let Some((other, _)) = self.tables[t].get(&shard.index) {
            return Err(Error::Simulation(format!(
                "shard {shard} of `{}` twice: {} and {name}",
                schema.name,
                other.display()
            )));
        }
        self.tables[t].insert(shard.index, (path, table));
        Ok(())
    }

    /// The shard count, once every table has every shard.
    fn complete(&self, dirs: &[PathBuf]) -> Result<usize> {
        let Some((n, _)) = self.count else {
            return Err(Error::Simulation(format!(
                "no shard partitions (TABLE/shard=k/part.parquet) under {}",
                dirs.iter()
                    .map(|d| d.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        };
        for (t, schema) in SHARD_TABLES.iter().enumerate() {
            let missing: Vec<String> = (1..=n)
                .filter(|k| !self.tables[t].contains_key(k))
                .map(|k| k.to_string())
                .collect();
            if !missing.is_empty() {
                return Err(Error::Simulation(format!(
                    "`{}`: shards {} of {n} missing",
                    schema.name,
                    missing.join(", ")
                )));
            }
        }
        Ok(n)
    }
}

/// The wheelsets, plan, evolution and profiles tables of the partitions
/// `parts`, rows in the unsharded order: wheelsets as in the fleet,
/// trajectories as the forecast plans them.
fn in_unsharded_order(
    fleet: &Fleet,
    parts: &[BTreeMap<usize, (PathBuf, Table)>],
) -> Result<Vec<Table>> {
    let wheelset_index: HashMap<&str, usize> = fleet
        .wheelsets
        .iter()
        .enumerate()
        .map(|(i, w)| (w.id.as_str(), i))
        .collect();
    let ids = trajectory_ids(fleet);
    let trajectory_index: HashMap<&str, usize> = ids
        .iter()
        .enumerate()
        .map(|(i, t)| (t.as_str(), i))
        .collect();
    let mut tables = Vec::new();
    for (t, (schema, key, index)) in [
        (&WHEELSETS, "wheelset_id", &wheelset_index),
        (&PLAN, "wheelset_id", &wheelset_index),
        (&EVOLUTION, "trajectory_id", &trajectory_index),
        (&PROFILES, "trajectory_id", &trajectory_index),
    ]
    .into_iter()
    .enumerate()
    {
        let mut rows: Vec<(usize, &Table, usize)> = Vec::new();
        for (path, table) in parts[t].values() {
            let Some(Values::Text(keys)) = table.column(key) else {
                unreachable!("the schema has `{key}`")
            };
            for (i, k) in keys.iter().enumerate() {
                let k = k.as_deref().unwrap_or_default();
                let at = *index.get(k).ok_or_else(|| {
                    Error::Simulation(format!(
                        "{}, row {}: `{k}` is not in the fleet given to the merge",
                        path.display(),
                        i + 1
                    ))
                })?;
                rows.push((at, table, i));
            }
        }
        rows.sort_by_key(|r| r.0);
        let mut merged = Table::new(schema);
        for (_, table, i) in rows {
            merged.push(table.row(i));
        }
        tables.push(merged);
    }
    Ok(tables)
}

/// The rail shares of the `rail_shares` partitions.
fn shares_of(fleet: &Fleet, parts: &BTreeMap<usize, (PathBuf, Table)>) -> Result<Vec<RailShare>> {
    let mut out: Vec<RailShare> = Vec::new();
    for (path, table) in parts.values() {
        let text = |name: &str| match table.column(name) {
            Some(Values::Text(v)) => v,
            _ => unreachable!("`{name}` is text"),
        };
        let int = |name: &str| match table.column(name) {
            Some(Values::Int(v)) => v,
            _ => unreachable!("`{name}` is an integer"),
        };
        let float = |name: &str| match table.column(name) {
            Some(Values::Float(v)) => v,
            _ => unreachable!("`{name}` is a float"),
        };
        let (ids, routes, rails) = (text("trajectory_id"), text("route"), text("rail"));
        let (sections, nodes) = (int("section_index"), int("node"));
        let (y0, step, area) = (
            float("grid_y0_m"),
            float("grid_step_m"),
            float("area_m2_per_mgt"),
        );
        for i in 0..table.len() {
            let bad = |what: String| {
                Error::Simulation(format!("{}, row {}: {what}", path.display(), i + 1))
            };
            let route_name = routes[i].as_deref().unwrap_or_default();
            let route = fleet
                .routes
                .iter()
                .position(|r| r.name == route_name)
                .ok_or_else(|| bad(format!("route `{route_name}` is not in the fleet")))?;
            let section = usize::try_from(sections[i].unwrap_or(-1))
                .ok()
                .filter(|&s| s < fleet.routes[route].route.sections.len())
                .ok_or_else(|| {
                    bad(format!(
                        "section_index {:?}: expected 0 to {}",
                        sections[i],
                        fleet.routes[route].route.sections.len() - 1
                    ))
                })?;
            let side = match rails[i].as_deref() {
                Some("left") => 0,
                Some("right") => 1,
                other => return Err(bad(format!("rail {other:?}: expected `left` or `right`"))),
            };
            let id = ids[i].clone().unwrap_or_default();
            let node = nodes[i].unwrap_or(-1);
            let grid = LateralGrid {
                y0: y0[i].unwrap_or(f64::NAN),
                step: step[i].unwrap_or(f64::NAN),
                n: 0,
            };
            let same = out
                .last()
                .is_some_and(|s| s.trajectory_id == id && s.section == section && s.route == route);
            if !same {
                out.push(RailShare {
                    trajectory_id: id,
                    route,
                    section,
                    wear: [
                        ProfileWear::new(grid.clone()),
                        ProfileWear::new(grid.clone()),
                    ],
                });
            }
            let w = &mut out.last_mut().expect("just pushed").wear[side];
            if node != w.area.len() as i64 || w.grid.y0 != grid.y0 || w.grid.step != grid.step {
                return Err(bad(format!(
                    "node {node} of a grid from {} m by {} m: expected node {} of one grid",
                    grid.y0,
                    grid.step,
                    w.area.len()
                )));
            }
            w.area.push(area[i].unwrap_or(f64::NAN));
            w.grid.n += 1;
        }
    }
    Ok(out)
}
