#!/usr/bin/env python3
"""`hitch hil inject` into a running `hitch hil run --realtime`: a bad fault is refused with exit 2
and its key (before and while the run goes on), a good one is taken (exit 0) and then is one of
the run's faults: in events.jsonl, judged in summary.json (detected by the GPS monitor, the
supervisor's response) like a scheduled one. Without a running HIL the CLI says so (exit 1).

usage: live_inject_test.py HITCH_EXE SCENARIO WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import time


def main():
    hitch, scenario_file, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scenario = os.path.join(work, "drive.yaml")
    with open(scenario_file) as f:
        text = f.read().replace("duration_s: 12", "duration_s: 14")
    with open(scenario, "w") as f:
        f.write(text)
    out = os.path.join(work, "out")

    def inject(*args):
        return subprocess.run([hitch, "hil", "inject", "--out", out, *args], capture_output=True, text=True, timeout=30)

    none = inject("gps_dropout", "antenna=tractor")
    assert none.returncode == 1 and "no real-time HIL runs on" in none.stderr, none
    hil = subprocess.Popen([hitch, "hil", "run", "--realtime", "--scenario", scenario, "--out", out, "--no-plots"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + 20
        while not os.path.isdir(os.path.join(out, "inject")):
            assert hil.poll() is None and time.monotonic() < deadline, "the HIL did not start"
            time.sleep(0.05)
        time.sleep(3)
        for args, expected in [(("gps_dropout", "antenna=nose"), "antenna: 'nose' is not one of"),
                               (("meteor_strike",), "kind: 'meteor_strike' is not one of"),
                               (("gps_dropout", "antenna=tractor", "at_s=1"), "at_s: set by the HIL"),
                               (("solver_overrun", "antenna=tractor"), "antenna: not a field of solver_overrun"),
                               (("can_loss", "message=NoSuchMessage"), "message: 'NoSuchMessage' is not one of")]:
            r = inject(*args)
            assert r.returncode == 2 and expected in r.stderr, (args, r.returncode, r.stderr)
        taken = inject("gps_dropout", "antenna=tractor", "duration_s=3")
        assert taken.returncode == 0 and "injected {kind: gps_dropout" in taken.stdout, taken
        output, _ = hil.communicate(timeout=60)
        assert hil.returncode == 0, output
    finally:
        if hil.poll() is None:
            hil.kill()
            hil.wait()
    summary = json.load(open(os.path.join(out, "summary.json")))
    faults = summary["faults"]
    assert len(faults) == 1, faults
    f = faults[0]
    assert f["kind"] == "gps_dropout" and f["injected"] and 3.0 < f["at_s"] < 6.0, f
    assert f["detected_by"] == "gps_monitor" and not f["missed"], f
    assert f["response"] in ("DECENTRALIZED", "SAFE_STOP"), f
    events = [json.loads(l) for l in open(os.path.join(out, "events.jsonl"))]
    assert any(e["event"] == "fault_start" and e["kind"] == "gps_dropout" and e["t_s"] == f["at_s"] for e in events), events
    assert not os.path.exists(os.path.join(out, "inject")), "the inbox is removed when the run ends"
    print(f"live injection: gps_dropout at {f['at_s']} s detected by {f['detected_by']} after {f['latency_s']:.3f} s, "
          f"response {f['response']}")
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
