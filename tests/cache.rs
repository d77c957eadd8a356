//! The trajectory cache (`railwear forecast --cache-dir`): a warm rerun
//! writes the cold run's tables, value for value; a rerun with a changed
//! wheelset list (other mileages) reads every trajectory from the cache
//! and equals a cold run of that list; a list that moves where a
//! trajectory stops (its riders' largest diameter, their reach) goes on
//! from the cached steps and equals a cold run; a changed physics input (one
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

/// How many trajectories the summary says went on from cache entries that stop short of the run.
fn resumed(said: &str) -> usize {
    said.lines()
        .find(|l| l.contains("gone on from cache entries"))
        .map_or(0, |l| l.split_whitespace().next().unwrap().parse().unwrap())
}

/// Rewrites the wheelset list of `dir` row by row with `edit`.
fn edit_list(dir: &Path, edit: impl Fn(&str) -> String) {
    let path = dir.join("wheelsets.csv");
    let list = std::fs::read_to_string(&path).unwrap();
    let mut out = String::new();
    for (i, line) in list.lines().enumerate() {
        out += &if i == 0 { line.to_string() } else { edit(line) };
        out.push('\n');
    }
    assert_ne!(out, list);
    std::fs::write(path, out).unwrap();
}

/// A wheelset list that moves where trajectories stop — a larger largest
/// diameter (a looser flange-thickness minimum, EN 15313's kind), a
/// longer reach — goes on from the cached steps and equals a cold run; one
/// that stops them sooner recomputes them and equals a cold run too.
#[test]
fn a_list_that_moves_a_stop_goes_on_from_the_cache() {
    let dir = scratch("cache", "moved");
    let fleet = write_fleet(&dir);
    // Wheels from 1 002 mm may run to a thinner flange (the design is 1 000 mm).
    std::fs::write(
        dir.join("limits.toml"),
        "qr_min_mm = 10.3\nsh_max_mm = 28.5\ndiameter_allowance_mm = 20\n\
         [[sd_min]]\ndiameter_from_mm = 1002\nsd_mm = 32.0\n\
         [[sd_min]]\ndiameter_from_mm = 0\nsd_mm = 32.45\n",
    )
    .unwrap();
    let cache = dir.join("cache");
    let c = cache.to_str().unwrap();
    run(forecast(
        &fleet,
        &dir.join("first"),
        &["--quiet", "--cache-dir", c],
    ));
    let mut case = 0;
    let mut check = |edit: &dyn Fn(&str) -> String, read: usize, gone_on: usize, update: &str| {
        case += 1;
        edit_list(&dir, edit);
        let (warm, cold) = (
            dir.join(format!("warm{case}")),
            dir.join(format!("cold{case}")),
        );
        let with = ["--profile-update", update];
        let said = run(forecast(
            &fleet,
            &warm,
            &[&with[..], &["--cache-dir", c]].concat(),
        ));
        assert_eq!(
            (cached(&said), resumed(&said)),
            (read, gone_on),
            "case {case}: {said}"
        );
        run(forecast(
            &fleet,
            &cold,
            &[&with[..], &["--quiet", "--no-cache"]].concat(),
        ));
        same_tables(&cold, &warm);
    };
    // New wheels of 1 004 mm on R 300 m and the lubricated R 150 m: those
    // two trajectories stop at the thinner flange, further on.
    check(
        &|l| {
            if l.starts_with("A-new") || l.starts_with("C-new") {
                l.replace(",40000,1000,", ",40000,1004,")
            } else {
                l.to_string()
            }
        },
        1,
        2,
        "euler",
    );
    // Back to 1 000 mm: they stop sooner, and run again.
    check(
        &|l| l.replace(",40000,1004,", ",40000,1000,"),
        1,
        0,
        "euler",
    );
    // 100 km a year: the lubricated R 150 m trajectory (its limit some
    // 1 500 km on) stops at its riders' reach (250 + 200 km); the others
    // still stop at their limits, as cached.
    check(&|l| l.replacen(",40000,", ",100,", 1), 2, 0, "euler");
    // Its riders 150 km further on: it goes on from the cached steps.
    check(
        &|l| l.replace(",100,1000,250,", ",100,1000,400,"),
        2,
        1,
        "euler",
    );
    // The same under the trapezoidal update, whose last step was cut at the
    // reach by the step before's prediction: made again for the new reach.
    check(
        &|l| l.replace(",100,1000,400,", ",100,1000,300,"),
        0,
        0,
        "trapezoid",
    );
    check(
        &|l| l.replace(",100,1000,300,", ",100,1000,450,"),
        2,
        1,
        "trapezoid",
    );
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

/// The loop's stopping rule replayed over a finished trajectory's steps
/// (what the cache reads an entry by) stops it where it stopped, with its
/// forecast — at its limit, and where a critical-speed limit stops it
/// when the next step's contact model records the critical speed — and a
/// nearer stopping distance stops it at the first step that reaches it.
#[test]
fn the_replayed_stop_is_the_loops_own() {
    use railwear::backend::CpuBackend;
    use railwear::fleet::forecast::standard_track;
    use railwear::fleet::limits::Limit;
    use railwear::fleet::wear_loop::{Stop, WearLoop, advance};
    let (fleet, params) = fleet_data::r150(&scratch("cache", "replay"));
    let v = &fleet.vehicle_types[0].vehicle;
    let route = &fleet.routes[0].route;
    let track = standard_track().unwrap();
    let mut stability = params.clone();
    stability.limits.critical_speed_factor = Some(4.0);
    // The dry R 150 m stops at its qR limit; with the critical-speed limit
    // at 4 × the line speed, at that one first.
    for (params, by) in [(params, Limit::QrMin), (stability, Limit::CriticalSpeed)] {
        let wl = WearLoop::new(v, route, track.clone(), params).unwrap();
        let mut t = wl.trajectory().unwrap();
        while !t.done {
            advance(&mut [(&wl, &mut t)], &CpuBackend).unwrap();
        }
        assert!(t.failure.is_none());
        assert_eq!(t.forecast.as_ref().map(|f| f.limit), Some(by));
        let last = t.steps.len() - 1;
        let replay = wl.replay(&t.steps, t.limit_diameter_shift, t.max_distance);
        let at_limit = Stop {
            at: last,
            by_distance: false,
        };
        assert_eq!(replay.stop, Some(at_limit));
        assert_eq!(replay.end, t.forecast);
        if last >= 2 {
            let nearer = t.steps[1].distance;
            let replay = wl.replay(&t.steps, t.limit_diameter_shift, nearer);
            let at_distance = Stop {
                at: 1,
                by_distance: true,
            };
            assert_eq!(replay.stop, Some(at_distance), "{:?}", replay.end);
        }
    }
}
