#!/usr/bin/env python3
"""Writes the demo fleet's synthetic measurement history, from known factors.

    cargo run --release -- forecast --output-dir /tmp/demo
    python3 scripts/make-demo-measurements.py --forecast /tmp/demo

reads the forecast's `wheelsets.parquet` and `evolution.parquet` (pyarrow)
and writes

- datasets/fleet/measurements.csv: inspections of a share of the fleet's
  wheelsets (`--share`, 0.3) over their current cycle and two before it,
  four a cycle at set shares of it (each drawn within its quarter), the
  current cycle's up to the wheelset's distance since reprofiling. A
  wheelset's wear is its group trajectory's (member 0) at k·x, k its true
  factor; a row gives the wheel whose flange wears (the thinner Sd at the
  trajectory's end), as a gauge record for the limits does; the gauges get Gaussian noise, Sd
  and Sh 0.2 mm, qR 0.3 mm, rounded to 0.01 mm as a gauge writes them.
  Distances are km since reprofiling (a falling distance starts a new
  cycle); dates run back from the fleet's start at the wheelset's annual
  distance, so none is later than the start.
- datasets/fleet/measurements-truth.csv: the true factors — per group
  k_g = exp(N(0, 0.3)) (the published ±40–60 % scatter of wear
  coefficients), per wheelset k_i = k_g·exp(N(0, 0.15)) — which
  `railwear calibrate` should recover.

Everything is drawn from a fixed seed (`--seed`), so the files are the
same on every run of the same forecast.
"""

import argparse
import csv
import datetime
import math
import os
import random

import pyarrow.parquet as pq

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "datasets", "fleet")

GROUP_LN_SD = 0.3
WHEELSET_LN_SD = 0.15
NOISE_MM = {"sd": 0.2, "sh": 0.2, "qr": 0.3}
PER_CYCLE = 4
PAST_CYCLES = 2


def group_of(trajectory_id):
    """The group trajectory `TYPE/ROUTE/axleP` of a trajectory id (a
    measured start adds `/WHEELSET`)."""
    return "/".join(trajectory_id.split("/")[:3])


def trajectories(evolution):
    """Member 0's steps of every design-start trajectory: id -> list of
    (km, {left: (sd, sh, qr), right: ...})."""
    t = pq.read_table(evolution).to_pylist()
    out = {}
    for r in t:
        if r["member"] != 0 or r["start"] != "design":
            continue
        out.setdefault(r["trajectory_id"], []).append(
            (
                r["km"],
                {
                    side: (r[f"{side}_sd_mm"], r[f"{side}_sh_mm"], r[f"{side}_qr_mm"])
                    for side in ("left", "right")
                },
            )
        )
    for steps in out.values():
        steps.sort(key=lambda s: s[0])
    return out


def gauges_at(steps, side, km):
    """The gauges of wheel `side` at `km`, linear between steps."""
    for (a, ga), (b, gb) in zip(steps, steps[1:]):
        if km <= b:
            u = (km - a) / (b - a) if b > a else 1.0
            return tuple(x + u * (y - x) for x, y in zip(ga[side], gb[side]))
    return steps[-1][1][side]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--forecast", required=True, help="a forecast's output folder")
    p.add_argument("--start", default="2027-01-01", help="the fleet's start date")
    p.add_argument("--share", type=float, default=0.3)
    p.add_argument("--seed", type=int, default=20241224)
    p.add_argument("--out", default=os.path.join(OUT, "measurements.csv"))
    p.add_argument("--truth", default=os.path.join(OUT, "measurements-truth.csv"))
    a = p.parse_args()
    rng = random.Random(a.seed)
    start = datetime.date.fromisoformat(a.start)
    steps = trajectories(os.path.join(a.forecast, "evolution.parquet"))
    wheelsets = pq.read_table(os.path.join(a.forecast, "wheelsets.parquet")).to_pylist()
    group_k = {g: math.exp(rng.gauss(0.0, GROUP_LN_SD)) for g in sorted(steps)}
    rows, truth = [], [("level", "id", "true_factor")]
    truth += [("group", g, f"{k:.4f}") for g, k in sorted(group_k.items())]
    for w in wheelsets:
        if rng.random() >= a.share:
            continue
        g = group_of(w["trajectory_id"])
        if g not in steps:
            continue
        k = group_k[g] * math.exp(rng.gauss(0.0, WHEELSET_LN_SD))
        truth.append(("wheelset", w["wheelset_id"], f"{k:.4f}"))
        traj = steps[g]
        side = min(("left", "right"), key=lambda s: traj[-1][1][s][0])
        # A cycle's length: the trajectory's end (its limit) at k, 95 % of it.
        cycle = 0.95 * traj[-1][0] / k
        annual = w["annual_km"]
        since = min(w["position_km"], cycle)
        # Cycles from the oldest: two whole ones, then the current one to `since`.
        spans = [cycle] * PAST_CYCLES + [since]
        back = since + PAST_CYCLES * cycle
        for n, span in enumerate(spans):
            whole = cycle if n < PAST_CYCLES else since
            for j in range(PER_CYCLE):
                x = cycle * (j + rng.uniform(0.1, 0.9)) / PER_CYCLE
                if x > whole:
                    break
                run_before = sum(spans[:n]) + x
                date = start - datetime.timedelta(days=round((back - run_before) / annual * 365.25))
                if date > start:
                    continue
                g3 = gauges_at(traj, side, k * x)
                m = [v + rng.gauss(0.0, NOISE_MM[name]) for v, name in zip(g3, ("sd", "sh", "qr"))]
                rows.append((w["wheelset_id"], date.isoformat(), f"{x:.1f}", *(f"{v:.2f}" for v in m)))
    rows.sort(key=lambda r: (r[0], r[1]))
    with open(a.out, "w", newline="") as f:
        f.write(f"# The demo fleet's synthetic measurement history (scripts/make-demo-measurements.py, seed {a.seed})\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["wheelset_id", "date", "km_since_reprofiling", "sd_mm", "sh_mm", "qr_mm"])
        w.writerows(rows)
    with open(a.truth, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(truth)
    print(f"{len(rows)} inspections of {len(truth) - 1 - len(group_k)} wheelsets in {len(group_k)} groups: {a.out}")


if __name__ == "__main__":
    main()
