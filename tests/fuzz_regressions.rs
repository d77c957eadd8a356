//! The fuzz targets' saved inputs in `cargo test`: every file of
//! `fuzz/regressions/TARGET/` (inputs that once crashed a reader, and
//! hand-made edge cases) and the shipped dataset files, through the same
//! function the fuzz target runs (`fuzz/targets.rs`): no panic, errors in
//! words, accepted numbers finite.

#[path = "../fuzz/targets.rs"]
mod targets;

use std::path::Path;

fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn saved_inputs_do_not_crash() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut runs = 0;
    for (name, target) in targets::TARGETS {
        let saved = files(&root.join("fuzz/regressions").join(name));
        assert!(!saved.is_empty(), "fuzz/regressions/{name} holds no inputs");
        for path in saved {
            target(&std::fs::read(&path).unwrap());
            runs += 1;
        }
    }
    // The shipped files as seeds: each through the target of its kind.
    let datasets = root.join("datasets");
    for (dir, target) in [
        ("vehicles", targets::vehicle_toml as targets::Target),
        ("routes", targets::route_toml),
        ("tracks", targets::route_toml),
        ("fleet/profiles", targets::profile_csv),
    ] {
        for path in files(&datasets.join(dir)) {
            target(&std::fs::read(&path).unwrap());
            runs += 1;
        }
    }
    targets::wheelset_list(&std::fs::read(datasets.join("fleet/wheelsets.csv")).unwrap());
    println!("{runs} inputs");
}
