#!/usr/bin/env bash
# Flow past bodies: run the validation cases of examples/validation/{sphere-re100,
# sphere-re300, cylinder-re100, cylinder-re3900} at several resolutions (cells per diameter D) with
# the real fast-flow, then compute C_d, C_l, St and the recirculation length L_r, a Richardson
# grid-convergence estimate, and write docs/validation/bodies.md with its SVG plots.
#   scripts/validation/bodies.sh [BUILD_DIR] [OUT_DIR]      (run from the project root)
# BUILD_DIR defaults to build-bodies, OUT_DIR to /tmp/fast-bodies-validation.
# Environment:
#   THREADS          OpenMP threads per run (default 1)
#   CASES            which cases (default: all four)
#   RES_<case>       cells per diameter to run, e.g. RES_sphere_re100="12.5 16 20"
#   END_<case>       simulated time (s = D/U) overriding the case's time.end_s
#   HEAVY            a prefix for every run (e.g. /work/notes/heavy on the shared machine)
#   ANALYSE_ONLY=1   only re-analyse the runs already in OUT_DIR
# A run whose OUT_DIR/<case>-<res>/summary.json says "completed" is not repeated.
# Cost: about 150-300 ns per cell per step per thread without a subgrid model (3-10x more with
# Vreman), dt from CFL 0.75; the cell counts are in the table of docs/validation/bodies.md.
set -euo pipefail
BUILD=${1:-build-bodies}
OUT=${2:-/tmp/fast-bodies-validation}
THREADS=${THREADS:-1}
FLOW="$BUILD/bin/fast-flow"
CASES=${CASES:-"cylinder-re100 sphere-re100 sphere-re300 cylinder-re3900"}
: "${RES_cylinder_re100:=16 24 32}"
: "${RES_sphere_re100:=12.5 16 20}"
: "${RES_sphere_re300:=12.5 20}"
: "${RES_cylinder_re3900:=8 16 24}"
# the drag of the steady Re 100 sphere changes by < 0.1 % after t = 15 (runs of 2026-12-13 used 25)
: "${END_sphere_re100:=25}"
HEAVY=${HEAVY:-env}  # env: run directly
mkdir -p "$OUT"

run_case() {  # case res
  local name=$1 res=$2
  local dir="$OUT/$name-$res"
  if [[ -f "$dir/summary.json" ]] && grep -q '"status": "completed"' "$dir/summary.json"; then return 0; fi
  local h
  h=$(python3 -c "print(repr(1.0 / $res))")
  local args=(--set "grid.x.spacing_m=$h" --set "grid.y.spacing_m=$h")
  [[ $name == sphere-* ]] && args+=(--set "grid.z.spacing_m=$h")
  # the Re 3900 LES is refined in the span too, at a fixed aspect dz = (pi/2) h: 2 res cells over
  # the span of pi D (32 at the case's 16 cells/D). With the span's 32 cells kept at 32 cells/D
  # (dz = pi h) the wake stayed nearly two-dimensional (docs/validation/bodies.md)
  [[ $name == cylinder-re3900 ]] && args+=(--set "grid.z.cells=$(python3 -c "print(round(2 * $res))")")
  local endvar="END_${name//-/_}"
  [[ -n "${!endvar:-}" ]] && args+=(--set "time.end_s=${!endvar}")
  rm -rf "$dir"
  echo "run $name at $res cells/D -> $dir"
  # CPU time of the run (user + system) from /usr/bin/time, for the table
  $HEAVY OMP_NUM_THREADS="$THREADS" /usr/bin/time -f "%U %S %e" -o "$dir.time" \
    "$FLOW" "examples/validation/$name/case.toml" -o "$dir" --no-progress -q "${args[@]}" || echo "run $name $res failed"
}

if [[ "${ANALYSE_ONLY:-0}" != 1 ]]; then
  for name in $CASES; do
    resvar="RES_${name//-/_}"
    for res in ${!resvar}; do run_case "$name" "$res"; done
  done
fi

python3 scripts/validation/bodies_analyse.py "$OUT" docs/validation
