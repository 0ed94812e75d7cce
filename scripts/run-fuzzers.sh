#!/usr/bin/env bash
# Builds hitch's libFuzzer targets with clang-16 under AddressSanitizer and UBSan, runs each
# for SECONDS on a copy of its seed corpus (inside BUILD_DIR, never the source tree), and exits
# non-zero on any crash, leak, timeout or sanitizer report, printing how to reproduce it.
#   usage: scripts/run-fuzzers.sh BUILD_DIR SECONDS
# The targets are those CMake records in BUILD_DIR/fuzz_targets.txt ("name=corpus_dir" lines),
# i.e. every hitch_add_fuzz_target of the tree.
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=$1
seconds=$2
case "$seconds" in
  '' | *[!0-9]* | 0) echo "run-fuzzers: SECONDS must be a positive integer, got '$seconds'" >&2; exit 2 ;;
esac

for tool in clang-16 clang++-16 cmake ninja; do
  command -v "$tool" >/dev/null || { echo "run-fuzzers: $tool not found (scripts/setup-debian.sh installs it)" >&2; exit 2; }
done

CC=clang-16 CXX=clang++-16 cmake -S "$root" -B "$build_dir" -G Ninja \
  -DHITCH_FUZZ=ON -DHITCH_SANITIZE=address,undefined -DHITCH_BUILD_BENCH=OFF -DHITCH_NATIVE=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo
# CC/CXX only take effect on a fresh build folder: refuse one configured with another compiler.
if ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++-16' "$build_dir/CMakeCache.txt"; then
  echo "run-fuzzers: $build_dir was configured with another compiler; remove it and rerun" >&2
  exit 2
fi

targets_file="$build_dir/fuzz_targets.txt"
names=()
corpora=()
while IFS='=' read -r name corpus; do
  [ -n "$name" ] || continue
  names+=("$name")
  corpora+=("$corpus")
done <"$targets_file"
if [ ${#names[@]} -eq 0 ]; then
  echo "run-fuzzers: $targets_file lists no fuzz targets" >&2
  exit 1
fi
echo "run-fuzzers: ${#names[@]} targets, ${seconds} s each: ${names[*]}"

cmake --build "$build_dir" -j "$(nproc)" --target "${names[@]}"

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"

# One target: a fresh copy of its seeds, then libFuzzer for SECONDS; the exit status goes to
# $work/status so the targets can run side by side.
fuzz_one() {
  local name=$1 seed=$2 binary="$build_dir/bin/$1" work="$build_dir/fuzz-runs/$1"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp -R "$seed"/. "$work/corpus/"
  local status=0
  "$binary" -max_total_time="$seconds" -timeout=25 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" "$work/corpus" >"$work/log.txt" 2>&1 || status=$?
  echo "$status" >"$work/status"
}

# As many targets at once as there are cores: each still gets SECONDS of its own.
jobs_max=$(nproc)
failed=()
runnable=()
for i in "${!names[@]}"; do
  seed=${corpora[$i]}
  if [ ! -d "$seed" ] || [ -z "$(ls -A "$seed")" ]; then
    echo "run-fuzzers: ${names[$i]}: seed corpus $seed is missing or empty" >&2
    failed+=("${names[$i]}")
    continue
  fi
  runnable+=("$i")
  echo "== ${names[$i]} (${seconds} s, $(ls "$seed" | wc -l) seeds)"
  fuzz_one "${names[$i]}" "$seed" &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n || true; done
done
wait

for i in "${runnable[@]}"; do
  name=${names[$i]}
  binary="$build_dir/bin/$name"
  work="$build_dir/fuzz-runs/$name"
  status=$(cat "$work/status" 2>/dev/null || echo "no status")
  if [ "$status" != 0 ] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:' "$work/log.txt"; then
    echo "run-fuzzers: $name FAILED (exit $status); last lines of $work/log.txt:" >&2
    tail -n 40 "$work/log.txt" >&2
    for artifact in "$work"/artifacts/*; do
      [ -e "$artifact" ] || continue
      echo "run-fuzzers: reproduce with: $binary $artifact" >&2
    done
    failed+=("$name")
  else
    echo "$name: $(grep -E '^stat::number_of_executed_units|^Done ' "$work/log.txt" | tr '\n' ' ')"
  fi
done

if [ ${#failed[@]} -ne 0 ]; then
  echo "run-fuzzers: failing targets: ${failed[*]}" >&2
  exit 1
fi
echo "run-fuzzers: all ${#names[@]} targets ran ${seconds} s without a finding"
