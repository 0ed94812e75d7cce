#!/usr/bin/env python3
"""suite_campaign_check.py HITCH SPEC: runs the scenario suite's campaign (hil/campaigns/suite.yaml)
in lockstep and checks that every run of every plant and controller set completed safely, that
the dynamic plant was the one used where the grid says so (only it feels the cross slope and the
trailer's load, and the load reaches the tractor through the drawbar), and that campaign.md holds
the suite's table with one row per combination."""
import json
import subprocess
import sys
import tempfile

RUNS = 66  # 11 scenarios x 2 plants x 3 controller sets


def main():
    hitch, spec = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as out:
        done = subprocess.run([hitch, "campaign", "run", "--spec", spec, "--out", out, "--jobs", "2"],
                              capture_output=True, text=True)
        if done.returncode != 0:
            print(f"hitch campaign run exited {done.returncode}:\n{done.stderr}")
            return 1
        campaign = json.load(open(f"{out}/campaign.json"))
        runs = campaign["runs"]
        problems = []
        if campaign["runs_planned"] != RUNS or len(runs) != RUNS:
            problems.append(f"{len(runs)} runs of {campaign['runs_planned']} planned, expected {RUNS}")
        for run in runs:
            if not run["completed"] or run["unsafe"]:
                problems.append(f"run {run['index']} {run['grid_point']}: completed {run['completed']}, unsafe {run['unsafe']}")
        seeds = {run["seed"] for run in runs}
        if len(seeds) != 1:
            problems.append(f"common seeds expected, the runs have {len(seeds)} seeds")

        def trailer_straight(model):
            values = [r["summary"]["tracking"]["trailer"]["straight"]["mean_m"] for r in runs
                      if r["grid_point"]["base"].endswith("cross-slope-10.yaml")
                      and r["grid_point"]["scenario.plant.model"] == model and r["summary"]]
            return sum(values) / len(values) if values else float("nan")

        kinematic, dynamic = trailer_straight("kinematic"), trailer_straight("dynamic")
        if not dynamic > 2.0 * kinematic:
            problems.append(f"cross slope: trailer straights {dynamic:.3f} m on the dynamic plant, {kinematic:.3f} m on "
                            "the kinematic one; the slope acts only on the dynamic plant")
        # The loaded trailer (paper-3-loaded.yaml) is paper-3 with masses only the dynamic plant has:
        # on the kinematic plant the same runs, bit for bit; on the dynamic one the drawbar's push
        # costs the tractor on the curves (3.6 -> 6.1 cm with the decentralized set).
        def tractor_curves(base, model):
            return {r["grid_point"]["scenario.controller"]: r["summary"]["tracking"]["tractor"]["curve"]["mean_m"]
                    for r in runs if r["grid_point"]["base"].endswith(f"/{base}.yaml")
                    and r["grid_point"]["scenario.plant.model"] == model and r["summary"]}

        if tractor_curves("paper-3-loaded", "kinematic") != tractor_curves("paper-3", "kinematic"):
            problems.append(f"loaded trailer on the kinematic plant: tractor curves {tractor_curves('paper-3-loaded', 'kinematic')}"
                            f" m against paper-3's {tractor_curves('paper-3', 'kinematic')} m; the load acts only on the dynamic plant")
        loaded, light = tractor_curves("paper-3-loaded", "dynamic"), tractor_curves("paper-3", "dynamic")
        if not loaded or any(not loaded[c] > 1.3 * light.get(c, float("inf")) for c in loaded):
            problems.append(f"loaded trailer on the dynamic plant: tractor curves {loaded} m against paper-3's {light} m; "
                            "the trailer's load should reach the tractor through the drawbar")
        markdown = open(f"{out}/campaign.md").read()
        table = markdown.split("## Tracking per combination")[-1]
        rows = [line for line in table.splitlines() if line.startswith("| ") and ("kinematic" in line or "dynamic" in line)]
        if "## Tracking per combination" not in markdown or len(rows) != RUNS:
            problems.append(f"campaign.md's suite table has {len(rows)} rows, expected {RUNS}")
        for p in problems:
            print(p)
        if not problems:
            print(f"{RUNS} runs safe; cross slope trailer straights {100 * kinematic:.1f} cm kinematic, {100 * dynamic:.1f} cm dynamic")
        return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
