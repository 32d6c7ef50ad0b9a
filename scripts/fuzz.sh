#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, ASan and UBSan into build-fuzz/ and
# runs each for SECONDS (default 30), seeded with the shipped examples (job files, arenas,
# models) and tests/fuzz/corpus. Prints the executions per target; exits non-zero on the
# first crash, leak, timeout or sanitizer report (the input is kept in build-fuzz/artifacts).
# Usage: scripts/fuzz.sh [SECONDS] [--no-install]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-30}

if [[ "${2:-}" != "--no-install" ]]; then
  missing=()
  for p in clang libclang-rt-14-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    SUDO=""
    [[ $(id -u) -ne 0 ]] && SUDO="sudo"
    echo "fuzz: installing ${missing[*]}"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
fi

CC=clang CXX=clang++ cmake -S . -B build-fuzz -DEVO_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_messages fuzz_job_file fuzz_arena fuzz_model fuzz_checkpoint fuzz_command_line

declare -A SEEDS=(
  [messages]=""
  [job_file]="examples/*/*.textproto"
  [arena]="examples/uf/arenas/*.arena"
  [model]="examples/*/models/*.model"
  [checkpoint]=""
  [command_line]=""
)
mkdir -p build-fuzz/artifacts
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1
export EVO_SOURCE_DIR=$PWD
printf '%-18s %12s %10s %s\n' target executions exec/s corpus
for target in messages job_file arena model checkpoint command_line; do
  corpus=build-fuzz/corpus/$target
  mkdir -p "$corpus"
  for seed in ${SEEDS[$target]}; do cp -n "$seed" "$corpus/" 2>/dev/null || true; done
  [[ -d tests/fuzz/corpus/$target ]] && cp -n tests/fuzz/corpus/$target/* "$corpus/" 2>/dev/null || true
  log=build-fuzz/fuzz_$target.log
  if ! build-fuzz/tests/fuzz/fuzz_$target "$corpus" -max_total_time="$SECONDS_PER_TARGET" \
       -rss_limit_mb=2048 -timeout=10 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix=build-fuzz/artifacts/$target- >"$log" 2>&1; then
    echo "fuzz: $target FAILED:"
    tail -n 60 "$log"
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  rate=$(grep -o 'exec/s: *[0-9]*' "$log" | tail -n1 | grep -o '[0-9]*$' || echo '?')
  printf '%-18s %12s %10s %s\n' "$target" "$runs" "$rate" "$(ls "$corpus" | wc -l) inputs"
done
echo "fuzz: every target ran ${SECONDS_PER_TARGET} s without a crash"
