#!/usr/bin/env bash
# Installs hitch's vehicle kit: the binary, the DBC, the deployment files, the systemd units,
# the can0 network configuration and the receivers' udev rules (docs/deployment.md).
#
#   deployments/vehicle/install.sh --tractor-serial SERIAL --trailer-serial SERIAL \
#       [--deployment FILE] [--hitch BUILD/bin/hitch] [--root DIR] [--no-enable]
#
# --deployment is the vehicle graph's deployment (default deployments/vehicle.yaml of this
# tree). It is checked before anything is installed (check_deployment.py): valid against
# schemas/deployment.schema.json and naming what the kit sets up (the udev names of the
# receivers, can0 as 80-can0.* configure it, the DBC and log paths); a mismatch is refused with
# FILE:LINE: key: message.
#
# --root installs into DIR instead of / (a scratch root for tests, or an image being built)
# and touches neither systemd nor udev there. Without it, it creates the user hitch, reloads
# udev and systemd and enables the units (unless --no-enable). Idempotent: rerunning it
# replaces the files and keeps /etc/hitch/vehicle.yaml and standby.yaml if they were edited
# (the shipped ones go beside them as *.dist).
set -euo pipefail

kit=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$kit/../.." && pwd)
root=""
hitch_binary="$repo/build/bin/hitch"
deployment="$repo/deployments/vehicle.yaml"
tractor_serial=""
trailer_serial=""
enable=1

usage() {
  sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
}

while [ $# -gt 0 ]; do
  case "$1" in
    --root) root=${2:?--root needs a directory}; shift 2 ;;
    --hitch) hitch_binary=${2:?--hitch needs a path}; shift 2 ;;
    --deployment) deployment=${2:?--deployment needs a file}; shift 2 ;;
    --tractor-serial) tractor_serial=${2:?}; shift 2 ;;
    --trailer-serial) trailer_serial=${2:?}; shift 2 ;;
    --no-enable) enable=0; shift ;;
    -h|--help) usage ;;
    *) echo "install.sh: unknown option $1" >&2; usage ;;
  esac
done

fail() { echo "install.sh: $*" >&2; exit 2; }
if [ -z "$tractor_serial" ] || [ -z "$trailer_serial" ]; then
  fail "--tractor-serial and --trailer-serial are required (udevadm info -q property -n /dev/ttyACM0 | grep ID_SERIAL_SHORT)"
fi
[ "$tractor_serial" != "$trailer_serial" ] || fail "the two receivers cannot have the same serial number"
for s in "$tractor_serial" "$trailer_serial"; do
  [[ "$s" =~ ^[A-Za-z0-9_.-]+$ ]] || fail "serial number '$s' has characters a udev match cannot hold"
done
[ -x "$hitch_binary" ] || fail "no hitch binary at $hitch_binary (build it, or pass --hitch)"
if [ ! -f "$deployment" ]; then
  if [ "$deployment" = "$repo/deployments/vehicle.yaml" ]; then
    fail "no deployment file at the default $deployment (this tree has no deployments/vehicle.yaml; pass --deployment FILE)"
  fi
  fail "no deployment file $deployment (pass --deployment)"
fi
if ! command -v python3 > /dev/null || ! python3 -c 'import yaml' 2> /dev/null; then
  fail "checking the deployment needs python3 with python3-yaml (scripts/setup-debian.sh installs them)"
fi
if ! python3 "$kit/check_deployment.py" "$deployment" "$repo/schemas/deployment.schema.json"; then
  fail "$deployment does not fit the kit (above); nothing installed"
fi
if [ -z "$root" ] && [ "$(id -u)" -ne 0 ]; then fail "installing into / needs root (or pass --root DIR)"; fi

dest() { echo "${root%/}$1"; }
put() {  # put MODE SOURCE TARGET
  install -D -m "$1" "$2" "$(dest "$3")"
  echo "  $3"
}
keep_edited() {  # keep_edited SOURCE TARGET: never overwrite a file the engineer changed
  local target; target=$(dest "$2")
  if [ -e "$target" ] && ! cmp -s "$1" "$target"; then
    put 0644 "$1" "$2.dist"
  else
    put 0644 "$1" "$2"
  fi
}

echo "install.sh: into ${root:-/}"
put 0755 "$hitch_binary" /usr/local/bin/hitch
put 0644 "$repo/schemas/hitch.dbc" /usr/local/share/hitch/hitch.dbc
put 0644 "$repo/docs/deployment.md" /usr/local/share/doc/hitch/deployment.md
keep_edited "$deployment" /etc/hitch/vehicle.yaml
keep_edited "$kit/standby.yaml" /etc/hitch/standby.yaml
for unit in hitch-vehicle.service hitch-standby.service hitch-liveview.service; do
  put 0644 "$kit/$unit" "/etc/systemd/system/$unit"
done
put 0644 "$kit/80-can0.network" /etc/systemd/network/80-can0.network
put 0644 "$kit/80-can0.link" /etc/systemd/network/80-can0.link
rules=$(mktemp)
trap 'rm -f "$rules"' EXIT
sed -e "s/@TRACTOR_SERIAL@/$tractor_serial/" -e "s/@TRAILER_SERIAL@/$trailer_serial/" "$kit/99-hitch-gps.rules.in" > "$rules"
put 0644 "$rules" /etc/udev/rules.d/99-hitch-gps.rules
for f in "$kit"/receivers/*; do put 0644 "$f" "/usr/local/share/hitch/receivers/$(basename "$f")"; done
install -d -m 0750 "$(dest /var/log/hitch)"

if [ -n "$root" ]; then
  echo "install.sh: scratch root: systemd and udev left alone"
  exit 0
fi
id hitch >/dev/null 2>&1 || useradd --system --home-dir /var/lib/hitch --create-home --shell /usr/sbin/nologin --groups dialout hitch
chown hitch:hitch /var/log/hitch
[ -e /etc/hitch/operator.key ] || echo "install.sh: no /etc/hitch/operator.key yet: hitch command --key /etc/hitch/operator.key keygen && chown hitch: /etc/hitch/operator.key"
udevadm control --reload && udevadm trigger --subsystem-match=tty
systemctl daemon-reload
systemctl enable systemd-networkd
networkctl reload || true
if [ "$enable" -eq 1 ]; then
  systemctl enable hitch-standby.service hitch-vehicle.service hitch-liveview.service
fi
echo "install.sh: done; check with: hitch doctor --deployment /etc/hitch/vehicle.yaml"
