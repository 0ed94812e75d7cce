#!/usr/bin/env python3
"""plant_reduction_check.py HITCH KINEMATIC DYNAMIC LIMIT_M: runs both scenarios through
`hitch hil run` (lockstep, the whole stack in the loop, same seed) and checks that the true
positions of both antennas (trace.csv's true_ columns) stay within LIMIT_M of each other at every
common sample: the dynamic plant reduces to the kinematic one with slips."""
import csv
import math
import subprocess
import sys
import tempfile


def trace(hitch, scenario, out):
    done = subprocess.run([hitch, "hil", "run", "--scenario", scenario, "--out", out, "--no-plots"],
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"hitch hil run {scenario} exited {done.returncode}: {done.stderr}")
    return {row["t_s"]: row for row in csv.DictReader(open(f"{out}/trace.csv"))}


def main():
    hitch, kinematic_file, dynamic_file, limit_m = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
    with tempfile.TemporaryDirectory() as out:
        kinematic = trace(hitch, kinematic_file, f"{out}/kinematic")
        dynamic = trace(hitch, dynamic_file, f"{out}/dynamic")
    common = [t for t in kinematic if t in dynamic]
    worst = {"tractor": 0.0, "trailer": 0.0}
    for t in common:
        k, d = kinematic[t], dynamic[t]
        for body, suffix in (("tractor", "t"), ("trailer", "i")):
            gap = math.hypot(float(k[f"true_x_{suffix}_m"]) - float(d[f"true_x_{suffix}_m"]),
                             float(k[f"true_y_{suffix}_m"]) - float(d[f"true_y_{suffix}_m"]))
            worst[body] = max(worst[body], gap)
    print(f"{len(common)} samples; largest gap tractor {1000 * worst['tractor']:.1f} mm, "
          f"trailer {1000 * worst['trailer']:.1f} mm (limit {1000 * limit_m:.0f} mm)")
    if len(common) < 1000:
        print("too few common samples: a run ended early")
        return 1
    return 0 if max(worst.values()) < limit_m else 1


if __name__ == "__main__":
    sys.exit(main())
