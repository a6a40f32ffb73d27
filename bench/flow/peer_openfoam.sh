#!/usr/bin/env bash
# Side-by-side timing of the 3-D Taylor-Green vortex at Re = 1600: OpenFOAM's
# pimpleFoam (Debian 12's `openfoam` package, v1912) on the case in ../shared/peers/openfoam-tgv,
# then FAST's step on the same grid and thread count, in one go, so that both see the same machine.
#   bash bench/flow/peer_openfoam.sh [N=128] [THREADS=2] [BUILD_DIR=build]
# Needs `apt-get install openfoam` (not a FAST dependency: a peer for comparison only). Prints both
# results and the ratio; the machine should be otherwise idle (check the STREAM triad column).
set -euo pipefail
cd "$(dirname "$0")/../.."
N=${1:-128}; NP=${2:-2}; BUILD=${3:-build}
peer=../shared/peers/openfoam-tgv
[ -x "$peer/Allrun" ] || [ -f "$peer/Allrun" ] || { echo "error: $peer/Allrun not found (the shared peers folder)" >&2; exit 1; }
command -v pimpleFoam >/dev/null || { echo "error: pimpleFoam not found: apt-get install openfoam" >&2; exit 1; }
[ -x "$BUILD/bin/bench_step" ] || { echo "error: $BUILD/bin/bench_step not built (cmake -DFAST_BUILD_BENCH=ON)" >&2; exit 1; }
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
RUNDIR=${RUNDIR:-/tmp/of-tgv} bash "$peer/Allrun" "$N" "$NP" | tee /tmp/peer-openfoam.txt
of_ns=$(sed -n 's/.* \([0-9.]*\) ns\/cell\/step,.*/\1/p' /tmp/peer-openfoam.txt | head -1)
if [ "$N" = 128 ]; then small=(); else small=(--small); fi
"$BUILD/bin/bench_step" --case tgv128 --threads "$NP" --steps 20 "${small[@]}" | tee /tmp/peer-fast.txt
fast_ns=$(awk -F'|' '$2 ~ /tgv128/ {gsub(/ /,"",$4); print $4}' /tmp/peer-fast.txt | tail -1)
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
awk -v a="$of_ns" -v b="$fast_ns" 'BEGIN{printf "pimpleFoam %.1f ns/cell/step, FAST %.1f ns/cell/step: FAST is %.1fx faster\n", a, b, a/b}'
