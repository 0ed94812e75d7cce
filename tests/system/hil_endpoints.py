"""What the system tests wait for after starting the HIL alone (`hitch hil run --realtime
--vehicle external --out OUT`): its CAN broker socket and both receivers' pseudo-terminal links
in OUT, within 30 s, the HIL still running."""
import os
import time

ENDPOINTS = ("can.sock", "gps-tractor", "gps-trailer")


def wait_for_hil_endpoints(hil_process, out, hil_log):
    deadline = time.monotonic() + 30
    while not all(os.path.exists(os.path.join(out, p)) for p in ENDPOINTS):
        assert hil_process.poll() is None, "the HIL exited: " + open(hil_log).read()
        assert time.monotonic() < deadline, "the HIL published no endpoints in OUT"
        time.sleep(0.1)
