#!/usr/bin/env bash
# Turbulent channel at Re_tau = 180: Vreman and dynamic Vreman LES at the benchmark resolution of
# examples/validation/channel-retau180/case.toml (64 x 48 x 64), compared with Moser, Kim & Mansour
# (1999); writes docs/validation/channel.md and its SVG plots (scripts/validation/channel_report.py).
#
#   scripts/validation/channel.sh [BUILD_DIR] [OUT_DIR]     (from the project root)
#
# 1. Vreman from the initial condition (Reichardt profile + streaks + vortices) to t = 70 h/u_tau,
#    averages over 30-70.
# 2. Vreman continued from its t = 70 field to t = 110 with averages over 72-110 (stationary).
# 3. Dynamic Vreman restarted from the developed Vreman field at t = 70 (a copy of its folder), to
#    t = 105, averages over 80-105 (statistics.start_s after the checkpoint drops the Vreman averages).
#    From the initial condition the dynamic model does not trip at this resolution: its global
#    coefficient rises to 0.2-0.4 on the transitional field (history.csv, sgs_coefficient) and the
#    flow relaminarizes; see docs/validation/channel.md.
# One thread per run (through the CPU-slot semaphore /work/notes/heavy when it exists). Extra
# fast-flow settings for both runs: CHANNEL_SET="--set grid.x.cells=32 ...". An interrupted run
# continues from its checkpoint with CHANNEL_RESTART=1.
# Cost (1 thread, 2026-12-13, after the gradient kernel of sgs_gradient_kernel.hpp): about 200-400
# ns of CPU per cell per step; 196,608 cells at dt ~ 0.0028 h/u_tau: ~25,000 steps for Vreman
# (~30 CPU min) and ~12,500 for the dynamic continuation.
set -euo pipefail
build=${1:-build}
out=${2:-/tmp/fast-channel-validation}
case_file=examples/validation/channel-retau180/case.toml
mkdir -p "$out"
heavy=()
[[ -x /work/notes/heavy ]] && heavy=(/work/notes/heavy)
# shellcheck disable=SC2206
extra=(${CHANNEL_SET:-})

restart=()
[[ "${CHANNEL_RESTART:-0}" == 1 && -f "$out/vreman/checkpoint.bin" ]] && restart=(--restart)
if ! grep -qs '"status": "completed"' "$out/vreman/summary.json"; then
  "${heavy[@]}" OMP_NUM_THREADS=1 /usr/bin/time -v "$build/bin/fast-flow" "$case_file" --set 'les.model="vreman"' \
    --set time.end_s=70 --set statistics.start_s=30 "${extra[@]}" "${restart[@]}" -o "$out/vreman" --no-progress -q \
    > "$out/vreman.log" 2>&1
fi

# continue(NAME MODEL END START): the developed Vreman field at t = 70, copied to OUT/NAME and run
# on to t = END with the model MODEL, averages from START (> 70: the copied averages are dropped)
continue_from_vreman() {
  local name=$1 model=$2 end=$3 start=$4
  local restart=()
  if [[ "${CHANNEL_RESTART:-0}" == 1 && -f "$out/$name/checkpoint.bin" ]]; then
    restart=(--restart)
  elif ! grep -qs '"status": "completed"' "$out/$name/summary.json"; then
    rm -rf "${out:?}/$name"
    cp -r "$out/vreman" "$out/$name"
    rm -f "$out/$name/summary.json"
    restart=(--restart)
  fi
  if ! grep -qs '"status": "completed"' "$out/$name/summary.json"; then
    "${heavy[@]}" OMP_NUM_THREADS=1 /usr/bin/time -v "$build/bin/fast-flow" "$case_file" --set "les.model=\"$model\"" \
      --set "time.end_s=$end" --set "statistics.start_s=$start" "${extra[@]}" "${restart[@]}" -o "$out/$name" \
      --no-progress -q > "$out/$name.log" 2>&1
  fi
}
# 2. Vreman on to t = 110, averaged over 72-110, after the slow drift of the bulk velocity that the
#    first window (30-70) still contains; 3. dynamic Vreman (both at once, one thread each)
continue_from_vreman vreman-long vreman 110 72 &
continue_from_vreman dynamic-vreman dynamic-vreman 105 80 &
wait

python3 scripts/validation/channel_report.py docs/validation/channel.md \
  "Vreman, averages 30-70=$out/vreman" "Vreman, averages 72-110=$out/vreman-long" "dynamic Vreman=$out/dynamic-vreman"
