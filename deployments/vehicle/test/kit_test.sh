#!/usr/bin/env bash
# shellcheck disable=SC2015  # `check && pass || fail`: pass only prints
# The vehicle kit installed into a scratch root: every file where the units and the docs say,
# the default deployment (deployments/vehicle.yaml) checked and installed as it is, the udev
# rules filled in and clean (check_udev_rules.py), every unit clean for `systemd-analyze verify`
# against that root, edited configuration kept on a rerun, bad arguments and deployments that do
# not fit the kit refused before anything is installed. Usage: kit_test.sh HITCH_BINARY
set -euo pipefail
hitch=${1:?usage: kit_test.sh HITCH_BINARY}
kit=$(cd "$(dirname "$0")/.." && pwd)
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
failures=0
# The deployments that do not fit the kit: the shipped one with a receiver on a raw tty name (the
# udev rules name them), and with a key the schema does not know.
repo=$(cd "$kit/../.." && pwd)
shipped="$repo/deployments/vehicle.yaml"
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }

# The default deployment: no --deployment.
"$kit/install.sh" --root "$root" --hitch "$hitch" --tractor-serial 01ABC123 --trailer-serial 01DEF456 > "$root.log"
cmp -s "$shipped" "$root/etc/hitch/vehicle.yaml" && pass "the default deployments/vehicle.yaml installed as /etc/hitch/vehicle.yaml" \
  || fail "/etc/hitch/vehicle.yaml is not deployments/vehicle.yaml"
for f in /usr/local/bin/hitch /usr/local/share/hitch/hitch.dbc /usr/local/share/doc/hitch/deployment.md \
         /etc/hitch/vehicle.yaml /etc/hitch/standby.yaml /etc/systemd/system/hitch-vehicle.service \
         /etc/systemd/system/hitch-standby.service /etc/systemd/system/hitch-liveview.service \
         /etc/systemd/network/80-can0.network /etc/systemd/network/80-can0.link \
         /etc/udev/rules.d/99-hitch-gps.rules /usr/local/share/hitch/receivers/ublox-f9p.sh \
         /usr/local/share/hitch/receivers/septentrio.txt; do
  [ -e "$root$f" ] && pass "installed $f" || fail "missing $f"
done
[ -d "$root/var/log/hitch" ] && pass "log directory" || fail "no /var/log/hitch"
"$root/usr/local/bin/hitch" version > /dev/null && pass "installed hitch runs" || fail "installed hitch does not run"
rm -f "$root.log"

rules="$root/etc/udev/rules.d/99-hitch-gps.rules"
if /usr/bin/python3 "$kit/test/check_udev_rules.py" "$rules"; then pass "udev rules clean"; else fail "udev rules"; fi
grep -q 'ENV{ID_SERIAL_SHORT}=="01ABC123", SYMLINK+="gps-tractor"' "$rules" && pass "tractor serial filled in" || fail "tractor serial"
grep -q 'ENV{ID_SERIAL_SHORT}=="01DEF456", SYMLINK+="gps-trailer"' "$rules" && pass "trailer serial filled in" || fail "trailer serial"
[ "$(grep -c 'ENV{ID_MM_DEVICE_IGNORE}="1"' "$rules")" -eq 4 ] && pass "ModemManager ignores every receiver rule" || fail "ID_MM_DEVICE_IGNORE"
printf 'SUBSYSTEM=="tty", GROUP=="dialout"\n' > "$root/bad.rules"
if /usr/bin/python3 "$kit/test/check_udev_rules.py" "$root/bad.rules" > /dev/null; then fail "the checker took a bad rule"; else pass "the checker refuses a bad rule"; fi

if command -v systemd-analyze > /dev/null; then
  # verify resolves the units' dependencies in the root: give it the system's unit library.
  mkdir -p "$root/usr/lib/systemd"
  ln -s /usr/lib/systemd/system "$root/usr/lib/systemd/system"
  for unit in hitch-vehicle.service hitch-standby.service hitch-liveview.service; do
    out=$(systemd-analyze verify --root="$root" --man=no "$unit" 2>&1) && rc=0 || rc=$?
    out=$(printf '%s\n' "$out" | grep -v '^Failed to resolve symlink' || true)
    if [ "$rc" -eq 0 ] && [ -z "$out" ]; then pass "systemd-analyze verify $unit"; else fail "systemd-analyze verify $unit: $out"; fi
  done
  # A unit with a typo must not pass this check.
  printf '[Service]\nExecStart=/usr/local/bin/hitch version\nLimitRTPRI0=90\n' > "$root/etc/systemd/system/typo.service"
  out=$(systemd-analyze verify --root="$root" --man=no typo.service 2>&1 | grep -v '^Failed to resolve symlink' || true)
  [ -n "$out" ] && pass "verify reports a unit's unknown key" || fail "verify missed an unknown key"
  grep -q '^LimitRTPRIO=90$' "$root/etc/systemd/system/hitch-vehicle.service" && grep -q '^LimitMEMLOCK=infinity$' "$root/etc/systemd/system/hitch-vehicle.service" \
    && pass "real-time limits instead of root" || fail "LimitRTPRIO / LimitMEMLOCK"
  grep -q '^User=hitch$' "$root/etc/systemd/system/hitch-vehicle.service" && pass "runs as hitch" || fail "User=hitch"
else
  echo "SKIP: systemd-analyze is not installed (scripts/setup-debian.sh installs systemd)"
fi

# Every u-blox item the receiver script sets is one gpsd's ubxtool knows (its F9P table).
items=$(grep -oE 'CFG-[A-Z0-9_]+-[A-Z0-9_]+,[0-9]+' "$kit/receivers/ublox-f9p.sh" | cut -d, -f1 | sort -u)
if /usr/bin/python3 -c 'import gps.ubx' 2> /dev/null; then
  # shellcheck disable=SC2086  # one argument per item
  unknown=$(/usr/bin/python3 -c 'import sys, gps.ubx as u; known = {c[0] for c in u.ubx.cfgs}; print(" ".join(i for i in sys.argv[1:] if i not in known))' $items)
  [ -z "$unknown" ] && [ -n "$items" ] && pass "u-blox items known to ubxtool ($(echo "$items" | wc -l))" || fail "u-blox items ubxtool does not know: $unknown"
else
  echo "SKIP: gpsd's python module (package python3-gps) is missing: u-blox items not checked"
fi

echo "# edited" >> "$root/etc/hitch/vehicle.yaml"
"$kit/install.sh" --root "$root" --hitch "$hitch" --tractor-serial 01ABC123 --trailer-serial 01DEF456 > /dev/null
tail -1 "$root/etc/hitch/vehicle.yaml" | grep -q '^# edited$' && [ -e "$root/etc/hitch/vehicle.yaml.dist" ] \
  && pass "a rerun keeps the edited deployment, the shipped one beside it" || fail "rerun overwrote /etc/hitch/vehicle.yaml"
if "$kit/install.sh" --root "$root" --hitch "$hitch" --tractor-serial X1 > /dev/null 2>&1; then fail "a missing serial was accepted"; else pass "a missing serial is refused"; fi
if "$kit/install.sh" --root "$root" --hitch "$hitch" --tractor-serial 'X"1' --trailer-serial Y > /dev/null 2>&1; then fail "a quote in a serial was accepted"; else pass "a serial a udev match cannot hold is refused"; fi

# Deployments that do not fit the kit: refused with FILE:LINE: key, nothing installed.
refused() {  # refused NAME EXPECTED_MESSAGE: install.sh on $root/NAME.yaml into a fresh root
  local fresh out rc; fresh=$(mktemp -d)
  out=$("$kit/install.sh" --root "$fresh" --deployment "$root/$1.yaml" --hitch "$hitch" --tractor-serial A1 --trailer-serial B2 2>&1) && rc=0 || rc=$?
  if [ "$rc" -eq 2 ] && printf '%s\n' "$out" | grep -qF -- "$2" && [ ! -e "$fresh/usr/local/bin/hitch" ]; then
    pass "$1 refused: $2"
  else
    fail "$1: exit $rc, want 2 with '$2' and nothing installed: $out"
  fi
  rm -rf "$fresh"
}
tty_line=$(grep -n 'tractor: /dev/gps-tractor' "$shipped" | cut -d: -f1)
sed 's|tractor: /dev/gps-tractor|tractor: /dev/ttyACM0|' "$shipped" > "$root/raw-tty.yaml"
refused raw-tty "$root/raw-tty.yaml:$tty_line: io.gps.tractor: '/dev/ttyACM0' is not what the kit sets up ('/dev/gps-tractor'"
sed 's|interface: can0, bitrate: 500000|interface: can1, bitrate: 250000|' "$shipped" > "$root/other-can.yaml"
refused other-can "io.can.interface: 'can1' is not what the kit sets up ('can0'"
refused other-can "io.can.bitrate: 250000 is not what the kit sets up (500000"
sed 's|^seed: 1$|seed: 1\nseeed: 2|' "$shipped" > "$root/unknown-key.yaml"
refused unknown-key "('seeed' was unexpected)"
printf 'base_rate_hz: 100\nrate_groups: [{name: t, divisor: 1}]\ncomponents: [{name: a, type: b, rate_group: t}]\n' > "$root/no-io.yaml"
refused no-io "io.gps.tractor: missing; the kit sets up /dev/gps-tractor"
out=$("$kit/install.sh" --root "$root" --deployment "$root/none.yaml" --hitch "$hitch" --tractor-serial A1 --trailer-serial B2 2>&1 || true)
if printf '%s\n' "$out" | grep -q "no deployment file $root/none.yaml"; then
  pass "a missing deployment file is refused"
else
  fail "a missing deployment file"
fi

if command -v shellcheck > /dev/null; then
  shellcheck "$kit/install.sh" "$kit/receivers/ublox-f9p.sh" "$kit/test/kit_test.sh" && pass "shellcheck" || fail "shellcheck"
fi

[ "$failures" -eq 0 ] || { echo "kit_test: $failures failures"; exit 1; }
echo "kit_test: all passed"
