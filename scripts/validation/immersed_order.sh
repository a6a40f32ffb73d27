#!/usr/bin/env bash
# Order of convergence of the two immersed-boundary methods ([immersed] method = "stair_step" and
# "sharp", flow/sharp_forcing.hpp): the sphere at Re 100 and the cylinder at Re 100 of
# examples/validation at 8-32 cells per diameter, run with the real fast-flow, then
# scripts/validation/immersed_order.py writes docs/validation/immersed-order.md and its plots.
#   scripts/validation/immersed_order.sh [BUILD_DIR] [OUT_DIR]      (run from the project root)
# BUILD_DIR defaults to build, OUT_DIR to /tmp/fast-immersed-order.
# Environment: THREADS (OpenMP threads per run, default 2), RES_sphere, RES_cylinder (cells per
# diameter), METHODS (default "stair_step sharp"), ANALYSE_ONLY=1.
# A run whose summary.json says "completed" is not repeated. Cost on 2 cores: about 25 minutes.
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-/tmp/fast-immersed-order}
THREADS=${THREADS:-2}
METHODS=${METHODS:-"stair_step sharp"}
: "${RES_sphere:=8 12 16 24 32}"
: "${RES_cylinder:=8 16 24 32}"
FLOW="$BUILD/bin/fast-flow"

run_case() {  # method case res
  local method=$1 name=$2 res=$3
  local dir="$OUT/$method/$name-$res"
  if [[ -f "$dir/summary.json" ]] && grep -q '"status": "completed"' "$dir/summary.json"; then return 0; fi
  local h
  h=$(python3 -c "print(repr(1.0 / $res))")
  local args=(--set "grid.x.spacing_m=$h" --set "grid.y.spacing_m=$h" --set "immersed.method=$method")
  [[ $name == sphere-* ]] && args+=(--set "grid.z.spacing_m=$h" --set "time.end_s=25")
  [[ $method == sharp ]] && args+=(--set "forces.surface_check=true")
  mkdir -p "$OUT/$method"
  rm -rf "$dir"
  echo "run $name ($method) at $res cells/D -> $dir"
  OMP_NUM_THREADS="$THREADS" /usr/bin/time -f "%U %S %e" -o "$dir.time" \
    "$FLOW" "examples/validation/$name/case.toml" -o "$dir" --no-progress -q "${args[@]}" || echo "run $name $res failed"
}

if [[ "${ANALYSE_ONLY:-0}" != 1 ]]; then
  # cheap runs first, so that a cut-short sweep still has its coarse grids
  for res in $(printf '%s\n' $RES_sphere $RES_cylinder | sort -n -u); do
    for method in $METHODS; do
      [[ " $RES_sphere " == *" $res "* ]] && run_case "$method" sphere-re100 "$res"
      [[ " $RES_cylinder " == *" $res "* ]] && run_case "$method" cylinder-re100 "$res"
    done
  done
fi
python3 scripts/validation/immersed_order.py "$OUT" docs/validation
