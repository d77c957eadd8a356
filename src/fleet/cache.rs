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
//! vehicle, track, design wheel, every loop parameter, start profiles).
//! Left out is where the trajectory stops — its stopping distance and its
//! limits' diameter shift, which the wheelset list sets (the riders'
//! reach and largest diameter) — since that changes how many of the same
//! steps it takes, not the steps. An entry read for another stop has the
//! loop's stopping rule replayed over its steps
//! ([`WearLoop::replay`]): where the trajectory stops at the entry's last
//! step it is read as it is (its forecast read again at the new shift);
//! where it goes further, it goes on from the state it had before that
//! last step (which the entry keeps too), taking the steps a cold run
//! takes; where it stops sooner, it is recomputed.
//!
//! Entries are CBOR files (`KEY.cbor`: the key again, the trajectory's
//! state when done and before its last step, its exported profile
//! points), written atomically ([`crate::files::write_atomically`]: a
//! temporary file, then a rename), so that shards writing one cache at
//! once leave whole entries; one that cannot be read or is of another key
//! is recomputed, with a note, never used.

use super::checkpoint::{decode, encode};
use super::wear_loop::{ProfilePair, Trajectory, TrajectoryState, WearLoop};
use crate::error::Result;
use crate::files::write_atomically;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The cache's format: entries of another are keys that never match.
const FORMAT: &str = "railwear trajectory cache 2";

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
    /// Its state when done (with the stopping distance and limit shift it ran to).
    state: TrajectoryState,
    /// Its state before its last wear step: the step records it had then
    /// (the first ones of `state`'s) and the rest of its state.
    before_last: Option<(usize, TrajectoryState)>,
    /// Its steps' exported profile points (none for a member).
    points: Vec<ProfilePair>,
}

/// What a lookup found.
pub enum Lookup {
    /// An entry that stands for this run: the trajectory's state when
    /// done and its profile points.
    Hit(Box<TrajectoryState>, Vec<ProfilePair>),
    /// An entry that stops short of this run (a nearer limit or stopping
    /// distance): the state to go on from and its profile points so far.
    /// The trajectory's prediction, under the trapezoidal update, is to be
    /// made again for its stopping distance ([`WearLoop::retarget`]).
    Resume(Box<TrajectoryState>, Vec<ProfilePair>),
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

    /// The entry of `key`, read for a trajectory of loop `wl` that stops
    /// at `run_to` [m] with the limit diameter shift `shift` [m].
    pub fn lookup(&self, key: &str, wl: &WearLoop, run_to: f64, shift: f64) -> Lookup {
        let path = self.path(key);
        if !path.exists() {
            return Lookup::Miss;
        }
        let entry: Entry = match decode(&path) {
            Ok(e) => e,
            Err(e) => return Lookup::Damaged(format!("{}: {e}", path.display())),
        };
        if entry.key != key || !entry.state.done || entry.state.steps.is_empty() {
            return Lookup::Damaged(format!("{}: not the entry of its name", path.display()));
        }
        read_for(entry, wl, run_to, shift)
    }

    /// Keeps finished trajectory `t` under `key`, with the state it had
    /// before its last step (`before_last`: its step records' count then,
    /// and [`Trajectory::state_without_steps`]) and its profile points.
    pub fn store(
        &self,
        key: &str,
        t: &Trajectory,
        before_last: Option<(usize, TrajectoryState)>,
        points: &[ProfilePair],
    ) -> Result<()> {
        let path = self.path(key);
        std::fs::create_dir_all(&self.dir).map_err(|source| crate::Error::Io {
            path: self.dir.clone(),
            source,
        })?;
        let entry = Entry {
            key: key.to_string(),
            state: t.state(),
            before_last,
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

/// `entry` read for a run of `wl` to `run_to` [m] at limit shift `shift`
/// [m]: the loop's stopping rule replayed over its steps. Stopping at its
/// last step (by a limit, the step count, or the distance where that step
/// ends at it exactly), it is read as it is; going further, or cut by a
/// distance it does not end at, it goes on from its state before that
/// step; an entry whose run failed after its last step is read with its
/// failure where the run gets there; stopping sooner, it misses.
fn read_for(entry: Entry, wl: &WearLoop, run_to: f64, shift: f64) -> Lookup {
    let Entry {
        mut state,
        before_last,
        points,
        ..
    } = entry;
    let replay = wl.replay(&state.steps, shift, run_to);
    let last = state.steps.len() - 1;
    let exact = |by_distance: bool| {
        !by_distance || state.steps[last].distance.to_bits() == run_to.to_bits()
    };
    let read = match &replay.stop {
        Some(stop) if stop.at < last => return Lookup::Miss,
        Some(stop) => exact(stop.by_distance),
        None => false,
    };
    state.max_distance = run_to;
    state.limit_diameter_shift = shift;
    if read || (replay.stop.is_none() && state.failure.is_some()) {
        if read {
            state.failure = None;
        }
        state.forecast = replay.end;
        return Lookup::Hit(Box::new(state), points);
    }
    // Cut at another distance, the last step is taken again; going on, the
    // state before the last step (or before the step that stopped it
    // without a record) takes it or the next.
    let redo = |c: usize| match replay.stop {
        Some(_) => c == last,
        None => (1..=last + 1).contains(&c),
    };
    let Some((count, mut from)) = before_last.filter(|(c, _)| redo(*c)) else {
        return Lookup::Miss;
    };
    from.steps = state.steps[..count].to_vec();
    from.forecast = replay.carried[count].clone();
    from.max_distance = run_to;
    from.limit_diameter_shift = shift;
    from.done = false;
    from.failure = None;
    let points = points.into_iter().take(count).collect();
    Lookup::Resume(Box::new(from), points)
}

/// Whether `path` holds a whole entry (a test's check on concurrent writers).
pub fn is_whole(path: &Path) -> bool {
    decode::<Entry>(path).is_ok()
}
