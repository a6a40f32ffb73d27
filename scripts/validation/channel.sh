#!/usr/bin/env bash
# Turbulent channel at Re_tau = 180: Vreman and dynamic Vreman LES on the benchmark grid of
# examples/validation/channel-retau180/case.toml (64 x 48 x 64) and on a finer one (96 x 48 x 96),
# compared with Moser, Kim & Mansour (1999); writes docs/validation/channel.md and its SVG plots
# (scripts/validation/channel_report.py).
#
#   scripts/validation/channel.sh [BUILD_DIR] [OUT_DIR]     (from the project root)
#
# 64 x 48 x 64:
# 1. Vreman from the initial condition (Reichardt profile + streaks + vortices) to t = 70 h/u_tau,
#    averages over 30-70.
# 2. Vreman continued from its t = 70 field to t = 110 with averages over 72-110 (stationary).
# 3. Dynamic Vreman restarted from the developed Vreman field at t = 70 (a copy of its folder), to
#    t = 105, averages over 80-105 (statistics.start_s after the checkpoint drops the Vreman averages).
#    From the initial condition the dynamic model does not trip at this resolution: its global
#    coefficient rises to 0.2-0.4 on the transitional field (history.csv, sgs_coefficient) and the
#    flow relaminarizes; see docs/validation/channel.md.
# 96 x 48 x 96 (dx+ = 11.8, dz+ = 5.9; CHANNEL_FINE=0 skips it):
# 4. Vreman from the initial condition to t = 40 (fine-spinup), then from that field Vreman and
#    dynamic Vreman at once to t = 80, both averaged over 45-80 (fine-vreman, fine-dynamic-vreman).
# One thread per run (each behind the prefix HEAVY when it is set, e.g. a CPU-slot semaphore). Extra
# fast-flow settings for all runs: CHANNEL_SET="--set time.cfl=0.6 ...". An interrupted run
# continues from its checkpoint with CHANNEL_RESTART=1.
# Cost (1 thread, 2026-12-13, after the gradient kernel of sgs_gradient_kernel.hpp): about 200-250
# ns of CPU per cell per step for Vreman, ~320 for dynamic Vreman; 64 x 48 x 64 (196,608 cells) at
# dt ~ 0.0026 h/u_tau: ~27,000 steps to t = 70 (~20 CPU min) and ~15,000 for each continuation;
# 96 x 48 x 96 (442,368 cells) at dt ~ 0.0018: ~22,000 steps to t = 40 (~40 CPU min), ~20,000 for
# each continuation (~40 and ~55 CPU min).
set -euo pipefail
build=${1:-build}
out=${2:-/tmp/fast-channel-validation}
case_file=examples/validation/channel-retau180/case.toml
mkdir -p "$out"
# HEAVY: a prefix for every run (e.g. a CPU-slot semaphore on a shared machine); env: run directly
# shellcheck disable=SC2206
heavy=(${HEAVY:-env})
# shellcheck disable=SC2206
extra=(${CHANNEL_SET:-})

restart=()
[[ "${CHANNEL_RESTART:-0}" == 1 && -f "$out/vreman/checkpoint.bin" ]] && restart=(--restart)
if ! grep -qs '"status": "completed"' "$out/vreman/summary.json"; then
  "${heavy[@]}" OMP_NUM_THREADS=1 /usr/bin/time -v "$build/bin/fast-flow" "$case_file" --set 'les.model="vreman"' \
    --set time.end_s=70 --set statistics.start_s=30 "${extra[@]}" "${restart[@]}" -o "$out/vreman" --no-progress -q \
    > "$out/vreman.log" 2>&1
fi

# run_from(SRC NAME MODEL END START [--set ...]): the field of the completed run OUT/SRC, copied to
# OUT/NAME and run on to t = END with the model MODEL, averages from START (after SRC's end time:
# the copied averages are dropped)
run_from() {
  local src=$1 name=$2 model=$3 end=$4 start=$5
  shift 5
  local restart=()
  if [[ "${CHANNEL_RESTART:-0}" == 1 && -f "$out/$name/checkpoint.bin" ]]; then
    restart=(--restart)
  elif ! grep -qs '"status": "completed"' "$out/$name/summary.json"; then
    rm -rf "${out:?}/$name"
    cp -r "$out/$src" "$out/$name"
    rm -f "$out/$name/summary.json"
    restart=(--restart)
  fi
  if ! grep -qs '"status": "completed"' "$out/$name/summary.json"; then
    "${heavy[@]}" OMP_NUM_THREADS=1 /usr/bin/time -v "$build/bin/fast-flow" "$case_file" --set "les.model=\"$model\"" \
      --set "time.end_s=$end" --set "statistics.start_s=$start" "$@" "${extra[@]}" "${restart[@]}" -o "$out/$name" \
      --no-progress -q > "$out/$name.log" 2>&1
  fi
}
# 2. Vreman on to t = 110, averaged over 72-110, after the slow drift of the bulk velocity that the
#    first window (30-70) still contains; 3. dynamic Vreman (both at once, one thread each)
run_from vreman vreman-long vreman 110 72 &
run_from vreman dynamic-vreman dynamic-vreman 105 80 &
wait

reports=("Vreman, averages 30-70=$out/vreman" "Vreman, averages 72-110=$out/vreman-long" "dynamic Vreman=$out/dynamic-vreman")
if [[ "${CHANNEL_FINE:-1}" == 1 ]]; then
  # 4. the finer grid: spin-up with Vreman to t = 40, then both models to t = 80 from that field
  fine=(--set grid.x.cells=96 --set grid.z.cells=96)
  restart=()
  [[ "${CHANNEL_RESTART:-0}" == 1 && -f "$out/fine-spinup/checkpoint.bin" ]] && restart=(--restart)
  if ! grep -qs '"status": "completed"' "$out/fine-spinup/summary.json"; then
    "${heavy[@]}" OMP_NUM_THREADS=1 /usr/bin/time -v "$build/bin/fast-flow" "$case_file" --set 'les.model="vreman"' \
      --set time.end_s=40 --set statistics.start_s=30 "${fine[@]}" "${extra[@]}" "${restart[@]}" -o "$out/fine-spinup" \
      --no-progress -q > "$out/fine-spinup.log" 2>&1
  fi
  run_from fine-spinup fine-vreman vreman 80 45 "${fine[@]}" &
  run_from fine-spinup fine-dynamic-vreman dynamic-vreman 80 45 "${fine[@]}" &
  wait
  reports+=("Vreman, averages 45-80=$out/fine-vreman" "dynamic Vreman, averages 45-80=$out/fine-dynamic-vreman")
fi

python3 scripts/validation/channel_report.py docs/validation/channel.md "${reports[@]}"
