//! Checkpoint and resume: the test fleet's forecast started as a child
//! process with `--state-dir`, killed with SIGKILL after its first wear
//! step, then resumed with `--resume`, writes the tables of an
//! uninterrupted run, value for value; while it runs, every checkpoint
//! file under a final name decodes whole; a run of other parameters, or a
//! fresh run into a used folder, is refused. Every run has two members
//! per trajectory (`--members 2`), so the members' checkpoints are tested too.

use railwear::export::forecast::ALL;
use railwear::fleet::checkpoint::verify;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

mod fleet_data;
use fleet_data::{scratch, write_fleet};

const BIN: &str = env!("CARGO_BIN_EXE_railwear");

fn forecast(fleet: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args([
        "forecast",
        "--backend",
        "cpu",
        "--members",
        "2",
        "--no-cache",
        "--fleet",
    ])
    .arg(fleet)
    .arg("--output-dir")
    .arg(out)
    .args(extra);
    c
}

fn table(dir: &Path, schema: &'static railwear::export::TableSchema) -> railwear::export::Table {
    let path = dir.join(format!("{}.parquet", schema.name));
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    railwear::export::parquet::read(bytes, schema, &path.display().to_string())
        .unwrap()
        .0
}

/// Every state file found complete, and how many state.cbor files there are.
fn states(dir: &Path) -> usize {
    verify(dir).unwrap_or_else(|e| panic!("a partial checkpoint file: {e}"));
    std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter(|e| e.path().join("state.cbor").exists())
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn killed_and_resumed_equals_uninterrupted() {
    let dir = scratch("resume", "kill");
    let fleet = write_fleet(&dir);
    let whole = dir.join("whole");
    assert!(
        forecast(&fleet, &whole, &["--quiet"])
            .status()
            .unwrap()
            .success()
    );

    let (state, out) = (dir.join("state"), dir.join("out"));
    let s = state.to_str().unwrap();
    let mut child = forecast(&fleet, &out, &["--quiet", "--state-dir", s])
        .spawn()
        .unwrap();
    let started = Instant::now();
    let mut polls = 0;
    loop {
        polls += 1;
        if state.exists() && states(&state) > 0 {
            break;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before its first checkpoint"
        );
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "no checkpoint in 5 minutes"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert!(!status.success(), "the run finished before it was killed");
    println!(
        "killed after {polls} polls, {:.1} s",
        started.elapsed().as_secs_f64()
    );
    assert!(states(&state) > 0);
    assert!(
        !out.join("wheelsets.parquet").exists(),
        "killed before its exports"
    );

    // A fresh run into the used folder, and a resume with other parameters, are refused.
    let o = forecast(&fleet, &out, &["--quiet", "--state-dir", s])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("--resume"), "{e}");
    let o = forecast(
        &fleet,
        &out,
        &[
            "--quiet",
            "--state-dir",
            s,
            "--resume",
            "--max-step-mm",
            "0.2",
        ],
    )
    .output()
    .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("parameters"), "{e}");

    // Resumed: the uninterrupted run's tables, while every checkpoint stays whole.
    let mut resume = forecast(&fleet, &out, &["--state-dir", s, "--resume"]);
    let mut child = resume.stdout(std::process::Stdio::piped()).spawn().unwrap();
    while child.try_wait().unwrap().is_none() {
        states(&state);
        std::thread::sleep(Duration::from_millis(5));
    }
    let said = child.wait_with_output().unwrap();
    assert!(said.status.success());
    let said = String::from_utf8_lossy(&said.stdout);
    // It went on from the checkpoints, not from the start.
    let restored = said
        .lines()
        .find(|l| l.starts_with("resumed from"))
        .unwrap_or_else(|| panic!("no resume line: {said}"));
    assert!(!restored.contains(": 0 trajectories"), "{restored}");
    for schema in ALL {
        let (a, b) = (table(&whole, schema), table(&out, schema));
        assert!(!a.is_empty(), "{}", schema.name);
        assert!(a == b, "{}: the resumed run differs", schema.name);
    }
}
