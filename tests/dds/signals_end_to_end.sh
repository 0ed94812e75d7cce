#!/bin/sh
# SIGINT and SIGTERM sent to the long-running processes of the bench, as a terminal or a
# service manager sends them: hitch supervisor, hitch monitor (live view), hitch distributed
# trailer and tractor, hitch run (the vehicle graph). Each stops its loop, closes what it writes and exits 128 + the signal (130, 143);
# a second signal while it winds down changes nothing. And hitch supervisor --io-base finds the
# HIL's CAN socket in the HIL's out directory.
# Usage: signals_end_to_end.sh HITCH HITCH_DDS_NODE DBC
set -u
hitch=$1 node=$2 dbc=$3
dir=$(mktemp -d /tmp/hitch-signals-XXXXXX)
domain=$(( 1 + ($$ + 97) % 200 ))
broker=""
fail() { echo "FAIL: $*"; [ -n "$broker" ] && kill "$broker" 2>/dev/null; rm -rf "$dir"; exit 1; }
cat > "$dir/deployment.yaml" <<YAML
dds:
  domain_id: $domain
  partition: signals-$$
  qos:
    controller: {reliability: reliable, depth: 1, deadline_s: 0.25, liveliness: automatic, lease_s: 0.3}
    status: {reliability: reliable, depth: 1, durability: transient_local}
    stream: {reliability: reliable, history: keep_all}
  publish:
    - {port: supervisor.status, topic: hitch_standby_status, qos: status}
    - {port: supervisor.events, topic: hitch_event, qos: stream}
  subscribe:
    - {port: supervisor.controller_command, topic: hitch_control_command, qos: controller}
    - {port: supervisor.operator_command, topic: hitch_operator_command, qos: stream}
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
"$node" can-broker "$dir/can.sock" 60 & broker=$!
sleep 0.3

# run_and_signal NAME WANT "SIGNALS" COMMAND...: runs COMMAND in the background,
# waits until it is up, sends the signals, checks the exit code.
run_and_signal() {
  name=$1 want=$2 signals=$3; shift 3
  "$@" > "$dir/$name.out" 2> "$dir/$name.err" & pid=$!
  sleep 1.5
  kill -0 $pid 2>/dev/null || fail "$name exited before the signal: $(cat "$dir/$name.err")"
  # Back to back: the later ones arrive while the first is being handled or the process winds down.
  for s in $signals; do kill -s "$s" $pid 2>/dev/null; done
  i=0
  while kill -0 $pid 2>/dev/null && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
  kill -0 $pid 2>/dev/null && { kill -9 $pid; fail "$name still running 10 s after $signals"; }
  wait $pid; rc=$?
  [ $rc -eq "$want" ] || fail "$name after $signals: exit $rc, want $want: $(cat "$dir/$name.err")"
  echo "$name after $signals: exit $rc"
}

run_and_signal supervisor_int 130 INT "$hitch" supervisor --config "$dir/deployment.yaml"
# Its log is whole: every line one JSON object, the last one ended.
[ -s "$dir/supervisor.log" ] || fail "supervisor wrote no log"
[ "$(tail -c 1 "$dir/supervisor.log" | od -An -c | tr -d ' ')" = '\n' ] || fail "supervisor log ends mid-line"
/usr/bin/python3 -c 'import json,sys; [json.loads(l) for l in open(sys.argv[1])]' "$dir/supervisor.log" \
  || fail "supervisor log is not whole JSON lines"
run_and_signal supervisor_term_twice 143 "TERM TERM" "$hitch" supervisor --config "$dir/deployment.yaml"
run_and_signal supervisor_int_thrice 130 "INT INT INT" "$hitch" supervisor --config "$dir/deployment.yaml"
# A relative CAN socket is the HIL's with --io-base (as hitch run --io-base): from another
# working directory the supervisor still finds $dir/can.sock, so it is up when signalled.
sed 's|socket: .*/can.sock|socket: can.sock|' "$dir/deployment.yaml" > "$dir/relative.yaml"
grep -q "socket: can.sock," "$dir/relative.yaml" || fail "relative.yaml"
(cd / && run_and_signal supervisor_io_base 143 TERM "$hitch" supervisor --config "$dir/relative.yaml" --io-base "$dir") || exit 1

run_and_signal monitor_term 143 TERM "$hitch" monitor --json --period-s 5 --config "$dir/deployment.yaml"
run_and_signal monitor_int_twice 130 "INT INT" "$hitch" monitor --period-s 0.2 --config "$dir/deployment.yaml"

run_and_signal trailer_int 130 INT "$hitch" distributed trailer --domain "$domain" --partition "trailer-$$"
grep -q "hitch distributed trailer: answered 0" "$dir/trailer_int.out" || fail "trailer printed no summary: $(cat "$dir/trailer_int.out")"
run_and_signal trailer_term_twice 143 "TERM TERM" "$hitch" distributed trailer --domain "$domain" --partition "trailer-$$"

# hitch distributed tractor in its single-process variant (paced at 0.2 s a sample, so 1.5 s in
# it is still at its first samples): the report written with "interrupted" and the samples so
# far, the trailer process it spawned stopped and reaped.
"$hitch" distributed tractor --domain "$domain" --partition "tractor-$$" --samples 900 --period-s 0.2 \
  --report "$dir/tractor.json" > "$dir/tractor_int.out" 2> "$dir/tractor_int.err" & tractor=$!
sleep 1.5
trailer_pid=$(ps -o pid= --ppid $tractor | tr -d ' ')
[ -n "$trailer_pid" ] || fail "the tractor spawned no trailer process: $(cat "$dir/tractor_int.err")"
kill -s INT $tractor
i=0
while kill -0 $tractor 2>/dev/null && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
kill -0 $tractor 2>/dev/null && { kill -9 $tractor; fail "tractor still running 10 s after INT"; }
wait $tractor; rc=$?
[ $rc -eq 130 ] || fail "tractor after INT: exit $rc, want 130: $(cat "$dir/tractor_int.err")"
kill -0 "$trailer_pid" 2>/dev/null && fail "the tractor's trailer process $trailer_pid outlived it"
/usr/bin/python3 - "$dir/tractor.json" <<'PY' || fail "tractor report: $(cat "$dir/tractor.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["interrupted"] is True, r
assert 1 <= r["single_samples"] < 900 and r["distributed_samples"] == 0, r
assert r["single_sample"]["samples"] == r["single_samples"] and r["single_sample"]["median_us"] > 0, r
PY
echo "tractor after INT: exit $rc, $(grep -o 'single-process [0-9]*,' "$dir/tractor_int.out" | head -1)"
# Waiting for an external trailer that never comes (it would give up after 20 s): TERM ends it.
run_and_signal tractor_waiting_term 143 TERM "$hitch" distributed tractor --domain "$domain" \
  --partition "nobody-$$" --samples 2 --period-s 0 --external-trailer
grep -q "interrupted by a signal" "$dir/tractor_waiting_term.out" || fail "tractor_waiting_term: $(cat "$dir/tractor_waiting_term.out")"

# hitch run: the vehicle graph on the HIL's CAN socket (no receivers: their lines stay down),
# its DDS on a partition of its own; it stops, writes run-summary.json and exits 128 + signal.
deployments=$(dirname "$dbc")/../deployments
sed "s|partition: hitch$|partition: run-$$|; s|domain_id: 0|domain_id: $domain|" "$deployments/hil-realtime.yaml" > "$dir/graph.yaml"
run_and_signal run_term 143 TERM "$hitch" run --deployment "$dir/graph.yaml" --io-base "$dir" --dbc "$dbc" --out "$dir/run"
/usr/bin/python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["ticks"] > 50, s' "$dir/run/run-summary.json" \
  || fail "hitch run wrote no whole run-summary.json: $(cat "$dir/run_term.err")"
run_and_signal run_int_twice 130 "INT INT" "$hitch" run --deployment "$dir/graph.yaml" --io-base "$dir" --dbc "$dbc" --out "$dir/run2"

kill $broker 2>/dev/null
wait $broker 2>/dev/null
rm -rf "$dir"
echo "PASS"
