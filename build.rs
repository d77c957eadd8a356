//! Gives the engine a fingerprint of its own sources: the SHA-256 of every
//! file under `src/`, `shaders/` and `datasets/` (paths and contents, in
//! sorted order), as `RAILWEAR_SOURCE_HASH`. The trajectory cache keys its
//! entries by it, so an engine whose code changed never reads another's
//! trajectories, whatever its version number says.

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files(&path, out);
        } else {
            out.push(path);
        }
    }
}

fn main() {
    let mut all = Vec::new();
    for dir in ["src", "shaders", "datasets"] {
        println!("cargo:rerun-if-changed={dir}");
        files(Path::new(dir), &mut all);
    }
    all.sort();
    let mut h = Sha256::new();
    for path in &all {
        h.update(path.to_string_lossy().as_bytes());
        h.update([0]);
        h.update(std::fs::read(path).unwrap_or_default());
        h.update([0]);
    }
    let hex: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
    println!("cargo:rustc-env=RAILWEAR_SOURCE_HASH={hex}");
}
