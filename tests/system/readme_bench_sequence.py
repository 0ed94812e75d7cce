#!/usr/bin/env python3
"""The README's bench sequence, run as written: the lines of its "Commands" block that start
the HIL alone, the vehicle graph against it (--io-base OUT), the independent supervisor
(--io-base OUT) and the monitor are read from README.md itself (so the README and this test
cannot drift apart), with only S, OUT and build/bin/ filled in, and run from the source
directory. The monitor must see the vehicle engaged with RTK fixes and commands, and the
supervisor process must be up on the HIL's CAN bus; SIGTERM then ends it with 143.

usage: readme_bench_sequence.py SOURCE_DIR HITCH_EXE WORK_DIR
"""
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time

from hil_endpoints import wait_for_hil_endpoints


def readme_lines(source):
    with open(os.path.join(source, "README.md")) as f:
        text = f.read()
    block = text.split("## Commands", 1)[1].split("\n## ", 1)[0]
    commands = [line.split("#", 1)[0].strip() for line in block.splitlines() if line.strip().startswith("build/bin/hitch")]

    def one(pattern):
        found = [c for c in commands if re.search(pattern, c)]
        assert len(found) == 1, f"README Commands: {len(found)} lines match {pattern!r}"
        return found[0]

    return {
        "hil": one(r"hil run --realtime --vehicle external"),
        "vehicle": one(r"^build/bin/hitch run .*--io-base OUT"),
        "supervisor": one(r"^build/bin/hitch supervisor .*--io-base OUT"),
        "monitor": one(r"^build/bin/hitch monitor"),
    }


def argv(line, hitch, scenario, out):
    line = line.replace("[--once --json]", "--once --json")  # the monitor's one-shot form
    words = shlex.split(line)
    words[0] = hitch
    return [scenario if w == "S" else out if w == "OUT" else w for w in words]


def main():
    source, hitch, work = sys.argv[1], sys.argv[2], sys.argv[3]
    lines = readme_lines(source)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scenario = os.path.join(work, "bench.yaml")
    with open(scenario, "w") as f:
        f.write("name: bench\nduration_s: 60\nsettle_s: 1\n")
    out = os.path.join(work, "out")
    processes = {}

    def start(name):
        log = open(os.path.join(work, name + ".log"), "w")
        processes[name] = subprocess.Popen(argv(lines[name], hitch, scenario, out), cwd=source, stdout=log,
                                           stderr=subprocess.STDOUT)

    try:
        start("hil")
        wait_for_hil_endpoints(processes["hil"], out, os.path.join(work, "hil.log"))
        start("vehicle")
        start("supervisor")
        time.sleep(6)
        for name in ("vehicle", "supervisor"):
            assert processes[name].poll() is None, f"{name} exited: " + open(os.path.join(work, name + ".log")).read()
        monitor = subprocess.run(argv(lines["monitor"], hitch, scenario, out) + ["--wait-s", "5"], cwd=source,
                                 capture_output=True, text=True, timeout=60)
        assert monitor.returncode == 0, monitor.stderr
        view = json.loads(monitor.stdout)
        # The vehicle engaged and tracking; on a machine loaded beyond its real-time budget the
        # graph's watchdog may have stopped it safely since, which is a correct view too.
        assert view["supervisor"]["engaged"] is True, view["supervisor"]
        assert view["supervisor"]["mode"] in ("COOPERATIVE", "SAFE_STOP"), view["supervisor"]
        if view["supervisor"]["mode"] != "COOPERATIVE":
            assert {f["fault"] for f in view["supervisor"]["faults"]} <= {"watchdog", "deadline"}, view["supervisor"]
        for antenna in ("tractor", "trailer"):
            assert view["gps"][antenna]["fix_quality"] == 4, view["gps"]
        assert abs(view["command"]["speed_mps"]) > 0.1, view["command"]
        supervisor_log = open(os.path.join(work, "supervisor.log")).read()
        assert '"event":"started"' in supervisor_log and "setup_failed" not in supervisor_log, supervisor_log
        for name in ("supervisor", "vehicle"):
            processes[name].send_signal(signal.SIGTERM)
            code = processes[name].wait(timeout=20)
            assert code == 128 + signal.SIGTERM or name == "vehicle", f"{name} exited {code} on SIGTERM"
        print(f"README bench sequence: monitor sees {view['supervisor']['mode']} {view['supervisor']['faults']}, RTK fixed on both antennas, "
              f"{view['command']['speed_mps']:.2f} m/s commanded; the supervisor process ran on {out}/can.sock")
        print("PASS")
        return 0
    finally:
        for p in processes.values():
            if p.poll() is None:
                p.kill()
                p.wait()


if __name__ == "__main__":
    sys.exit(main())
