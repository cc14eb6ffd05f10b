#!/usr/bin/env python3
"""Does evolution work? For seeds 1..N: `adea evolve --generations 30 --seed S --json`, the mean best
utility of the first and of the last five generations, then the final best genome re-evaluated
with `adea evaluate` on 100 fresh seeds (how many avoid every collision). Prints a Markdown table.
Usage: scripts/evolution_check.py [--seeds 10] [--bin build/bin/adea]"""
import argparse
import json
import subprocess

ap = argparse.ArgumentParser()
ap.add_argument("--seeds", type=int, default=10)
ap.add_argument("--bin", default="build/bin/adea")
ap.add_argument("--fresh", type=int, default=100)
a = ap.parse_args()

rows = []
for seed in range(1, a.seeds + 1):
    evo = json.loads(subprocess.check_output([a.bin, "evolve", "--generations", "30", "--seed", str(seed), "--json"]))
    g = evo["generations"]
    first = sum(x["best"] for x in g[:5]) / 5
    last = sum(x["best"] for x in g[-5:]) / 5
    genome = ",".join("%.9g" % w for w in evo["best_genome"])
    survived = 0
    utilities = []
    for fresh in range(1, a.fresh + 1):
        r = json.loads(subprocess.check_output([a.bin, "evaluate", "--genome", genome, "--seed", str(100000 + fresh), "--json"]))
        survived += 0 if r["aborted"] else 1
        utilities.append(r["utility"])
    rows.append((seed, first, last, survived, sum(utilities) / len(utilities)))

print("| seed | best, first 5 gens | best, last 5 gens | no collision in %d fresh evaluations | mean utility there |" % a.fresh)
print("|---|---|---|---|---|")
for s, f, l, n, u in rows:
    print("| %d | %.3f | %.3f | %d | %.3f |" % (s, f, l, n, u))
n = len(rows)
print("| mean | %.3f | %.3f | %.1f | %.3f |" % (sum(r[1] for r in rows) / n, sum(r[2] for r in rows) / n,
                                             sum(r[3] for r in rows) / n, sum(r[4] for r in rows) / n))
