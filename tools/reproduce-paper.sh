#!/usr/bin/env bash
# The paper reproduction and the shipped robots' reports: every report under reports/paper/ and
# reports/robots/ comes from one of these commands,
# run from the repository root with the built tools on PATH. Each report quotes its command.
# A verification that says "no" (exit 1) is a finding to report, not a failure of this script;
# bad input or a crash (any other non-zero exit) is.
set -uo pipefail
tools_dir=${1:?usage: reproduce-paper.sh TOOLS_DIR}
export PATH="$tools_dir:$PATH"
cd "$(dirname "$0")/.."
status=0
run() {
  echo "+ $*" >&2
  "$@"
  local rc=$?
  if [ $rc -gt 1 ]; then
    echo "reproduce-paper: '$*' failed with exit code $rc" >&2
    status=1
  fi
}
run ermcsi-design synthesize --report reports/paper/design.md
run ermcsi-verify filter --type 1 --report reports/paper/filters-type1.md
run ermcsi-verify filter --type 2 --band 0,50 --report reports/paper/filters-type2.md
# Fig. 6(c) runs type 2 with γ = 0.04 (1/γ = 25 rad/s, inside the 50 rad/s band).
run ermcsi-verify filter --type 2 --gamma 0.04 --band 0,50 \
  --report reports/paper/filters-type2-gamma0.04.md
run ermcsi-verify filter --type pi --report reports/paper/filters-pi.md
# The PID the figures compare with is tuned per torque-limit regime, as the paper re-tuned it:
# Fig. 5 (normal limits) and Figs. 6-7 (strict limits) read the gains tuned here.
run ermcsi-tune run --controller pid --scenarios paper-normal --no-pid-baseline --json \
  --report reports/paper/tuning-pid-normal.md > reports/paper/tuning-pid-normal.json
run ermcsi-tune run --controller pid --scenarios paper-strict,paper-strict-slow --no-pid-baseline \
  --json --report reports/paper/tuning-pid-strict.md > reports/paper/tuning-pid-strict.json
pid_flags=()  # a PID tuning that found no feasible gains (exit 1) leaves an empty file
for regime in normal strict; do
  [ -s "reports/paper/tuning-pid-$regime.json" ] &&
    pid_flags+=(--pid-$regime "reports/paper/tuning-pid-$regime.json")
done
run ermcsi-tune simulate --paper-report reports/paper/simulation.md "${pid_flags[@]}"
run ermcsi-tune run
# Type 2 beside type 1: its G_P is never OSP (filters-type2.md), so it is tuned with the waiver, flagged.
run ermcsi-tune run --controller type2 --waive-osp --no-pid-baseline --max-evals 60 \
  --report reports/paper/tuning-type2.md
# Robustness: 32 samples of payload, link masses, torque limits and noise seed, 3 controllers on
# the same samples (96 simulations, about 75 s of CPU per core on 2 cores). The PID is the one
# tuned above for the normal torque limits of paper-noise (the hand-picked gains if that tuning
# found none).
campaign_pid=()
[ -s reports/paper/tuning-pid-normal.json ] &&
  campaign_pid=(--pid-normal reports/paper/tuning-pid-normal.json)
run ermcsi-tune campaign --scenario paper-noise --controller type1,type2,pid --samples 32 \
  --threads "$(nproc)" --require iae=2.5 --require max_sink_theta1=0.2 "${campaign_pid[@]}" \
  --report reports/paper/robustness.md
# The shipped robots (robots/*.urdf): design, filter verdicts as above, and the closed loop.
for urdf in robots/*.urdf; do
  name=$(basename "$urdf" .urdf)
  run ermcsi-design synthesize --robot "$urdf" --report "reports/robots/$name/design.md"
  run ermcsi-tune robot-report --robot "$urdf" --report "reports/robots/$name/simulation.md"
done
exit $status
