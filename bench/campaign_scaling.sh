#!/usr/bin/env bash
# Campaign scaling (README table): samples per second of one campaign at 1 and 2 threads and at 1
# and 2 MPI ranks (each rank one simulation at a time), the bytes of the summaries compared, rank
# 0's dispatch cost per task, and from the measured distribution of task costs the expected
# speed-up at 64 and 1024 ranks (greedy dynamic scheduling, bounded by rank 0's dispatch rate).
# Usage: bash bench/campaign_scaling.sh [BUILD_DIR]   (N=16 samples by default; N=... to change;
# NICE=15 runs every timed command under `nice -n 15`, the same for all four).
# On a shared machine say so next to the numbers: the per-task CPU times of the 1- and 2-thread
# runs (results files) separate contention inside the process (more CPU per task at 2 threads)
# from load (the same CPU, more wall).
set -euo pipefail
build=${1:-build}
n=${N:-16}
tool=$build/tools/ermcsi-tune
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=(campaign --scenario paper-noise --samples "$n" --controller type1,pid --json)
mpi=(mpirun --allow-run-as-root --oversubscribe)
nice=(nice -n "${NICE:-0}")

timed() {  # label, command...: prints "label seconds"
  local label=$1 t0 t1
  shift
  t0=$(date +%s.%N)
  "${nice[@]}" "$@" >"$work/$label.json" 2>"$work/$label.err"
  t1=$(date +%s.%N)
  echo "$label $(echo "$t1 - $t0" | bc -l)"
}

{
  timed threads1 "$tool" "${args[@]}" --threads 1 --results "$work/costs.jsonl"
  timed threads2 "$tool" "${args[@]}" --threads 2 --results "$work/costs2.jsonl"
  timed ranks1 "${mpi[@]}" -np 1 "$tool" "${args[@]}" --threads 1
  timed ranks2 "${mpi[@]}" -np 2 "$tool" "${args[@]}" --threads 1 --results "$work/costsr.jsonl"
} >"$work/times.txt"
for run in threads2 ranks1 ranks2; do
  cmp -s "$work/threads1.json" "$work/$run.json" && same=identical || same=DIFFERENT
  echo "summary of $run vs threads1: $same"
done
dispatch_us=$("${mpi[@]}" -np 2 "$build/bench/mpi_dispatch_pingpong" | sed 's/[^0-9.]*\([0-9.]*\) us.*/\1/')
echo "rank 0 dispatch round trip: $dispatch_us us per task"

python3 - "$work/times.txt" "$work/costs.jsonl" "$dispatch_us" "$n" "$work/costs2.jsonl" \
  "$work/costsr.jsonl" <<'PY'
import json, random, sys
times = dict(l.split() for l in open(sys.argv[1]))
def records(path):
    return [json.loads(l) for l in open(path).readlines()[1:]]
one = records(sys.argv[2])
costs = [r["cpu_seconds"] for r in one]  # CPU per task: what a task costs, whatever the load
for label, path in [("2 threads", sys.argv[5]), ("2 ranks", sys.argv[6])]:
    other = {(r["sample"], r["controller"]): r["cpu_seconds"] for r in records(path)}
    c1 = sum(costs)
    c2 = sum(other[(r["sample"], r["controller"])] for r in one)
    print(f"CPU of all tasks: 1 thread {c1:.1f} s, {label} {c2:.1f} s ({100 * (c2 / c1 - 1):+.1f} %: "
          "contention or shared-core slow-down if clearly > 0)")
for ctrl in sorted({r["controller"] for r in one}):
    c = [r["cpu_seconds"] for r in one if r["controller"] == ctrl]
    print(f"  {ctrl}: {len(c)} tasks, mean {sum(c) / len(c):.3f} s CPU, min {min(c):.3f}, max {max(c):.3f}")
print(f"ideal 2-worker makespan (total CPU / 2): {sum(costs) / 2:.1f} s")
# The tail: the measured CPU costs replayed on 2 workers in index order (the old dispatch) and in
# the TaskQueue's order (campaign/task_runner.h: unstarted controllers first, then the one with
# the largest mean cost so far), each worker taking the next task when it is free.
ctrls = sorted({r["controller"] for r in one}, key=lambda c: next(i for i, r in enumerate(one) if r["controller"] == c))
cost_of = {(r["sample"], r["controller"]): r["cpu_seconds"] for r in one}
def replay(order_fn, workers=2):
    import heapq
    free = [(0.0, w) for w in range(workers)]
    state = {c: {"pending": sorted(s for (s, cc) in cost_of if cc == c), "started": 0, "done": [], } for c in ctrls}
    running = []  # (finish time, controller, cost)
    t_end = 0.0
    heapq.heapify(free)
    while True:
        t, w = heapq.heappop(free)
        for f in [x for x in running if x[0] <= t]:
            state[f[1]]["done"].append(f[2]); running.remove(f)
        c = order_fn(state)
        if c is None:
            t_end = max([t] + [x[0] for x in running]); break
        s = state[c]["pending"].pop(0); state[c]["started"] += 1
        cost = cost_of[(s, c)]
        running.append((t + cost, c, cost))
        heapq.heappush(free, (t + cost, w))
    return t_end
def index_order(state):
    best = None
    for c in ctrls:  # the lowest task index left: sample-major, controller-minor
        if state[c]["pending"] and (best is None or (state[c]["pending"][0], ctrls.index(c)) < (state[best]["pending"][0], ctrls.index(best))):
            best = c
    return best
def queue_order(state):
    best, key = None, None
    for c in ctrls:
        st = state[c]
        if not st["pending"]: continue
        k = (2, 0.0) if st["started"] == 0 else (1, 0.0) if not st["done"] else (0, sum(st["done"]) / len(st["done"]))
        if key is None or k > key: best, key = c, k
    return best
for label, fn in [("index order", index_order), ("TaskQueue order", queue_order)]:
    m = replay(fn)
    print(f"2 workers replaying the measured costs, {label}: makespan {m:.1f} s, speed-up {sum(costs) / m:.2f}")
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
