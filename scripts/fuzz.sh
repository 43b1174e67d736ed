#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan, libraries instrumented)
# and runs each for a bounded time; fails on any crash, sanitizer report, leak or timeout.
#   scripts/fuzz.sh                  # every target, 30 s each
#   scripts/fuzz.sh 20               # 20 s each
#   scripts/fuzz.sh 600 png jpeg     # only these targets
#   scripts/fuzz.sh --list           # the target names
# The seed corpus is written into the build dir from the small fixtures of the tree
# (rbslam_fuzz_seeds); what the fuzzer finds is kept in <build>/corpus/<target> for the next run,
# crash inputs in <build>/artifacts/. Prints runs, coverage (cov: edges, ft: features) and the
# corpus size per target. Needs clang++ and libFuzzer (Debian: clang, libclang-rt-14-dev); without
# them it says so and exits 0 (skipped).
# Environment: RBSLAM_BUILD_ROOT (default <repo>/build-matrix; the build is <root>/fuzz),
# RBSLAM_JOBS (build jobs, default 2), RBSLAM_FUZZ_PARALLEL (targets run at once, default 1),
# RBSLAM_FUZZ_ARGS (extra libFuzzer flags, e.g. -runs=1000000).
set -uo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_ROOT=${RBSLAM_BUILD_ROOT:-$ROOT/build-matrix}
DIR=$BUILD_ROOT/fuzz
JOBS=${RBSLAM_JOBS:-2}
SECONDS_EACH=30
ALL=(carmen breezy line_reader_plain line_reader_gzip matches png jpeg pnm ground_truth euroc landmarks)

targets=()
for arg in "$@"; do
  case $arg in
    -h|--help) sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --list) printf '%s\n' "${ALL[@]}"; exit 0 ;;
    ''|*[!0-9]*)
      if [[ " ${ALL[*]} " != *" $arg "* ]]; then
        echo "fuzz.sh: unknown target '$arg' (known: ${ALL[*]})" >&2; exit 2
      fi
      targets+=("$arg") ;;
    *) SECONDS_EACH=$arg ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=("${ALL[@]}")

skip() { echo "fuzz.sh: SKIPPED: $*"; exit 0; }
command -v clang++ >/dev/null 2>&1 || skip "no clang++ (Debian: apt-get install clang libclang-rt-14-dev)"
command -v clang >/dev/null 2>&1 || skip "no clang"

mkdir -p "$DIR"
GENERATOR=(-G "Unix Makefiles")
command -v ninja >/dev/null 2>&1 && GENERATOR=(-G Ninja)
if ! cmake -S "$ROOT" -B "$DIR" "${GENERATOR[@]}" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
     -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
     "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1" -DRBSLAM_SANITIZE=ON -DRBSLAM_FUZZ=ON \
     -DRBSLAM_BUILD_TESTS=ON -DRBSLAM_BUILD_EXAMPLES=OFF >"$DIR/configure.log" 2>&1; then
  tail -n 30 "$DIR/configure.log"; echo "fuzz.sh: configure failed (log: $DIR/configure.log)" >&2; exit 1
fi
[ -f "$DIR/tests/fuzz/targets.txt" ] ||
  skip "clang++ cannot link -fsanitize=fuzzer (libFuzzer missing; Debian: apt-get install libclang-rt-14-dev)"

build_targets=(rbslam_fuzz_seeds)
for t in "${targets[@]}"; do build_targets+=("rbslam_fuzz_$t"); done
start=$(date +%s)
if ! cmake --build "$DIR" -j "$JOBS" --target "${build_targets[@]}" >"$DIR/build.log" 2>&1; then
  grep -E -m 30 -B 2 -A 6 "error" "$DIR/build.log" || tail -n 30 "$DIR/build.log"
  echo "fuzz.sh: build failed (log: $DIR/build.log)" >&2; exit 1
fi
echo "fuzz.sh: built ${#targets[@]} targets in $(( $(date +%s) - start )) s ($DIR)"
rm -rf "$DIR/seeds"
"$DIR/tests/fuzz/rbslam_fuzz_seeds" "$DIR/seeds" "$ROOT" || { echo "fuzz.sh: seeds failed" >&2; exit 1; }
mkdir -p "$DIR/artifacts"

# One target: libFuzzer with the kept corpus and the seeds; rc in $DIR/<target>.rc.
run_one() {
  local t=$1 corpus=$DIR/corpus/$1 extra=()
  mkdir -p "$corpus" "$DIR/seeds/$t"
  case $t in line_reader_*) extra=(-max_len=20000) ;; esac  # beyond the 16 KB line limit
  # One process per target (-jobs/-workers unset); -timeout: a hang of 10 s is a failure.
  "$DIR/tests/fuzz/rbslam_fuzz_$t" "$corpus" "$DIR/seeds/$t" -max_total_time="$SECONDS_EACH" \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$DIR/artifacts/$t-" \
    "${extra[@]}" ${RBSLAM_FUZZ_ARGS:-} >"$DIR/$t.log" 2>&1
  echo $? >"$DIR/$t.rc"
}
# RBSLAM_FUZZ_PARALLEL targets at a time (default 1; test.sh runs RBSLAM_JOBS).
PARALLEL=${RBSLAM_FUZZ_PARALLEL:-1}
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$PARALLEL" ]; do wait -n; done
  rm -f "$DIR/$t.rc"
  run_one "$t" &
done
wait

failed=0
declare -A RES RUNS COV FT CORP
for t in "${targets[@]}"; do
  log=$DIR/$t.log
  rc=$(cat "$DIR/$t.rc" 2>/dev/null || echo 99)
  RUNS[$t]=$(grep -o "stat::number_of_executed_units: [0-9]*" "$log" | awk '{print $2}' | tail -n 1)
  last=$(grep -E "^#[0-9]+.*cov: [0-9]+" "$log" | tail -n 1)
  COV[$t]=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  FT[$t]=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  CORP[$t]=$(sed -n 's/.* corp: \([0-9]*\/[0-9]*[a-zA-Z]*\).*/\1/p' <<<"$last")
  if [ "$rc" -eq 0 ]; then RES[$t]=ok; else
    RES[$t]="FAILED (rc $rc)"; failed=$((failed + 1))
    echo "=================================================================== $t: failed, log $log"
    grep -E -m 1 -A 25 "ERROR: |runtime error|==ERROR|deadly signal|Timeout|out-of-memory" "$log" || tail -n 30 "$log"
    ls "$DIR/artifacts/$t-"* 2>/dev/null | head -n 3
  fi
done

echo
printf '%-18s %-14s %12s %8s %8s %12s\n' target result runs cov ft corpus
for t in "${targets[@]}"; do
  printf '%-18s %-14s %12s %8s %8s %12s\n' "$t" "${RES[$t]}" "${RUNS[$t]:-?}" "${COV[$t]:-?}" \
    "${FT[$t]:-?}" "${CORP[$t]:-?}"
done
echo "fuzz: ${#targets[@]} targets, ${SECONDS_EACH} s each, $failed failed"
[ $failed -eq 0 ]
