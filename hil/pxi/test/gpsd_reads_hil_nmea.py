#!/usr/bin/env python3
"""gpsd (through gpsfake) reads a HIL run's gps_tractor.nmea: its fixes carry the scenario's
start_utc date (gpsd takes an NMEA date before 2017 for a GPS week rollover and moves it 1024
weeks on), and its positions are hitch's own to gpsd's printed 9 decimals.

usage: gpsd_reads_hil_nmea.py HITCH_EXE WORK_DIR
"""
import json
import os
import shutil
import socket
import subprocess
import sys

START_UTC = "2031-07-04T12:00:00Z"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    hitch, work = sys.argv[1], sys.argv[2]
    if shutil.which("gpsfake") is None:
        print("SKIP: gpsfake (Debian package gpsd-clients) is not installed")
        return 0
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scenario = os.path.join(work, "dated.yaml")
    with open(scenario, "w") as f:
        f.write(f"name: dated\nduration_s: 4\nsettle_s: 1\nstart_utc: {START_UTC}\n")
    out = os.path.join(work, "run")
    subprocess.run([hitch, "hil", "run", "--scenario", scenario, "--out", out, "--no-plots"], check=True,
                   stdout=subprocess.DEVNULL)
    nmea = os.path.join(out, "gps_tractor.nmea")

    decoded = subprocess.run([hitch, "gps", "decode", nmea], check=True, capture_output=True, text=True).stdout
    hitch_fix = {}  # time of day -> (lat, lon) of its GGA
    for line in decoded.splitlines():
        record = json.loads(line)
        if record["type"] == "GGA" and "lat" in record:
            hitch_fix[record["time"]] = (record["lat"], record["lon"])
    assert len(hitch_fix) >= 50, f"only {len(hitch_fix)} GGA fixes in {nmea}"

    gpsd = subprocess.run(["gpsfake", "-1", "-p", "-q", "-P", str(free_port()), nmea], check=True,
                          capture_output=True, text=True, timeout=120).stdout
    compared = 0
    for line in gpsd.splitlines():
        if not line.startswith("{"):
            continue
        report = json.loads(line)
        if report.get("class") != "TPV" or "time" not in report or "lat" not in report:
            continue
        date, time_of_day = report["time"].rstrip("Z").split("T")
        assert date == START_UTC[:10], f"gpsd dates a fix {report['time']}, the scenario starts {START_UTC}"
        lat, lon = hitch_fix[time_of_day]
        assert abs(report["lat"] - lat) <= 1e-9 and abs(report["lon"] - lon) <= 1e-9, (report, lat, lon)
        compared += 1
    assert compared >= 0.9 * len(hitch_fix), f"gpsd reported {compared} dated fixes of hitch's {len(hitch_fix)}"
    print(f"gpsd dated {compared} fixes {START_UTC[:10]} and agrees with hitch's {len(hitch_fix)} GGA positions to 1e-9 deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
