#!/usr/bin/env bash
# Build the libFuzzer harnesses (clang, ASan + UBSan, in ./build-fuzz) and run each for N seconds,
# one at a time (one fuzzer process, one worker), from its committed corpus bench/fuzz/corpus/<name>/.
# Prints per harness: executions, exec/s, coverage (cov, ft: libFuzzer's last report), corpus size
# after minimisation (-merge=1) and the findings (crash-*, oom-*, timeout-*, leak-* files).
#   bash bench/fuzz/run.sh              # every harness, 600 s each
#   bash bench/fuzz/run.sh 30 stl obj   # 30 s each, these harnesses only
#   FAST_FUZZ_UPDATE=1 bash bench/fuzz/run.sh 60 stl   # then replace the committed corpus by the
#                                       # minimised one, its smallest files up to FAST_FUZZ_CORPUS_KB
#                                       # (default 24) KB (seeds and reproducers are kept)
#   FAST_FUZZ_NO_BUILD=1 ...           # run the harnesses as built
#   FAST_FUZZ_TIMEOUT=60 ...           # seconds one input may take (default 10)
# Work files: build-fuzz/fuzz-out/<name>/ (log, growing corpus, minimised corpus, findings).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-600}
shift || true
all=(config flow_case aero_model pose equipment aero_configuration stl obj checkpoint run_descriptor forces csv)
names=("$@")
((${#names[@]})) || names=("${all[@]}")
jobs=${FAST_JOBS:-1}
build=${FAST_FUZZ_BUILD_DIR:-build-fuzz}
export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1

if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DFAST_FUZZ=ON -DFAST_UNIT_ONLY=ON -DFAST_BUILD_TESTS=OFF \
    -DFAST_BUILD_BENCH=OFF >"$build.cmake.log" 2>&1 || { cat "$build.cmake.log" >&2; exit 1; }
fi
targets=()
for n in "${names[@]}"; do targets+=("fuzz_$n"); done
[ -n "${FAST_FUZZ_NO_BUILD:-}" ] || cmake --build "$build" -j "$jobs" --target "${targets[@]}" -- --quiet

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
printf '%-19s %6s %10s %8s %6s %6s %7s %9s %s\n' harness s execs exec/s cov ft corpus bytes findings
status=0
for n in "${names[@]}"; do
  out=$build/fuzz-out/$n
  rm -rf "$out/corpus" "$out/min"
  mkdir -p "$out/corpus" "$out/min" "$out/findings"
  cp bench/fuzz/corpus/"$n"/* "$out/corpus/" 2>/dev/null || true
  start=$(date +%s)
  "$build/bin/fuzz_$n" "$out/corpus" -max_total_time="$seconds" -timeout="${FAST_FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/findings/" >"$out/log" 2>&1 || status=1
  took=$(( $(date +%s) - start ))
  "$build/bin/fuzz_$n" -merge=1 "$out/min" "$out/corpus" >"$out/merge.log" 2>&1 || true
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$out/log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$out/log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  files=$(find "$out/min" -type f | wc -l)
  bytes=$(du -sb "$out/min" | cut -f1)
  findings=$(find "$out/findings" -type f | wc -l)
  printf '%-19s %6s %10s %8s %6s %6s %7s %9s %s\n' "$n" "$took" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" \
    "$files" "$bytes" "$findings"
  if [ -n "${FAST_FUZZ_UPDATE:-}" ]; then
    # the minimised corpus replaces the fuzzer's files; seeds (seed_*) and reproducers (crash_*) stay
    find bench/fuzz/corpus/"$n" -type f ! -name 'seed_*' ! -name 'crash_*' -delete
    # (libFuzzer names its files by the SHA-1 of their content: a kept file is not copied again)
    kept=$(for f in bench/fuzz/corpus/"$n"/*; do
      if [ -e "$f" ]; then sha1sum "$f" | cut -d' ' -f1; fi; done)
    # smallest first, up to FAST_FUZZ_CORPUS_KB (default 24) per harness: the committed corpora stay
    # a few hundred KB in all
    budget=$(( ${FAST_FUZZ_CORPUS_KB:-24} * 1024 ))
    while read -r size f; do
      grep -qx "$(basename "$f")" <<<"$kept" && continue
      (( budget >= size )) || break
      cp "$f" bench/fuzz/corpus/"$n"/
      budget=$(( budget - size ))
    done < <(find "$out/min" -type f -printf '%s %p\n' | sort -n)
  fi
done
echo "fuzz: logs and findings in $build/fuzz-out/<harness>/"
exit $status
