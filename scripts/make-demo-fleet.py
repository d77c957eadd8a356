#!/usr/bin/env python3
"""Writes the built-in demo fleet's wheelset list and measured profiles.

    python3 scripts/make-demo-fleet.py [--railwear target/release/railwear] [--profiles]
    python3 scripts/make-demo-fleet.py --copies 10 --out /tmp/big/wheelsets.csv   # 10 200 wheelsets

- datasets/fleet/wheelsets.csv: the vehicles of each type on their route
  (see datasets/fleet/demo.toml), every axle a row; annual distance per
  vehicle, diameter and distance since reprofiling per wheelset, drawn
  from a fixed seed so that the file is the same on every run. A few
  wheelsets carry measured Sd/Sh/qR, a few a measured profile pair.
- with --profiles, datasets/fleet/profiles/*.csv: worn profiles made by
  the engine itself (`railwear wear --profiles-out`, the vehicle's mean
  wear on its route) at the distances below, rounded to 0.001 mm as a
  wheel-profile gauge writes them. They stand in for measurements.
"""

import argparse
import csv
import os
import random
import shutil
import subprocess
import tempfile

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "datasets", "fleet")

# type: (vehicle, route, vehicles, axles, nominal diameter mm, annual km mean, sd,
#        km since reprofiling up to)
TYPES = {
    "wagon": ("two-axle-wagon", "mainline", 250, 2, 1000.0, 60000, 8000, 300000),
    "y25": ("y25-no-swing-bolster-loaded", "mining", 45, 4, 920.0, 50000, 6000, 15000),
    "y25-swing": ("y25-swing-bolster-loaded", "mountain", 45, 4, 920.0, 60000, 8000, 40000),
    "lrv": ("light-rail-motor-car", "metro", 40, 4, 860.0, 80000, 6000, 60000),
}

# Measured profile pairs: file stem -> (vehicle, route, distance km).
PROFILES = {
    "wagon-100k": ("two-axle-wagon", "mainline", 100000),
    "wagon-200k": ("two-axle-wagon", "mainline", 200000),
    "lrv-50k": ("light-rail-motor-car", "metro", 50000),
    "y25-6k": ("y25-no-swing-bolster-loaded", "mining", 6000),
}
# Which wheelset carries which pair.
PROFILE_WHEELSETS = {
    "WAG-0007-1": "wagon-100k",
    "WAG-0042-2": "wagon-200k",
    "LRV-0003-1": "lrv-50k",
    "Y25-0011-1": "y25-6k",
}
# Share of the other wheelsets with measured Sd, Sh, qR.
GAUGED = 0.02


def make_profiles(railwear):
    os.makedirs(os.path.join(OUT, "profiles"), exist_ok=True)
    for stem, (vehicle, route, km) in PROFILES.items():
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run(
                [railwear, "wear", "--vehicle", vehicle, "--route", route,
                 "--max-km", str(km), "--backend", "cpu", "--profiles-out", tmp],
                check=True, stdout=subprocess.DEVNULL)
            last = sorted(f for f in os.listdir(tmp) if f.endswith("_left.csv"))[-1]
            for side in ("left", "right"):
                src = os.path.join(tmp, last.replace("_left", "_" + side))
                dst = os.path.join(OUT, "profiles", f"{stem}-{side}.csv")
                with open(src) as f, open(dst, "w") as g:
                    g.write(f"# {vehicle} on {route}, {side} wheel, worn {km} km by railwear "
                            f"(scripts/make-demo-fleet.py); y_mm,z_mm\n")
                    for row in csv.reader(l for l in f if not l.startswith("#")):
                        try:
                            y, z = float(row[0]), float(row[1])
                        except ValueError:
                            continue
                        g.write(f"{y:.3f},{z:.3f}\n")


def make_wheelsets(copies=1, out=None):
    rng = random.Random(20270101)
    rows = []
    for name, (_, route, vehicles, axles, nominal, annual, sd, since_max) in TYPES.items():
        vehicles *= copies
        prefix = {"wagon": "WAG", "y25": "Y25", "y25-swing": "Y25S", "lrv": "LRV"}[name]
        for v in range(1, vehicles + 1):
            vehicle_id = f"{prefix}-{v:04d}"
            km = max(5000.0, rng.gauss(annual, sd))
            # The wheelsets of one vehicle are turned together, most of the time.
            since = rng.uniform(0.0, since_max)
            for a in range(1, axles + 1):
                wid = f"{vehicle_id}-{a}"
                own_since = since if rng.random() < 0.8 else rng.uniform(0.0, since_max)
                row = {
                    "wheelset_id": wid,
                    "vehicle_id": vehicle_id,
                    "vehicle_type": name,
                    "axle_position": a,
                    "route": route,
                    "annual_km": round(km),
                    "diameter_mm": round(nominal - rng.uniform(0.0, 60.0), 1),
                    "km_since_reprofiling": round(own_since),
                    "profile_file": "",
                    "right_profile_file": "",
                    "sd_mm": "",
                    "sh_mm": "",
                    "qr_mm": "",
                }
                if wid in PROFILE_WHEELSETS:
                    stem = PROFILE_WHEELSETS[wid]
                    row["profile_file"] = f"profiles/{stem}-left.csv"
                    row["right_profile_file"] = f"profiles/{stem}-right.csv"
                elif rng.random() < GAUGED:
                    # A gauge reading of a wheel part-way worn.
                    row["sd_mm"] = round(rng.uniform(29.5, 32.4), 2)
                    row["sh_mm"] = round(rng.uniform(28.0, 29.0), 2)
                    row["qr_mm"] = round(rng.uniform(8.0, 10.7), 2)
                rows.append(row)
    with open(out or os.path.join(OUT, "wheelsets.csv"), "w", newline="") as f:
        f.write("# The demo fleet's wheelsets (scripts/make-demo-fleet.py, seed 20270101)\n")
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    print(f"{len(rows)} wheelsets")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--railwear", default=os.path.join(ROOT, "target", "release", "railwear"))
    p.add_argument("--profiles", action="store_true", help="regenerate the measured profiles too")
    p.add_argument("--copies", type=int, default=1,
                   help="a fleet this many times the demo's vehicles (a full-size fleet to time)")
    p.add_argument("--out", help="write the list here instead of datasets/fleet/wheelsets.csv")
    a = p.parse_args()
    if a.profiles:
        if not shutil.which(a.railwear) and not os.path.exists(a.railwear):
            raise SystemExit(f"{a.railwear} not found: cargo build --release first")
        make_profiles(a.railwear)
    make_wheelsets(a.copies, a.out)


if __name__ == "__main__":
    main()
