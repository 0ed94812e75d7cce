#!/usr/bin/python3
"""SIGINT and SIGTERM sent to a running `hitch hil run`, as a terminal or a service manager sends
them, in each mode: lockstep, --realtime with the vehicle in the process, and --realtime with an
external vehicle. Each must stop at its next tick, exit 128 + the first signal (130, 143), write
summary.json with "interrupted": true and the figures so far (valid against the schema, its trace
digest that of trace.csv, the trace up to sim_time_s), events.jsonl as whole JSON lines, the CAN
and NMEA logs, and leave neither can.sock nor the gps-* links in OUT. A second signal while it
winds down changes nothing.

Usage: hil_run_signals.py HITCH SOURCE_DIR WORK_DIR
"""
import csv
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import jsonschema

HITCH, SOURCE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
SCHEMA = json.load(open(os.path.join(SOURCE, "schemas", "summary.schema.json")))
# A drive that outlasts every signal below: the paper's path at 1 m/s for up to an hour of
# simulated time (lockstep covers it in about a minute), or 12 s on the wall clock.
LONG_SCENARIO = os.path.join(WORK, "long.yaml")
REALTIME_SCENARIO = os.path.join(SOURCE, "tests", "system", "data", "short-drive.yaml")


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def wait_for(predicate, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    fail(f"timed out waiting for {what}")


def run_and_signal(name, args, signals, want_exit, ready):
    """Starts `hitch hil run ARGS`, waits until ready(out, stdout_path) holds, sends the signals back
    to back and returns the out folder once the process exited with want_exit."""
    out = os.path.join(WORK, name)
    shutil.rmtree(out, ignore_errors=True)
    stdout_path = os.path.join(WORK, name + ".out")
    stderr_path = os.path.join(WORK, name + ".err")
    with open(stdout_path, "w") as so, open(stderr_path, "w") as se:
        child = subprocess.Popen([HITCH, "hil", "run", "--out", out, "--no-plots"] + args, stdout=so, stderr=se)
    try:
        deadline = time.monotonic() + 60
        while not ready(out, stdout_path):
            if child.poll() is not None:
                fail(f"{name} exited {child.returncode} before the signal: {open(stderr_path).read()}")
            if time.monotonic() > deadline:
                fail(f"{name} never became ready")
            time.sleep(0.05)
        for s in signals:
            child.send_signal(s)
        try:
            code = child.wait(timeout=20)
        except subprocess.TimeoutExpired:
            fail(f"{name} still running 20 s after {signals}")
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    if code != want_exit:
        fail(f"{name}: exit {code}, want {want_exit}: {open(stderr_path).read()}")
    print(f"{name} after {' '.join(signal.Signals(s).name for s in signals)}: exit {code}")
    return out


def check_outputs(name, out, duration_s, vehicle=True):
    for leftover in ("can.sock", "gps-tractor", "gps-trailer"):
        if os.path.lexists(os.path.join(out, leftover)):
            fail(f"{name}: {leftover} left in {out}")
    summary_path = os.path.join(out, "summary.json")
    if not os.path.exists(summary_path):
        fail(f"{name}: no summary.json")
    summary = json.load(open(summary_path))
    errors = [e.message for e in jsonschema.Draft202012Validator(SCHEMA).iter_errors(summary)]
    if errors:
        fail(f"{name}: summary.json against the schema: {errors}")
    if summary.get("interrupted") is not True or summary["completed"] is not False:
        fail(f"{name}: interrupted {summary.get('interrupted')}, completed {summary['completed']}")
    if not summary["safety"]["unsafe"] or not any("interrupted" in r for r in summary["safety"]["reasons"]):
        fail(f"{name}: safety does not say the run was interrupted: {summary['safety']['reasons']}")
    sim_time_s = summary["sim_time_s"]
    if not 0.0 < sim_time_s < duration_s:
        fail(f"{name}: sim_time_s {sim_time_s} not within (0, {duration_s})")
    trace_path = os.path.join(out, "trace.csv")
    if hashlib.sha256(open(trace_path, "rb").read()).hexdigest() != summary["trace_sha256"]:
        fail(f"{name}: trace_sha256 is not that of trace.csv")
    rows = list(csv.DictReader(open(trace_path)))
    if not rows or abs(float(rows[-1]["t_s"]) - sim_time_s) > 1e-9:
        fail(f"{name}: the trace's last row ({rows[-1]['t_s'] if rows else 'none'}) is not at sim_time_s {sim_time_s}")
    # An external vehicle that never came leaves the plant at rest: no tracking samples.
    if vehicle and summary["tracking"]["tractor"]["all"]["samples"] == 0:
        fail(f"{name}: no tracking samples in the figures so far")
    events_text = open(os.path.join(out, "events.jsonl")).read()
    if events_text and not events_text.endswith("\n"):
        fail(f"{name}: events.jsonl ends mid-line")
    for line in events_text.splitlines():
        json.loads(line)
    for log in ("can.log", "gps_tractor.nmea", "gps_trailer.nmea"):
        if os.path.getsize(os.path.join(out, log)) == 0:
            fail(f"{name}: {log} is empty")
    nmea = open(os.path.join(out, "gps_tractor.nmea"), "rb").read()
    if not nmea.endswith(b"\r\n"):
        fail(f"{name}: gps_tractor.nmea ends mid-sentence")
    print(f"{name}: summary.json interrupted at {sim_time_s:.2f} s, {len(rows)} trace rows, "
          f"{len(events_text.splitlines())} events")
    return summary


def trace_rows(out):
    path = os.path.join(out, "trace.csv")
    return os.path.exists(path) and os.path.getsize(path) > 4096


def ready_line(out, stdout_path):
    return f"hil ready: {out}" in open(stdout_path).read() and trace_rows(out)


def main():
    os.makedirs(WORK, exist_ok=True)
    with open(REALTIME_SCENARIO) as f:
        long_text = f.read().replace("duration_s: 12", "duration_s: 3600")
    if "duration_s: 3600" not in long_text:
        fail("short-drive.yaml has no duration_s: 12 to lengthen")
    with open(LONG_SCENARIO, "w") as f:
        f.write(long_text.replace("name: system-short-drive", "name: signals-long-drive"))

    out = run_and_signal("lockstep_int", ["--scenario", LONG_SCENARIO], [signal.SIGINT], 130,
                         lambda out, _: trace_rows(out))
    check_outputs("lockstep_int", out, 3600)
    out = run_and_signal("lockstep_term_twice", ["--scenario", LONG_SCENARIO], [signal.SIGTERM, signal.SIGTERM], 143,
                         lambda out, _: trace_rows(out))
    check_outputs("lockstep_term_twice", out, 3600)

    # The vehicle in this process on the wall clock: can.sock exists while it runs.
    def realtime_ready(out, stdout_path):
        return ready_line(out, stdout_path) and os.path.exists(os.path.join(out, "can.sock"))

    out = run_and_signal("realtime_term", ["--scenario", REALTIME_SCENARIO, "--realtime"], [signal.SIGTERM], 143,
                         realtime_ready)
    check_outputs("realtime_term", out, 12)

    # The HIL alone: the socket and both links exist (and the links resolve) until the signal.
    def external_ready(out, stdout_path):
        return (realtime_ready(out, stdout_path) and os.path.exists(os.path.join(out, "gps-tractor")) and
                os.path.exists(os.path.join(out, "gps-trailer")))

    out = run_and_signal("external_int_thrice", ["--scenario", REALTIME_SCENARIO, "--realtime", "--vehicle", "external"],
                         [signal.SIGINT, signal.SIGINT, signal.SIGINT], 130, external_ready)
    summary = check_outputs("external_int_thrice", out, 12, vehicle=False)
    if summary["final_mode"] != "IDLE":
        fail(f"external_int_thrice: final_mode {summary['final_mode']}")
    shutil.rmtree(WORK, ignore_errors=True)
    print("PASS")


if __name__ == "__main__":
    main()
