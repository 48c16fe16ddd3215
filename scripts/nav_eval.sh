#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The random-world evaluation: `stereowalk nav --world random --seed N` for seeds
# FIRST .. FIRST+COUNT-1, two at a time, one JSON line per run in OUT/runs.jsonl, and a summary:
# reached (of the worlds whose goal the true world lets a robot reach), collisions, walked path
# against the shortest collision-free path, SPL, the ends of the unreachable ones, and the host's
# time per frame, per world and in total.
#   scripts/nav_eval.sh [COUNT=30] [FIRST=1] [ENGINE=model] [OUT=build/nav_eval] [SUPERSAMPLE=2]
set -euo pipefail
cd "$(dirname "$0")/.."
count=${1:-30}
first=${2:-1}
engine=${3:-model}
out=${4:-build/nav_eval}
supersample=${5:-2}
bin=${STEREOWALK_BIN:-build/release/sim/cli/stereowalk}  # another build: STEREOWALK_BIN=...
[ -x "$bin" ] || { echo "nav_eval: build first (scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out"
: > "$out/runs.jsonl.partial"
seq "$first" $((first + count - 1)) | xargs -P 2 -I{} sh -c \
  "'$bin' nav --world random --seed {} --engine '$engine' --supersample $supersample --json 2>/dev/null \
     >> '$out/runs.jsonl.partial' || true"
mv "$out/runs.jsonl.partial" "$out/runs.jsonl"
python3 - "$out/runs.jsonl" <<'PY'
import json, sys
runs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
runs.sort(key=lambda r: r["world"])
# Reachable: the true world has a path keeping the robot's safety radius (metrics.json's
# reachable_keeping_margin); the others end in a clear status, which is listed.
reachable = [r for r in runs if r["reachable_keeping_margin"]]
walled = [r for r in runs if not r["reachable_keeping_margin"]]
reached = [r for r in reachable if r["reached"]]
ratios = [r["walked_length_m"] / r["shortest_length_m"] for r in reached]
collisions = sum(r["collisions"] for r in runs)
frames = sum(r["frames"] for r in runs)
# SPL (success weighted by path length, Anderson et al. 2018): shortest / max(walked, shortest)
# for a reached goal, 0 otherwise; over the worlds whose goal is reachable.
def spl(r):
    if not r["reached"]:
        return 0.0
    return r["shortest_length_m"] / max(r["walked_length_m"], r["shortest_length_m"])
for r in runs:
    # (host_perception includes host_mapping: the grid's update is timed inside it)
    host_ms = r["ms_per_frame"]["host_perception"] + r["ms_per_frame"]["host_planning"]
    print(f'{r["world"]:>10}  {r["status"]:<11} steps {r["steps"]:4d}  collisions {r["collisions"]:3d}'
          f'  closest {r["min_clearance_m"]:.3f} m  walked {r["walked_length_m"]:.2f} m'
          f'  shortest {r["shortest_length_m"]:.2f} m  SPL {spl(r):.3f}  host {host_ms:.2f} ms/frame')
print(f'runs: {len(runs)}, goal reachable in the true world: {len(reachable)}')
if reachable:
    print(f'reached: {len(reached)} of {len(reachable)} ({100.0 * len(reached) / len(reachable):.1f}%)')
if ratios:
    print(f'walked / shortest (reached): mean {sum(ratios) / len(ratios):.3f}, worst {max(ratios):.3f}')
if reachable:
    spls = [spl(r) for r in reachable]
    print(f'SPL (goal reachable): mean {sum(spls) / len(spls):.3f}, worst {min(spls):.3f}')
print(f'collisions (frames and foot landings, all runs): {collisions}')
print(f'goals without a path keeping the safety radius: {len(walled)}, their ends: ' +
      (", ".join(sorted({r["status"] for r in walled})) if walled else "-"))
if runs:
    host = sum(r["ms_per_frame"]["host_perception"] + r["ms_per_frame"]["host_planning"] for r in runs) / len(runs)
    print(f'host time per frame (perception + mapping + planning), mean of runs: {host:.2f} ms')
PY
