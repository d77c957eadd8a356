//! Checkpoints of a forecast, so that a killed run goes on where it stopped.
//!
//! Under `--state-dir DIR`, after every lockstep wear step, each trajectory
//! that advanced writes its state ([`TrajectoryState`]: profiles, gauges,
//! worn area, accumulated rail wear, stopping state; no random state, the
//! passes' irregularities come from fixed seeds) to
//! `DIR/trajectory-K/state.cbor`, and each new step's exported profile
//! points to `DIR/trajectory-K/points-S.cbor` (written once each, so a
//! checkpoint costs one step's points, not the history's). `DIR/run.json`
//! names the run (engine version, backend kind, the inputs' SHA-256, the
//! parameters, the shard): `--resume` continues only that run, and
//! gives the outputs of an uninterrupted one, because a trajectory's steps
//! do not depend on which others share its batches. Every file is written
//! atomically ([`crate::files::write_atomically`]), the points before the
//! state that counts them: a kill at any moment leaves the last complete
//! step of every trajectory. Files are CBOR (ciborium): floats keep their
//! bits, infinities included.

use super::wear_loop::ProfilePair;
use super::wear_loop::TrajectoryState;
use crate::error::{Error, Result};
use crate::files::write_atomically;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a forecast keeps its checkpoints, and whether it continues them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Checkpoint {
    /// The state folder.
    pub dir: PathBuf,
    /// Continue the run whose checkpoints are there (else the folder must hold none).
    pub resume: bool,
}

/// One trajectory's checkpoint file.
#[derive(Debug, Serialize, Deserialize)]
struct Saved {
    /// The trajectory's id (checked on resume).
    id: String,
    /// Its state after its last finished step.
    state: TrajectoryState,
    /// How many `points-S.cbor` files belong to it (steps 0 to this − 1).
    points: usize,
}

/// An open state folder.
#[derive(Debug)]
pub struct StateDir {
    dir: PathBuf,
    /// Per trajectory (by index into the forecast's plan), the points files written.
    written: Vec<usize>,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

pub(super) fn encode<T: Serialize>(value: &T, path: &Path) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    ciborium::into_writer(value, &mut bytes).map_err(|e| {
        Error::Simulation(format!("{}: encoding the checkpoint: {e}", path.display()))
    })?;
    Ok(bytes)
}

pub(super) fn decode<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    ciborium::from_reader(bytes.as_slice()).map_err(|e| {
        Error::Simulation(format!(
            "{}: not a readable checkpoint ({e}); remove the state folder to start afresh",
            path.display()
        ))
    })
}

impl StateDir {
    /// Opens `cp.dir` for the run described by `run` (a JSON object of
    /// what must match to resume) with `trajectories` trajectories: a new
    /// run needs a folder without checkpoints, a resumed one the same run's.
    pub fn open(cp: &Checkpoint, run: &serde_json::Value, trajectories: usize) -> Result<Self> {
        let manifest = cp.dir.join("run.json");
        std::fs::create_dir_all(&cp.dir).map_err(io(&cp.dir))?;
        let text = serde_json::to_string_pretty(run).expect("a JSON value serialises");
        match (manifest.exists(), cp.resume) {
            (false, true) => {
                return Err(Error::Simulation(format!(
                    "--resume: {} holds no run to resume (no run.json); leave out --resume to start one",
                    cp.dir.display()
                )));
            }
            (true, false) => {
                return Err(Error::Simulation(format!(
                    "{} holds the checkpoints of a run: add --resume to continue it, or give an empty --state-dir",
                    cp.dir.display()
                )));
            }
            (true, true) => {
                let saved: serde_json::Value =
                    serde_json::from_str(&crate::error::read_text(&manifest)?).map_err(|e| {
                        Error::Simulation(format!("{}: not JSON ({e})", manifest.display()))
                    })?;
                if let Some((key, was, now)) = difference(&saved, run) {
                    return Err(Error::Simulation(format!(
                        "--resume: {} is of another run: its `{key}` was {was}, this run's is {now}",
                        manifest.display()
                    )));
                }
            }
            (false, false) => write_atomically(&manifest, text.as_bytes())?,
        }
        remove_temporaries(&cp.dir)?;
        Ok(Self {
            dir: cp.dir.clone(),
            written: vec![0; trajectories],
        })
    }

    fn folder(&self, k: usize) -> PathBuf {
        self.dir.join(format!("trajectory-{k}"))
    }

    /// Trajectory `k`'s checkpoint, if it has one: its state and its
    /// steps' exported profile points.
    pub fn load(
        &mut self,
        k: usize,
        id: &str,
    ) -> Result<Option<(TrajectoryState, Vec<ProfilePair>)>> {
        let path = self.folder(k).join("state.cbor");
        if !path.exists() {
            return Ok(None);
        }
        let saved: Saved = decode(&path)?;
        if saved.id != id {
            return Err(Error::Simulation(format!(
                "{}: the checkpoint of trajectory `{}`, where this run has `{id}`",
                path.display(),
                saved.id
            )));
        }
        let points = (0..saved.points)
            .map(|s| decode(&self.folder(k).join(format!("points-{s}.cbor"))))
            .collect::<Result<Vec<ProfilePair>>>()?;
        self.written[k] = saved.points;
        Ok(Some((saved.state, points)))
    }

    /// Saves trajectory `k`'s `state` and the profile points of its steps
    /// not yet saved (`points` holds every step's).
    pub fn save(
        &mut self,
        k: usize,
        id: &str,
        state: &TrajectoryState,
        points: &[ProfilePair],
    ) -> Result<()> {
        let folder = self.folder(k);
        std::fs::create_dir_all(&folder).map_err(io(&folder))?;
        for (s, p) in points.iter().enumerate().skip(self.written[k]) {
            let path = folder.join(format!("points-{s}.cbor"));
            write_atomically(&path, &encode(p, &path)?)?;
        }
        self.written[k] = points.len();
        let path = folder.join("state.cbor");
        let saved = Saved {
            id: id.to_string(),
            state: state.clone(),
            points: points.len(),
        };
        write_atomically(&path, &encode(&saved, &path)?)
    }
}

/// The first key whose value differs between two run descriptions.
fn difference(
    was: &serde_json::Value,
    now: &serde_json::Value,
) -> Option<(String, String, String)> {
    let (Some(a), Some(b)) = (was.as_object(), now.as_object()) else {
        return (was != now).then(|| ("run".into(), was.to_string(), now.to_string()));
    };
    b.iter().find(|(k, v)| a.get(*k) != Some(*v)).map(|(k, v)| {
        (
            k.clone(),
            a.get(k).map_or("missing".into(), ToString::to_string),
            v.to_string(),
        )
    })
}

/// Removes the temporary files a killed run left (`.NAME.PID.tmp`, never under a final name).
fn remove_temporaries(dir: &Path) -> Result<()> {
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let path = entry.map_err(io(dir))?.path();
        if path.is_dir() {
            remove_temporaries(&path)?;
        } else if path
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with('.') && n.ends_with(".tmp"))
        {
            std::fs::remove_file(&path).map_err(io(&path))?;
        }
    }
    Ok(())
}

/// Every checkpoint file under `dir` decoded: whether all of them are
/// complete (a test's check that no partial file ever stands under a final name).
pub fn verify(dir: &Path) -> Result<usize> {
    let mut n = 0;
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let path = entry.map_err(io(dir))?.path();
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_string();
        if path.is_dir() {
            n += verify(&path)?;
        } else if name == "state.cbor" {
            decode::<Saved>(&path)?;
            n += 1;
        } else if name.starts_with("points-") {
            decode::<ProfilePair>(&path)?;
            n += 1;
        } else if name == "run.json" {
            serde_json::from_str::<serde_json::Value>(&crate::error::read_text(&path)?)
                .map_err(|e| Error::Simulation(format!("{}: not JSON ({e})", path.display())))?;
            n += 1;
        }
    }
    Ok(n)
}
