#!/usr/bin/env python3
"""suite_campaign_check.py HITCH SPEC: runs the scenario suite's campaign (hil/campaigns/suite.yaml)
in lockstep and checks that every run of every plant and controller set completed safely, that
the dynamic plant was the one used where the grid says so (only it feels the cross slope), and
that campaign.md holds the suite's table with one row per combination."""
import json
import subprocess
import sys
import tempfile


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
        if campaign["runs_planned"] != 60 or len(runs) != 60:
            problems.append(f"{len(runs)} runs of {campaign['runs_planned']} planned, expected 60")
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
        markdown = open(f"{out}/campaign.md").read()
        table = markdown.split("## Tracking per combination")[-1]
        rows = [line for line in table.splitlines() if line.startswith("| ") and ("kinematic" in line or "dynamic" in line)]
        if "## Tracking per combination" not in markdown or len(rows) != 60:
            problems.append(f"campaign.md's suite table has {len(rows)} rows, expected 60")
        for p in problems:
            print(p)
        if not problems:
            print(f"60 runs safe; cross slope trailer straights {100 * kinematic:.1f} cm kinematic, {100 * dynamic:.1f} cm dynamic")
        return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
