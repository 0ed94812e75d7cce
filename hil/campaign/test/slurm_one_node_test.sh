#!/usr/bin/env bash
# A one-node Slurm cluster on this machine (munged, slurmctld and slurmd in the foreground, as
# root, with a generated slurm.conf: proctrack/linuxproc, task/none, no systemd, no cgroups),
# then through it:
#   1. a 40-run campaign as a 4-task job array with `hitch campaign slurm --submit`; waits for the
#      merge job and checks that the afternotok report job was cancelled, that `hitch campaign
#      status` counts 4 of 4 shards, and that the merged campaign.json equals a local run's
#      (`hitch campaign diff`: apart from jobs, hosts, wall and solve times);
#   2. a 6-run campaign in 2 tasks where task 1 fails (its shard.json is damaged before it runs):
#      the merge job's report lists task 1 and the sbatch line that reruns only it; that line,
#      run, completes the campaign.
# Every daemon it started is stopped on exit. Where they cannot start (no slurm-wlm or munge,
# not root) it prints SKIP and the reason and exits 77.
#
#   bash hil/campaign/test/slurm_one_node_test.sh build/bin/hitch
set -uo pipefail

hitch=$(realpath "${1:?usage: $0 HITCH_BINARY}")
skip() { echo "SKIP: slurm one-node test: $*"; exit 77; }
fail() { echo "FAIL: slurm one-node test: $*" >&2; show_logs; exit 1; }

for tool in munged munge slurmctld slurmd sbatch scontrol sinfo python3; do
  command -v "$tool" > /dev/null || skip "$tool not found (bash scripts/setup-debian.sh installs slurm-wlm and munge)"
done
[ "$(id -u)" -eq 0 ] || skip "needs root: slurmd runs the jobs of any user and munged its key as root here"

work=$(mktemp -d /tmp/hitch-slurm-XXXXXX)
chmod 755 "$work"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null; done
  for pid in "${pids[@]}"; do wait "$pid" 2> /dev/null; done
  if [ "${keep_work:-0}" = 1 ]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
show_logs() {
  keep_work=1
  for log in "$work"/log/*; do echo "== $log"; tail -n 20 "$log"; done >&2
}

mkdir -p "$work/log" "$work/state" "$work/spool"
node=$(hostname -s)
free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
ctld_port=$(free_port)
slurmd_port=$(free_port)
[ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$(free_port)

# munged with its own key and socket, so nothing of the machine's munge is used or changed.
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge.key"
munged --force --foreground --key-file="$work/munge.key" --socket="$work/munge.sock" \
  --pid-file="$work/munged.pid" --seed-file="$work/munged.seed" > "$work/log/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do munge -n -S "$work/munge.sock" > /dev/null 2>&1 && break; sleep 0.1; done
munge -n -S "$work/munge.sock" > /dev/null 2>&1 || { show_logs; skip "munged did not start"; }

export SLURM_CONF="$work/slurm.conf"
cat > "$SLURM_CONF" <<EOF
ClusterName=hitchtest
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$work/munge.sock
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N "$node" -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 150); do [ "$(sinfo -h -o %t 2> /dev/null)" = idle ] && break; sleep 0.2; done
[ "$(sinfo -h -o %t 2> /dev/null)" = idle ] || { show_logs; skip "slurmctld/slurmd did not bring the node up in 30 s"; }
echo "slurm: one node $node up (slurmctld :$ctld_port, slurmd :$slurmd_port)"

job_state() { scontrol show job "$1" -o 2> /dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2; }
# Waits for job $1 to end; prints its state.
wait_job() {
  for _ in $(seq 1500); do
    case "$(job_state "$1")" in
      COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) job_state "$1"; return;;
    esac
    sleep 0.2
  done
  echo "still $(job_state "$1") after 300 s"
}

cat > "$work/straight.yaml" <<'EOF'
name: straight
seed: 1
duration_s: 6
settle_s: 1
path:
  segments:
    - line: {length_m: 30}
EOF
cat > "$work/forty.yaml" <<'EOF'
name: forty
base: straight.yaml
runs: 40
seed: 7
faults:
  per_run: {min: 1, max: 2}
  kinds:
    - {kind: gps_dropout, at_s: [2, 4], duration_s: [0.2, 1.5], antenna: [tractor, trailer]}
    - {kind: nan, at_s: [2, 4], signal: [hitch_angle, speed]}
EOF

# 1. 40 runs, 4 tasks, submitted by hitch; merged by the afterok job.
out="$work/forty"
"$hitch" campaign slurm --spec "$work/forty.yaml" --out "$out" --array 4 --submit > "$work/log/submit.log" 2>&1 ||
  fail "hitch campaign slurm --submit failed: $(cat "$work/log/submit.log")"
mapfile -t jobs < "$out/slurm/jobs"
merge_state=$(wait_job "${jobs[0]}")
[ "$merge_state" = COMPLETED ] || fail "merge job ${jobs[0]}: $merge_state; $(cat "$out"/slurm/logs/merge-*.out)"
report_state=$(wait_job "${jobs[1]}")
[ "$report_state" = CANCELLED ] || fail "the afternotok report job ${jobs[1]} is $report_state, not CANCELLED"
"$hitch" campaign status "$out" > "$work/log/status.log" 2>&1 || fail "hitch campaign status failed"
grep -q "4 of 4 shards complete" "$work/log/status.log" || fail "status: $(cat "$work/log/status.log")"
grep -q "runs: 40 of 40 done" "$work/log/status.log" || fail "status: $(cat "$work/log/status.log")"
"$hitch" campaign run --spec "$work/forty.yaml" --out "$work/local" --jobs 2 > "$work/log/local.log" 2>&1 ||
  fail "local run failed"
"$hitch" campaign diff "$work/local" "$out" > "$work/log/diff.log" 2>&1 || fail "merge != local run: $(cat "$work/log/diff.log")"
echo "slurm: 40 runs in 4 tasks merged by job ${jobs[0]}: $(cat "$work/log/diff.log")"

# 2. Task 1 of 2 fails; the report names it and the sbatch line that reruns only it.
cat > "$work/six.yaml" <<'EOF'
name: six
base: straight.yaml
runs: 6
seed: 3
EOF
out="$work/six"
"$hitch" campaign slurm --spec "$work/six.yaml" --out "$out" --array 2 > "$work/log/six-scripts.log" 2>&1 ||
  fail "hitch campaign slurm (no --submit) failed"
mkdir -p "$out/shards/1"
echo '{"schema": "hitch.hil.campaign-shard/1", "runs": [' > "$out/shards/1/shard.json"  # truncated
bash "$out/slurm/submit.sh" > "$work/log/six-submit.log" 2>&1 || fail "submit.sh failed: $(cat "$work/log/six-submit.log")"
mapfile -t jobs < "$out/slurm/jobs"
[ "$(wait_job "${jobs[1]}")" = FAILED ] || fail "the report job ${jobs[1]} should fail (exit 2) listing the failed task"
[ "$(wait_job "${jobs[0]}")" = CANCELLED ] || fail "the afterok merge job ${jobs[0]} should be cancelled"
report="$out/slurm/logs/merge-${jobs[1]}.out"
grep -q "failed shard tasks: 1$" "$report" || fail "report does not list task 1: $(cat "$report")"
rerun=$(grep -o "then merge again, or do both in one: .*" "$report" | sed 's/^then merge again, or do both in one: //')
grep -q "rerun only them: sbatch --array=1 " "$report" || fail "report has no sbatch line for task 1: $(cat "$report")"
[ -f "$out/campaign.json" ] && fail "a campaign.json was merged although task 1 failed"
rm "$out/shards/1/shard.json"
eval "$rerun" > "$work/log/six-rerun.log" 2>&1 || fail "the rerun line failed: $rerun"
mapfile -t jobs < "$out/slurm/jobs"
[ "$(wait_job "${jobs[0]}")" = COMPLETED ] || fail "merge after the rerun: $(cat "$out"/slurm/logs/merge-"${jobs[0]}".out)"
python3 - "$out/campaign.json" <<'EOF' || fail "merged six-run campaign is not complete"
import json, sys
c = json.load(open(sys.argv[1]))
assert c["state"] == "complete" and c["aggregates"]["runs"] == 6, c["aggregates"]
EOF
echo "slurm: failed task 1 listed with its sbatch line; rerun with '$rerun' completed the merge"
echo "PASS: slurm one-node test"
