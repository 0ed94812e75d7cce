"""hitch hil run --record and hitch replay: a HIL run with a deadline overrun of the tractor's
solver and a GPS dropout, recorded, replays bit for bit (exit 0, every replayed component
listed with its steps); a record whose output differs from what the graph computes (one output
changed and its checksum rewritten, as a recording by another build would be) is reported with
the tick and port (exit 1); a record with a flipped bit, a truncated or a foreign file is
refused (exit 2).

usage: replay_cli_check.py HITCH SOURCE_DIR WORK_DIR
"""
import os
import re
import struct
import subprocess
import sys
import zlib

hitch, source, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
scenario = os.path.join(work, "faults.yaml")
with open(os.path.join(source, "hil/scenarios/paper-default.yaml")) as f:
    base = f.read()
with open(scenario, "w") as f:
    f.write(base + "\nduration_s: 8\nfaults:\n"
            "  - {kind: solver_overrun, at_s: 3, duration_s: 1.5, component: tractor, extra_ms: 300}\n"
            "  - {kind: gps_dropout, at_s: 5.5, duration_s: 0.6, antenna: trailer}\n")
record = os.path.join(work, "run.hlog")


def run(*args):
    p = subprocess.run([hitch, *args], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout + p.stderr


code, out = run("hil", "run", "--scenario", scenario, "--out", os.path.join(work, "out"), "--no-plots", "--record", record)
assert code == 0, out
code, out = run("replay", record)
assert code == 0, out
assert "identical" in out, out
steps = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)\s+\d+\s+0\s+0$", out, re.M)}
for name in ("lowlevel", "estimator", "reference", "cooperative_tractor", "cooperative_trailer", "supervisor"):
    assert steps.get(name, 0) > 0, (name, out)
assert steps["supervisor"] == 801, out  # every tick of 8 s

# Change one byte of the first output record of the supervisor's command port.
data = bytearray(open(record, "rb").read())
pos = 16  # magic, schema version, port count
(ports,) = struct.unpack_from("<I", data, 12)
table = {}
for i in range(ports):
    comp, port, is_out, connected, size = struct.unpack_from("<HHBBI", data, pos)
    pos += 10
    (n,) = struct.unpack_from("<H", data, pos)
    name = data[pos + 2 : pos + 2 + n].decode()
    pos += 2 + n
    (m,) = struct.unpack_from("<H", data, pos)
    pos += 2 + m
    table[i] = (name, is_out)
(meta,) = struct.unpack_from("<I", data, pos)
pos += 4 + meta + 4  # the metadata, then the header's checksum
command_id = next(i for i, (name, is_out) in table.items() if name == "supervisor.command" and is_out)
changed = False
while pos < len(data):
    kind, rid, tick, stamp, step, size = struct.unpack_from("<BIQqQI", data, pos)
    body = pos + 33
    if kind == 2 and rid == command_id and tick > 100:
        data[body] ^= 0x40
        flipped = bytes(data)
        struct.pack_into("<I", data, body + size, zlib.crc32(bytes(data[pos : body + size])))
        changed = True
        break
    pos = body + size + 4  # the payload, then the record's checksum
assert changed, "no supervisor.command output record found"
tampered = os.path.join(work, "tampered.hlog")
open(tampered, "wb").write(bytes(data))
code, out = run("replay", tampered)
assert code == 1, out
assert re.search(r"differs: tick \d+ \(step \d+\): supervisor\.command differs from the record", out), out
corrupt = os.path.join(work, "corrupt.hlog")
open(corrupt, "wb").write(flipped)
code, out = run("replay", corrupt)
assert code == 2 and "corrupt record" in out, out

truncated = os.path.join(work, "truncated.hlog")
open(truncated, "wb").write(bytes(data[: len(data) // 2]))
code, out = run("replay", truncated)
assert code == 2 and "truncated" in out, out
foreign = os.path.join(work, "foreign.hlog")
open(foreign, "wb").write(b"not a record\n")
code, out = run("replay", foreign)
assert code == 2 and "bad magic" in out, out
print("replay: identical run exit 0, changed command exit 1, flipped bit, truncated and foreign exit 2")
