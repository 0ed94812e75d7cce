#!/bin/sh
# The operator's CLI against a supervisor process, end to end on loopback:
# hitch supervisor, hitch command (accepted and refused), hitch monitor --once --json.
# With "secure", every process runs with DDS Security (hitch security init, an operator "cli").
# Usage: cli_end_to_end.sh HITCH HITCH_DDS_NODE DBC [secure]
set -u
hitch=$1 node=$2 dbc=$3 secure=${4:-}
dir=$(mktemp -d /tmp/hitch-dds-cli-XXXXXX)
domain=$(( 1 + $$ % 200 ))
fail() { echo "FAIL: $*"; cat "$dir/supervisor.log" 2>/dev/null; kill $broker $supervisor 2>/dev/null; rm -rf "$dir"; exit 1; }
cat > "$dir/deployment.yaml" <<YAML
dds:
  domain_id: $domain
  partition: cli-$$
  qos:
    controller: {reliability: reliable, depth: 1, deadline_s: 0.25, liveliness: automatic, lease_s: 0.3}
    status: {reliability: reliable, depth: 1, durability: transient_local}
    stream: {reliability: reliable, history: keep_all}
  publish:
    - {port: supervisor.status, topic: hitch_standby_status, qos: status}
    - {port: supervisor.events, topic: hitch_event, qos: stream}
    - {port: operator.command, topic: hitch_operator_command, qos: stream}
  subscribe:
    - {port: supervisor.controller_command, topic: hitch_control_command, qos: controller}
    - {port: supervisor.operator_command, topic: hitch_operator_command, qos: stream}
    - {port: operator.events, topic: hitch_event, qos: stream}
    - {port: monitor.status, topic: hitch_supervisor_status, qos: status}
    - {port: monitor.standby_status, topic: hitch_standby_status, qos: status}
    - {port: monitor.events, topic: hitch_event, qos: stream}
supervisor:
  can: {transport: userspace, socket: $dir/can.sock, node: supervisor}
  dbc: $dbc
  key_file: $dir/operator.key
  log: $dir/supervisor.log
YAML
"$hitch" command keygen --key "$dir/operator.key" >/dev/null || fail "keygen"
from="from cli accepted"
if [ "$secure" = secure ]; then
  "$hitch" security init "$dir/security" --vehicle cli-test --partition cli-$$ >/dev/null || fail "security init"
  "$hitch" security add-operator cli --dir "$dir/security" >/dev/null || fail "add-operator"
  export HITCH_DDS_SECURITY_DIR="$dir/security"
  from="from cli (CN=cli,OU=operator,O=cli-test) accepted"
fi
"$node" can-broker "$dir/can.sock" 20 & broker=$!
sleep 0.2
"$hitch" supervisor --config "$dir/deployment.yaml" --run-for-s 15 2>/dev/null & supervisor=$!

out=$("$hitch" command stop --config "$dir/deployment.yaml" --key "$dir/operator.key" --operator cli) || fail "stop not accepted: $out"
echo "$out" | grep -qF "$from" || fail "unexpected verdict: $out"
out=$("$hitch" command mode TURBO --config "$dir/deployment.yaml" --key "$dir/operator.key" --operator cli); rc=$?
[ $rc -eq 1 ] || fail "mode TURBO: exit $rc, want 1 (refused): $out"
echo "$out" | grep -q "refused: out_of_range" || fail "mode TURBO: $out"
cp "$dir/operator.key" "$dir/shared.key" && chmod 644 "$dir/shared.key"
out=$("$hitch" command stop --config "$dir/deployment.yaml" --key "$dir/shared.key" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "group-readable key: exit $rc, want 2"
echo "$out" | grep -q "readable by group or others" || fail "group-readable key: $out"

json=$("$hitch" monitor --once --json --config "$dir/deployment.yaml" --wait-s 3) || fail "monitor: $json"
echo "$json" | grep -q '"mode":"STOPPED"' || fail "monitor snapshot: $json"
echo "$json" | grep -q '"fault":"operator_stop"' || fail "monitor snapshot: $json"

kill $supervisor 2>/dev/null
wait $supervisor 2>/dev/null
grep -q '"event":"command_refused"' "$dir/supervisor.log" || fail "no refusal in the log"
# The standby's status on the graph's topic is a setup error, not a silent mix of the two.
sed 's/{port: supervisor.status, topic: hitch_standby_status/{port: supervisor.status, topic: hitch_supervisor_status/' \
  "$dir/deployment.yaml" > "$dir/graph-topic.yaml"
out=$("$hitch" supervisor --config "$dir/graph-topic.yaml" --run-for-s 2 2>&1); rc=$?
[ $rc -eq 2 ] || fail "standby status on the graph's topic: exit $rc, want 2: $out"
echo "$out" | grep -q "the topic hitch_supervisor_status is the vehicle graph's status" || fail "standby status on the graph's topic: $out"
kill $broker 2>/dev/null
rm -rf "$dir"
echo "PASS"
