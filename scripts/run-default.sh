#!/usr/bin/env bash
# What `make run` runs: the most complete experiment that works today. For now one robot's
# evolution (adea evolve), then its best genome re-evaluated on fresh start poses.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin/adea
echo "== adea evolve --generations 30 --seed 1"
out=$("$bin" evolve --generations 30 --seed 1 | tee /dev/stderr)
genome=$(printf '%s\n' "$out" | sed -n 's/^--genome //p')
echo
echo "== the best genome on 5 fresh seeds (adea evaluate --genome ... --seed S)"
for seed in 1001 1002 1003 1004 1005; do
  "$bin" evaluate --genome "$genome" --seed "$seed" --json |
    python3 -c 'import json,sys; r=json.load(sys.stdin); print("seed %s: utility %.4f, steps %d, aborted %s" % (r["seed"], r["utility"], r["steps_run"], r["aborted"]))'
done
