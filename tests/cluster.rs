//! Sharding on a cluster: shards 1/3, 2/3 and 3/3 of the test fleet's
//! forecast, merged, equal the unsharded run row for row and value for
//! value (the rails too, summed from the shards' shares); the partitions
//! read as one table in pyarrow; `cluster/shard.sh` takes its shard from
//! a Slurm job array and from a Kubernetes Indexed Job; the merge refuses
//! a missing shard and another fleet's partitions.

use std::path::{Path, PathBuf};
use std::process::Command;

mod fleet_data;
use fleet_data::{read_table as read, same_tables, scratch, write_fleet};

const BIN: &str = env!("CARGO_BIN_EXE_railwear");

/// Runs `railwear ARGS`, which must succeed.
fn railwear(args: &[&str]) -> String {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "railwear {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The test fleet, its unsharded forecast in `DIR/whole`, on the CPU.
fn whole(dir: &Path) -> (PathBuf, PathBuf) {
    let fleet = write_fleet(dir);
    let whole = dir.join("whole");
    railwear(&[
        "forecast",
        "--no-cache",
        "--fleet",
        fleet.to_str().unwrap(),
        "--backend",
        "cpu",
        "--quiet",
        "--output-dir",
        whole.to_str().unwrap(),
    ]);
    (fleet, whole)
}

#[test]
fn three_shards_merged_equal_the_unsharded_run() {
    let dir = scratch("cluster", "merge");
    let (fleet, whole) = whole(&dir);
    let f = fleet.to_str().unwrap();
    // Each shard in its own folder (machines without a shared file system).
    let shards: Vec<PathBuf> = (1..=3).map(|k| dir.join(format!("s{k}"))).collect();
    for (k, out) in shards.iter().enumerate() {
        let shard = format!("{}/3", k + 1);
        let o = out.to_str().unwrap();
        railwear(&[
            "forecast",
            "--no-cache",
            "--fleet",
            f,
            "--backend",
            "cpu",
            "--quiet",
            "--shard",
            &shard,
            "--output-dir",
            o,
        ]);
        // The three group trajectories go one to each shard (equal costs).
        let evolution = read(
            &out.join(format!("evolution/shard={}/part.parquet", k + 1)),
            &railwear::export::forecast::EVOLUTION,
        );
        assert!(!evolution.is_empty(), "shard {shard} ran no trajectory");
        assert!(!out.join("rails").exists(), "a shard wrote rails");
    }
    let merged = dir.join("merged");
    let mut args = vec![
        "merge",
        "--fleet",
        f,
        "--output-dir",
        merged.to_str().unwrap(),
    ];
    args.extend(shards.iter().map(|p| p.to_str().unwrap()));
    let said = railwear(&args);
    assert!(said.contains("merged 3 shards"), "{said}");
    same_tables(&whole, &merged);

    // A missing shard, and partitions of another fleet, are refused by name.
    let out = Command::new(BIN)
        .args(["merge", "--fleet", f, "--output-dir"])
        .arg(dir.join("partial"))
        .args([&shards[0], &shards[2]])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("shards 2 of 3 missing"),
        "{e}"
    );
    let out = Command::new(BIN)
        .args(["merge", "--output-dir"])
        .arg(dir.join("demo"))
        .args(&shards)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("other inputs"), "{e}");
}

/// `cluster/shard.sh` as a Slurm array task (SLURM_ARRAY_TASK_ID 1…3) and
/// as a Kubernetes Indexed Job pod (JOB_COMPLETION_INDEX 0…2), all shards
/// into one shared folder: merged, the unsharded run; the shared folder
/// reads in pyarrow as one Hive-partitioned dataset per table.
#[test]
fn slurm_and_kubernetes_shards() {
    let dir = scratch("cluster", "schedulers");
    let (fleet, whole) = whole(&dir);
    let f = fleet.to_str().unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("cluster/shard.sh");
    for (scheduler, vars) in [
        (
            "slurm",
            [("SLURM_ARRAY_TASK_ID", 1), ("SLURM_ARRAY_TASK_COUNT", 3)],
        ),
        (
            "kubernetes",
            [("JOB_COMPLETION_INDEX", 0), ("RAILWEAR_SHARDS", 3)],
        ),
    ] {
        let shared = dir.join(scheduler);
        for k in 0..3 {
            let out = Command::new("sh")
                .arg(&script)
                .args(["--fleet", f, "--backend", "cpu"])
                .env("RAILWEAR", BIN)
                .env("RAILWEAR_OUT", &shared)
                .env(vars[0].0, (vars[0].1 + k).to_string())
                .env(vars[1].0, vars[1].1.to_string())
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{scheduler} shard {k}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let merged = dir.join(format!("{scheduler}-merged"));
        railwear(&[
            "merge",
            shared.to_str().unwrap(),
            "--fleet",
            f,
            "--output-dir",
            merged.to_str().unwrap(),
        ]);
        same_tables(&whole, &merged);
    }
    // The job files run the script with the shard count they declare.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("cluster");
    let sbatch = std::fs::read_to_string(root.join("forecast.sbatch")).unwrap();
    assert!(sbatch.contains("#SBATCH --array=1-8") && sbatch.contains("shard.sh"));
    let job = std::fs::read_to_string(root.join("indexed-job.yaml")).unwrap();
    assert!(
        job.contains("completionMode: Indexed")
            && job.contains("completions: 8")
            && job.contains("value: \"8\"")
            && job.contains("shard.sh")
    );
    // pyarrow reads the shared folder's partitions as one table per name.
    if Command::new("python3")
        .args(["-c", "import pyarrow"])
        .output()
        .map_or(true, |o| !o.status.success())
    {
        println!("pyarrow is not installed: the dataset read is skipped (CI installs it)");
        return;
    }
    let script = r#"
import sys, pyarrow.parquet as pq
shared, whole = sys.argv[1], sys.argv[2]
for name in ["wheelsets", "plan", "evolution", "profiles", "rail_shares"]:
    t = pq.read_table(f"{shared}/{name}")
    assert sorted(set(t.column("shard").to_pylist())) == [1, 2, 3], name
    if name != "rail_shares":
        assert t.num_rows == pq.read_table(f"{whole}/{name}.parquet").num_rows, name
print("ok")
"#;
    let out = Command::new("python3")
        .args(["-c", script])
        .arg(dir.join("slurm"))
        .arg(&whole)
        .output()
        .unwrap();
    assert!(
        out.status.success() && String::from_utf8_lossy(&out.stdout).contains("ok"),
        "pyarrow: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
