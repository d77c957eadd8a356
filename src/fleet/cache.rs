//! The trajectory cache: a forecast's finished trajectories kept on disk,
//! so that a rerun whose physics did not change (a new wheelset list:
//! mileages, diameters, measured gauges, wheelsets added) reads them back
//! instead of running them again.
//!
//! An entry is keyed by the SHA-256 of everything that determines the
//! trajectory's steps: the engine (its version and the hash of its own
//! sources, `build.rs`), the backend (`cpu`, or the GPU's adapter and
//! driver), the member, and the loop's
//! [`fingerprint`](super::wear_loop::WearLoop::fingerprint) (route,
//! vehicle, track, design wheel, every loop parameter, start profiles,
//! limits' diameter shift). The one input left out is how far the
//! trajectory must run, which the wheelset list sets: an entry stands for
//! a run to distance D when it ran to the same D, or when it ended at a
//! limit (or a failure) before D — a run to a further D takes the same
//! steps to the same end. Otherwise it is recomputed and replaced.
//!
//! Entries are CBOR files (`KEY.cbor`: the key again, the distance run
//! to, the trajectory's state, its exported profile points), written
//! atomically ([`crate::files::write_atomically`]: a temporary file, then
//! a rename), so that shards writing one cache at once leave whole
//! entries; one that cannot be read or is of another key is recomputed,
//! with a note, never used.

use super::checkpoint::{decode, encode};
use super::wear_loop::{ProfilePair, Trajectory, TrajectoryState, WearLoop};
use crate::error::Result;
use crate::files::write_atomically;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The cache's format: entries of another are keys that never match.
const FORMAT: &str = "railwear trajectory cache 1";

/// A folder of cached trajectories.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TrajectoryCache {
    /// The folder (created when the first entry is written).
    pub dir: PathBuf,
}

/// One entry.
#[derive(Debug, Serialize, Deserialize)]
struct Entry {
    /// Its key (the file's name, again: a renamed file is not used).
    key: String,
    /// The distance the trajectory was to run to [m].
    ran_to: f64,
    /// Its state when done.
    state: TrajectoryState,
    /// Its steps' exported profile points (none for a member).
    points: Vec<ProfilePair>,
}

/// What a lookup found.
pub enum Lookup {
    /// A usable entry: the trajectory's state and its profile points.
    Hit(Box<TrajectoryState>, Vec<ProfilePair>),
    /// None that stands for this run.
    Miss,
    /// An entry that cannot be read: why, in words (it is recomputed).
    Damaged(String),
}

impl TrajectoryCache {
    /// The user's cache folder for railwear: `$XDG_CACHE_HOME/railwear`,
    /// else `~/.cache/railwear` (`%LOCALAPPDATA%\railwear` on Windows); `None` where neither is set.
    pub fn user_dir() -> Option<PathBuf> {
        let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
        if cfg!(windows) {
            return var("LOCALAPPDATA").map(|d| PathBuf::from(d).join("railwear"));
        }
        var("XDG_CACHE_HOME")
            .map(PathBuf::from)
            .or_else(|| var("HOME").map(|h| PathBuf::from(h).join(".cache")))
            .map(|d| d.join("railwear"))
    }

    /// The key of trajectory `t` (fresh from its start) of loop `wl`, as
    /// member `member`, on the backend `backend` identifies (`cpu`, or a GPU's name).
    pub fn key(backend: &str, member: usize, wl: &WearLoop, t: &Trajectory) -> String {
        let mut h = Sha256::new();
        for part in [
            FORMAT,
            env!("CARGO_PKG_VERSION"),
            env!("RAILWEAR_SOURCE_HASH"),
            backend,
            &member.to_string(),
            &wl.fingerprint(t),
        ] {
            h.update(part.as_bytes());
            h.update([0]);
        }
        h.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }

    fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.cbor"))
    }

    /// The entry of `key`, if it stands for a run to `run_to` [m].
    pub fn lookup(&self, key: &str, run_to: f64) -> Lookup {
        let path = self.path(key);
        if !path.exists() {
            return Lookup::Miss;
        }
        let entry: Entry = match decode(&path) {
            Ok(e) => e,
            Err(e) => return Lookup::Damaged(format!("{}: {e}", path.display())),
        };
        if entry.key != key || !entry.state.done {
            return Lookup::Damaged(format!("{}: not the entry of its name", path.display()));
        }
        if !stands_for(&entry, run_to) {
            return Lookup::Miss;
        }
        let mut state = entry.state;
        state.max_distance = run_to;
        Lookup::Hit(Box::new(state), entry.points)
    }

    /// Keeps finished trajectory `t` (run to `t.max_distance`) under `key`.
    pub fn store(&self, key: &str, t: &Trajectory, points: &[ProfilePair]) -> Result<()> {
        let path = self.path(key);
        std::fs::create_dir_all(&self.dir).map_err(|source| crate::Error::Io {
            path: self.dir.clone(),
            source,
        })?;
        let entry = Entry {
            key: key.to_string(),
            ran_to: t.max_distance,
            state: t.state(),
            points: points.to_vec(),
        };
        write_atomically(&path, &encode(&entry, &path)?)
    }

    /// The folder's entries (for a test or a user's look).
    pub fn entries(&self) -> Vec<PathBuf> {
        let mut out: Vec<PathBuf> = std::fs::read_dir(&self.dir)
            .map(|d| {
                d.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "cbor"))
                    .collect()
            })
            .unwrap_or_default();
        out.sort();
        out
    }
}

/// Whether a trajectory that ran to `entry.ran_to` takes the steps a run
/// to `run_to` takes: the same distance, or it ended at a limit no further
/// than `run_to` (the last step, the one that crossed, fits before it and
/// was not cut short by the distance it ran to), or
/// it failed in a step that starts before `run_to`.
fn stands_for(entry: &Entry, run_to: f64) -> bool {
    let s = &entry.state;
    let end = s.steps.last().map_or(0.0, |r| r.distance);
    entry.ran_to.to_bits() == run_to.to_bits()
        || (s.failure.is_none() && s.forecast.is_some() && end < entry.ran_to && end <= run_to)
        || (s.failure.is_some() && end < run_to)
}

/// Whether `path` holds a whole entry (a test's check on concurrent writers).
pub fn is_whole(path: &Path) -> bool {
    decode::<Entry>(path).is_ok()
}
