#!/bin/sh
# Plan exchange between two processes (the tractor and trailer identities) with DDS Security
# on, commands and plans encrypted: every one of 200 plans answered (hitch_dds_node exits 1
# when one is lost).
# Usage: secure_plan_exchange.sh HITCH HITCH_DDS_NODE DDS_YAML
set -u
hitch=$1 node=$2 yaml=$3
dir=$(mktemp -d /tmp/hitch-dds-secure-plan-XXXXXX)
trap 'rm -rf "$dir"' EXIT
domain=$(( 1 + $$ % 200 ))
sed -e "s/domain_id: 0/domain_id: $domain/" -e "s/partition: hitch$/partition: plan-$$/" "$yaml" > "$dir/dds.yaml"
"$hitch" security init "$dir/security" --vehicle plan-test --partition plan-$$ >/dev/null || { echo "FAIL: security init"; exit 1; }
out=$(HITCH_DDS_SECURITY_DIR="$dir/security" "$node" plan-latency "$dir/dds.yaml" 200 bridge 2>&1) || { echo "FAIL: $out"; exit 1; }
echo "$out"
echo "$out" | grep -q '"samples":200,"lost":0' || { echo "FAIL: not every plan answered: $out"; exit 1; }
echo "PASS"
