#!/bin/sh
# expect_invalid_deployment.sh HITCH SCENARIO DEPLOYMENT EXPECTED: `hitch hil run --deployment`
# must exit 2 and name the file, line and key (EXPECTED, a fixed string of stderr).
out=$(mktemp -d)
stderr=$("$1" hil run --scenario "$2" --deployment "$3" --out "$out" 2>&1 >/dev/null)
status=$?
rm -rf "$out"
if [ "$status" -ne 2 ]; then echo "exit status $status, expected 2; stderr: $stderr"; exit 1; fi
case "$stderr" in
  *"$4"*) exit 0 ;;
  *) echo "stderr lacks '$4': $stderr"; exit 1 ;;
esac
