//! The trajectory cache (`railwear forecast --cache-dir`): a warm rerun
//! writes the cold run's tables, value for value; a rerun with a changed
//! wheelset list (other mileages) reads every trajectory from the cache
//! and equals a cold run of that list; a changed physics input (one
//! route's flange friction) misses for that route's trajectory alone; a
//! truncated entry is recomputed with a warning, never read; a fleet
//! folder copied elsewhere (a measured profile read from another path)
//! reads every trajectory from the cache; two shards
//! writing one cache at the same time leave whole entries that a later
//! unsharded run reads.

use railwear::fleet::cache::{TrajectoryCache, is_whole};
use std::path::Path;
use std::process::Command;

mod fleet_data;
use fleet_data::{same_tables, scratch, write_fleet};

const BIN: &str = env!("CARGO_BIN_EXE_railwear");

fn forecast(fleet: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(["forecast", "--backend", "cpu", "--fleet"])
        .arg(fleet)
        .arg("--output-dir")
        .arg(out)
        .args(extra);
    c
}

/// Runs it, which must succeed; its standard output.
fn run(mut c: Command) -> String {
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// How many trajectories the summary says came from the cache.
fn cached(said: &str) -> usize {
    said.lines()
        .find(|l| l.contains("read from the cache"))
        .map_or(0, |l| l.split_whitespace().next().unwrap().parse().unwrap())
}

#[test]
fn warm_reruns_equal_cold_runs_and_changes_miss() {
    let dir = scratch("cache", "rerun");
    let fleet = write_fleet(&dir);
    let cache = dir.join("cache");
    let c = cache.to_str().unwrap();
    let with_cache = ["--quiet", "--cache-dir", c];
    let cold = dir.join("cold");
    run(forecast(&fleet, &cold, &with_cache));
    let entries = TrajectoryCache { dir: cache.clone() }.entries();
    assert_eq!(entries.len(), 3, "one entry per trajectory: {entries:?}");

    // Warm: every trajectory from the cache, the cold run's tables.
    let warm = dir.join("warm");
    let said = run(forecast(&fleet, &warm, &["--cache-dir", c]));
    assert_eq!(cached(&said), 3, "{said}");
    same_tables(&cold, &warm);

    // A new wheelset list (other mileages, another diameter): read from
    // the cache, and the tables of a cold run of that list.
    let list = std::fs::read_to_string(dir.join("wheelsets.csv")).unwrap();
    let changed = list.replace(",40000,1000,250,", ",45000,990,400,");
    assert_ne!(changed, list);
    std::fs::write(dir.join("wheelsets.csv"), &changed).unwrap();
    let (warm, cold) = (dir.join("warm-list"), dir.join("cold-list"));
    let said = run(forecast(&fleet, &warm, &["--cache-dir", c]));
    assert_eq!(cached(&said), 3, "{said}");
    run(forecast(&fleet, &cold, &["--quiet", "--no-cache"]));
    same_tables(&cold, &warm);

    // Another flange friction on the lubricated route: its trajectory misses.
    let used = TrajectoryCache { dir: cache.clone() }.entries();
    let text = std::fs::read_to_string(&fleet).unwrap();
    std::fs::write(&fleet, text.replace("flange_mu = 0.1", "flange_mu = 0.12")).unwrap();
    let said = run(forecast(&fleet, &dir.join("mu"), &["--cache-dir", c]));
    assert_eq!(cached(&said), 2, "{said}");
    std::fs::write(&fleet, text).unwrap();

    // A truncated entry: recomputed with a warning, and written whole again.
    assert_eq!(TrajectoryCache { dir: cache.clone() }.entries().len(), 4);
    let entries = used;
    let bytes = std::fs::read(&entries[0]).unwrap();
    std::fs::write(&entries[0], &bytes[..bytes.len() / 2]).unwrap();
    let again = dir.join("again");
    let said = run(forecast(&fleet, &again, &["--cache-dir", c]));
    assert!(said.contains("damaged cache entry"), "{said}");
    same_tables(&warm, &again);
    assert!(is_whole(&entries[0]), "the damaged entry was not rewritten");
}

/// The same fleet from another folder: its measured profiles are read
/// from other paths (a profile's name is its path), but they are the same
/// wheels, so every trajectory, the measured start's too, comes from the
/// cache, and the tables are the first folder's.
#[test]
fn a_fleet_folder_copied_elsewhere_reads_the_cache() {
    let dir = scratch("cache", "copied");
    let (first, second) = (dir.join("first"), dir.join("second"));
    std::fs::create_dir_all(&first).unwrap();
    let fleet = write_fleet(&first);
    let demo = concat!(env!("CARGO_MANIFEST_DIR"), "/datasets/fleet/profiles");
    for side in ["left", "right"] {
        let name = format!("wagon-100k-{side}.csv");
        std::fs::copy(Path::new(demo).join(&name), first.join(&name)).unwrap();
    }
    let list = first.join("wheelsets.csv");
    // The list with the measured-profile columns, and a wheelset measured so.
    let mut rows = String::new();
    for (i, line) in std::fs::read_to_string(&list).unwrap().lines().enumerate() {
        rows += line;
        rows += if i == 0 {
            ",profile_file,right_profile_file\n"
        } else {
            ",,\n"
        };
    }
    rows += "B-measured,B4,wagon,1,r150,40000,990,0,,,,wagon-100k-left.csv,wagon-100k-right.csv\n";
    std::fs::write(&list, rows).unwrap();
    std::fs::create_dir_all(&second).unwrap();
    for entry in std::fs::read_dir(&first).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, second.join(path.file_name().unwrap())).unwrap();
    }
    let cache = dir.join("cache");
    let with_cache = ["--quiet", "--cache-dir", cache.to_str().unwrap()];
    let (cold, warm) = (dir.join("cold"), dir.join("warm"));
    run(forecast(&fleet, &cold, &with_cache));
    assert_eq!(TrajectoryCache { dir: cache.clone() }.entries().len(), 4);
    let said = run(forecast(
        &second.join("fleet.toml"),
        &warm,
        &with_cache[1..],
    ));
    assert_eq!(cached(&said), 4, "{said}");
    same_tables(&cold, &warm);
}

#[test]
fn shards_write_one_cache_at_once() {
    let dir = scratch("cache", "shards");
    let fleet = write_fleet(&dir);
    let cache = dir.join("cache");
    let c = cache.to_str().unwrap();
    let children: Vec<_> = ["1/2", "2/2"]
        .iter()
        .enumerate()
        .map(|(k, shard)| {
            forecast(
                &fleet,
                &dir.join(format!("s{k}")),
                &["--quiet", "--shard", shard, "--cache-dir", c],
            )
            .spawn()
            .unwrap()
        })
        .collect();
    for mut child in children {
        assert!(child.wait().unwrap().success());
    }
    let entries = TrajectoryCache { dir: cache.clone() }.entries();
    assert_eq!(entries.len(), 3, "{entries:?}");
    for e in &entries {
        assert!(is_whole(e), "{} is not whole", e.display());
    }
    let left: Vec<_> = std::fs::read_dir(&cache)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
    let (warm, cold) = (dir.join("warm"), dir.join("cold"));
    let said = run(forecast(&fleet, &warm, &["--cache-dir", c]));
    assert_eq!(cached(&said), 3, "{said}");
    run(forecast(&fleet, &cold, &["--quiet", "--no-cache"]));
    same_tables(&cold, &warm);
}
