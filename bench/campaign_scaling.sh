#!/usr/bin/env bash
# Campaign scaling (README table): samples per second of one campaign at 1 and 2 threads and at 1
# and 2 MPI ranks (each rank one simulation at a time), the bytes of the summaries compared, rank
# 0's dispatch cost per task, and from the measured distribution of task costs the expected
# speed-up at 64 and 1024 ranks (greedy dynamic scheduling, bounded by rank 0's dispatch rate).
# Usage: bash bench/campaign_scaling.sh [BUILD_DIR]   (N=16 samples by default; N=... to change)
# Timing runs are not niced: on a shared machine say so next to the numbers.
set -euo pipefail
build=${1:-build}
n=${N:-16}
tool=$build/tools/ermcsi-tune
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(campaign --scenario paper-noise --samples "$n" --controller type1,pid --json)
mpi=(mpirun --allow-run-as-root --oversubscribe)

timed() {  # label, command...: prints "label seconds"
  local label=$1 t0 t1
  shift
  t0=$(date +%s.%N)
  "$@" >"$work/$label.json" 2>"$work/$label.err"
  t1=$(date +%s.%N)
  echo "$label $(echo "$t1 - $t0" | bc -l)"
}

{
  timed threads1 "$tool" "${args[@]}" --threads 1 --results "$work/costs.jsonl"
  timed threads2 "$tool" "${args[@]}" --threads 2
  timed ranks1 "${mpi[@]}" -np 1 "$tool" "${args[@]}" --threads 1
  timed ranks2 "${mpi[@]}" -np 2 "$tool" "${args[@]}" --threads 1
} >"$work/times.txt"
for run in threads2 ranks1 ranks2; do
  cmp -s "$work/threads1.json" "$work/$run.json" && same=identical || same=DIFFERENT
  echo "summary of $run vs threads1: $same"
done
dispatch_us=$("${mpi[@]}" -np 2 "$build/bench/mpi_dispatch_pingpong" | sed 's/[^0-9.]*\([0-9.]*\) us.*/\1/')
echo "rank 0 dispatch round trip: $dispatch_us us per task"

python3 - "$work/times.txt" "$work/costs.jsonl" "$dispatch_us" "$n" <<'PY'
import json, random, sys
times = dict(l.split() for l in open(sys.argv[1]))
costs = [json.loads(l)["wall_seconds"] for l in open(sys.argv[2]).readlines()[1:]]
dispatch = float(sys.argv[3]) * 1e-6
n = int(sys.argv[4])
tasks = 2 * n
print(f"\n| run | wall s | samples/s | speed-up |\n|---|---|---|---|")
base = float(times["threads1"])
for k, label in [("threads1", "1 process, 1 thread"), ("threads2", "1 process, 2 threads"),
                 ("ranks1", "mpirun -np 1"), ("ranks2", "mpirun -np 2")]:
    t = float(times[k])
    print(f"| {label} | {t:.1f} | {n / t:.2f} | {base / t:.2f} |")
costs.sort()
mean = sum(costs) / len(costs)
print(f"\ntask cost (one simulation): mean {mean:.3f} s, min {costs[0]:.3f}, max {costs[-1]:.3f}, "
      f"max/min {costs[-1] / costs[0]:.1f}")
random.seed(1)
def speedup(p, count):  # greedy dynamic scheduling of `count` tasks drawn from the measured costs
    draw = [random.choice(costs) for _ in range(count)]
    free = [0.0] * p
    import heapq
    heapq.heapify(free)
    for c in draw:
        heapq.heappush(free, heapq.heappop(free) + c + dispatch)
    makespan = max(max(free), count * dispatch)  # rank 0 serves one request at a time
    return sum(draw) / makespan, makespan
for p in (64, 1024):
    s, m = speedup(p, 20000)
    print(f"expected speed-up at {p} ranks (20,000 tasks): {s:.1f} (efficiency {100 * s / p:.0f} %)")
print(f"dispatch bound: rank 0 saturates at {1 / dispatch:.0f} tasks/s = {mean / dispatch:.0f} busy ranks")
PY
