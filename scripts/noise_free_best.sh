#!/usr/bin/env bash
# Re-scores the reported best of every run of an `evo experiment` folder without evaluation
# noise (slip, backlash, deadband, jitter 0; one trial), and prints a Markdown table per
# method: the mean reported fitness, the mean noise-free fitness of the reported best, and
# the mean overestimate (reported - noise-free), over the method's runs.
# Usage: scripts/noise_free_best.sh EXPERIMENT_DIR [EVO_BINARY]
set -euo pipefail
dir=${1:?usage: noise_free_best.sh EXPERIMENT_DIR [EVO_BINARY]}
evo=${2:-$(dirname "$0")/../build/cli/evo}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
echo "| method | runs | reported best (mean) | noise-free fitness of it (mean ± sd) | overestimate (mean) |"
echo "|---|---|---|---|---|"
for method_dir in "$dir"/*/; do
  method=$(basename "$method_dir")
  rows=()
  for run in "$method_dir"seed*/; do
    [[ -f "$run/best.textproto" ]] || continue
    reported=$(sed -n 's/^fitness: //p' "$run/best.textproto" | head -1)
    # The problem's parameter field: gait.kondo17 -> problem.gait_kondo17.
    field=problem.$(sed -n '/^problem {/,/^}/s/^ *name: "\([a-z0-9.]*\)".*/\1/p' "$run/job.textproto" | head -1 | tr . _)
    "$evo" replay "$run/job.textproto" "$run/best.textproto" --out "$scratch/r" \
      --set "$field.noise.slip=0" --set "$field.noise.backlash=0" \
      --set "$field.noise.deadband=0" --set "$field.noise.jitter=0" \
      --set "$field.noise.trials=1" > /dev/null 2>&1
    clean=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["fitness"])' \
      "$scratch/r/best_path.json")
    rows+=("$reported $clean")
  done
  printf '%s\n' "${rows[@]}" | python3 -c '
import sys, statistics as st
m = sys.argv[1]
pairs = [tuple(map(float, l.split())) for l in sys.stdin if l.strip()]
rep = [p[0] for p in pairs]; cl = [p[1] for p in pairs]
sd = st.stdev(cl) if len(cl) > 1 else 0.0
print(f"| {m} | {len(pairs)} | {st.mean(rep):.3f} | {st.mean(cl):.3f} ± {sd:.3f} | {st.mean(r - c for r, c in pairs):+.3f} |")
' "$method"
done
