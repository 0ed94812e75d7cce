#!/bin/sh
# What DDS Security costs, in one run on this machine: plan exchange (one way and round trip,
# through the bridge, hitch_dds_node plan-latency) and the two-process cooperative controllers'
# added time per sample (hitch distributed tractor), with security off, with the governance
# signing everything, and with commands and plans encrypted. The kill test's detection time
# with security on is SecureGraphTest (tests/system/secure_graph_test.cpp).
# With CALLGRIND_BUILD (an AVX2 build: valgrind 3.19 runs no AVX-512, docs/performance.md) it
# also counts the instructions per plan exchange of the tractor's process (direct writes, the
# trailer's process running natively): callgrind's total at 300 exchanges minus at 100, over
# 200, so the handshake and discovery cancel out; unlike times, counts do not grow with load.
#   tests/dds/security_cost.sh BUILD_DIR [PLAN_SAMPLES] [DISTRIBUTED_SAMPLES] [CALLGRIND_BUILD]
set -eu
build=$1
plans=${2:-2000}
samples=${3:-300}
callgrind_build=${4:-}
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d /tmp/hitch-security-cost.XXXXXX)
trap 'rm -rf "$work"' EXIT
domain=$((100 + $$ % 100))
# The plan ports of the shipped deployment, on a domain and partition of this run.
sed -e "s/domain_id: 0/domain_id: $domain/" -e "s/partition: hitch$/partition: cost-$$/" \
  "$src/framework/dds/hitch-dds.yaml" > "$work/dds.yaml"
for protection in sign encrypt; do
  "$build/bin/hitch" security init "$work/$protection" --vehicle cost --partition "cost-$$" --protection $protection > /dev/null
done
echo "# $(date -u +%FT%TZ) $(git -C "$src" rev-parse --short HEAD) load $(cut -d' ' -f1-3 /proc/loadavg)"
for mode in off sign encrypt; do
  if [ $mode = off ]; then unset HITCH_DDS_SECURITY_DIR; else export HITCH_DDS_SECURITY_DIR="$work/$mode"; fi
  printf '%s plan-exchange ' $mode
  "$build/bin/hitch_dds_node" plan-latency "$work/dds.yaml" "$plans" bridge
  printf '%s distributed\n' $mode
  "$build/bin/hitch" distributed tractor --samples "$samples" --domain $((domain + 1)) --partition "cost-$$" \
    --report "$work/distributed-$mode.json" | grep -E "added by distribution|exchange"
done
[ -n "$callgrind_build" ] || exit 0
node="$callgrind_build/bin/hitch_dds_node"
for mode in off sign encrypt; do
  if [ $mode = off ]; then unset HITCH_DDS_SECURITY_DIR; else export HITCH_DDS_SECURITY_DIR="$work/$mode"; fi
  for n in 100 300; do
    # Under valgrind the process cannot spawn itself (/proc/self/exe is valgrind): the peer
    # runs beside it, and the one it tries to spawn exits at once.
    "$node" plan-peer "$work/dds.yaml" 600 & peer=$!
    sleep 2
    valgrind --tool=callgrind --callgrind-out-file="$work/$mode-$n.callgrind" "$node" plan-latency "$work/dds.yaml" $n direct \
      > "$work/$mode-$n.log" 2>&1 || true
    kill $peer; wait $peer || true
    eval "ir_$n=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/$mode-$n.log")"
  done
  echo "$mode instructions per plan exchange (tractor process): $(( (ir_300 - ir_100) / 200 ))"
done
