#!/usr/bin/env python3
"""`hitch run --record FILE` and `hitch replay FILE` on the vehicle graph as its own process:
the HIL alone in real time, the graph against it (--io-base) with --record, stopped by SIGTERM
as an operator stops it. The record must be kept whole (the run exits 143), and its replay must
find every replayed component identical, the supervisor among them; a truncated copy of the
record is refused with exit 2.

usage: vehicle_record_replay.py SOURCE_DIR HITCH_EXE WORK_DIR
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

from hil_endpoints import wait_for_hil_endpoints


def main():
    source, hitch, work = sys.argv[1], sys.argv[2], sys.argv[3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scenario = os.path.join(work, "bench.yaml")
    with open(scenario, "w") as f:
        f.write("name: bench\nduration_s: 60\nsettle_s: 1\n")
    out = os.path.join(work, "out")
    record = os.path.join(work, "vehicle.hlog")
    processes = {}

    def start(name, args):
        log = open(os.path.join(work, name + ".log"), "w")
        processes[name] = subprocess.Popen([hitch] + args, cwd=source, stdout=log, stderr=subprocess.STDOUT)

    try:
        start("hil", ["hil", "run", "--realtime", "--vehicle", "external", "--scenario", scenario, "--out", out])
        wait_for_hil_endpoints(processes["hil"], out, os.path.join(work, "hil.log"))
        start("vehicle", ["run", "--deployment", "deployments/hil-realtime.yaml", "--io-base", out, "--out",
                          os.path.join(work, "run"), "--record", record])
        time.sleep(8)
        assert processes["vehicle"].poll() is None, "hitch run exited: " + open(os.path.join(work, "vehicle.log")).read()
        processes["vehicle"].send_signal(signal.SIGTERM)
        code = processes["vehicle"].wait(timeout=30)
        assert code == 128 + signal.SIGTERM, f"hitch run exited {code} on SIGTERM"
        with open(os.path.join(work, "run", "run-summary.json")) as f:
            summary = json.load(f)
        assert summary["records_dropped"] == 0, summary
        size = os.path.getsize(record)
        assert size > 100_000, f"the record holds {size} bytes after 8 s"

        replay = subprocess.run([hitch, "replay", record], cwd=source, capture_output=True, text=True, timeout=300)
        assert replay.returncode == 0, f"replay exit {replay.returncode}\n{replay.stdout}\n{replay.stderr}"
        assert "identical" in replay.stdout, replay.stdout
        rows = {m.group(1): (int(m.group(2)), int(m.group(3)), int(m.group(4)), int(m.group(5)))
                for m in re.finditer(r"^(\S+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)$", replay.stdout, re.M)}
        # The supervisor steps every 10 ms tick: 8 s of engaged running gives hundreds of steps.
        steps, outputs, mismatches, unresolved = rows["supervisor"]
        assert steps > 300 and outputs > steps and mismatches == 0, rows["supervisor"]
        # Only a worker's release the signal landed in may be left unresolved, one per worker.
        assert all(row[3] <= 1 for row in rows.values()), rows
        for name in ("estimator", "reference", "lowlevel"):
            assert name in rows and rows[name][0] > 0 and rows[name][2] == 0, (name, rows.get(name))
        skipped = re.search(r"^not replayed.*$", replay.stdout, re.M)
        assert skipped and "tractor_gps" in skipped.group(0) and "actuators" in skipped.group(0), replay.stdout

        truncated = os.path.join(work, "truncated.hlog")
        with open(record, "rb") as f, open(truncated, "wb") as g:
            g.write(f.read(size // 2))
        cut = subprocess.run([hitch, "replay", truncated], cwd=source, capture_output=True, text=True, timeout=120)
        assert cut.returncode == 2 and cut.stderr.strip(), f"truncated record: exit {cut.returncode}\n{cut.stderr}"

        print(f"hitch run --record: {size} bytes after 8 s, exit 143 on SIGTERM; replay: supervisor {steps} steps, "
              f"{outputs} outputs, 0 mismatches; {len(rows)} components replayed; truncated: exit 2 ({cut.stderr.strip()})")
        print("PASS")
        return 0
    finally:
        for p in processes.values():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


if __name__ == "__main__":
    sys.exit(main())
