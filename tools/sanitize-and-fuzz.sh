#!/usr/bin/env bash
# The sanitizer build of the unit tests and the fuzz targets (docs/testing.md): CI runs this after
# the README's test command. Stages, in order (default: all of them):
#   deps   apt-get install clang and its sanitizer/libFuzzer runtimes (as root, else sudo)
#   build  configure and build $BUILD_DIR with clang, ASan + UBSan (UB fatal), libFuzzer and
#          the invariant checks (HAPTICTWIN_CHECK_INVARIANTS); DocsExamples' timeout for a
#          build about 2.2x slower (tests/CMakeLists.txt)
#   test   ctest in $BUILD_DIR, except the tests that cannot run there (EXCLUDED_TESTS)
#   fuzz   each fuzz target for FUZZ_SECONDS with its seed corpora; any finding fails
# Usage: tools/sanitize-and-fuzz.sh [STAGE...] [fuzz_TARGET...]
#   e.g. tools/sanitize-and-fuzz.sh build fuzz_urdf    (build, then only that fuzzer)
# Environment: HAPTICTWIN_FUZZ_SECONDS (60), HAPTICTWIN_SANITIZE_BUILD_DIR (build-sanitize).
# Exit status: 0 only if every stage run passed. A fuzz finding is kept in
# $BUILD_DIR/fuzz-work/findings/<target>/ and replayed by: $BUILD_DIR/bin/<target> <file>.
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${HAPTICTWIN_SANITIZE_BUILD_DIR:-build-sanitize}
FUZZ_SECONDS=${HAPTICTWIN_FUZZ_SECONDS:-60}
JOBS=$(nproc)
WORK="$BUILD_DIR/fuzz-work"

# Not run in the sanitizer build, and why (docs/testing.md):
#   BrowserView, DesktopViewScreenshot: need a browser / an X server and web/dist; they test the
#     views' pixels, not memory safety, and run in the normal build.
#   InstallAndFindPackage: builds a consumer with the default compiler and no sanitizer runtime
#     against our instrumented library, which cannot link.
#   SlurmArray: tests the sbatch script on a real Slurm; its jobs run haptictwin-batch, whose
#     code the unit tests and fuzzers cover here.
EXCLUDED_TESTS='^(BrowserView|DesktopViewScreenshot|InstallAndFindPackage|SlurmArray)$'

# Per fuzz target: -max_len (bytes; above every seed, and large enough for the known hostile
# shapes: deep nesting, many attributes, long lines) and its seed directories. The per-input
# -timeout, -rss_limit_mb and -malloc_limit_mb are common (docs/limits.md derives them).
declare -A MAX_LEN=([fuzz_urdf]=262144 [fuzz_timed_csv]=16384 [fuzz_manifest]=8192
                    [fuzz_protocol]=512)
declare -A SEED_DIRS=([fuzz_urdf]="fuzz/corpus/urdf models $WORK/urdf-seeds"
                      [fuzz_timed_csv]="fuzz/corpus/timed_csv"
                      [fuzz_manifest]="fuzz/corpus/manifest"
                      [fuzz_protocol]="fuzz/corpus/protocol $WORK/protocol-seeds")
FUZZ_TARGETS=(fuzz_urdf fuzz_timed_csv fuzz_manifest fuzz_protocol)
FUZZ_TIMEOUT_S=10
FUZZ_RSS_MB=2048

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_init_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# A leak of Simbody's, once per contact engine, explained in the file.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tools/lsan-suppressions.txt:print_suppressions=0}

log() { echo "[sanitize-and-fuzz] $*"; }

stage_deps() {
  local sudo=
  [[ $(id -u) -eq 0 ]] || sudo=sudo
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    clang libclang-rt-14-dev >/dev/null
}

stage_build() {
  cmake -S . -B "$BUILD_DIR" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHAPTICTWIN_SANITIZE=ON -DHAPTICTWIN_FUZZ=ON -DHAPTICTWIN_CHECK_INVARIANTS=ON \
    -DHAPTICTWIN_BUILD_BENCHMARKS=OFF -DHAPTICTWIN_DOCS_EXAMPLES_TIMEOUT=1200 >/dev/null &&
    cmake --build "$BUILD_DIR" -j"$JOBS"
}

stage_test() {
  ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS" -E "$EXCLUDED_TESTS"
}

# Runs one fuzz target for FUZZ_SECONDS; returns non-zero on a finding.
fuzz_one() {
  local t=$1 corpus="$WORK/corpus/$1" findings="$WORK/findings/$1"
  mkdir -p "$corpus" "$findings"
  # shellcheck disable=SC2086  # SEED_DIRS holds a list of directories
  "$BUILD_DIR/bin/$t" -max_total_time="$FUZZ_SECONDS" -max_len="${MAX_LEN[$t]}" \
    -timeout="$FUZZ_TIMEOUT_S" -rss_limit_mb="$FUZZ_RSS_MB" -malloc_limit_mb="$FUZZ_RSS_MB" \
    -artifact_prefix="$findings/" -print_final_stats=1 "$corpus" ${SEED_DIRS[$t]} \
    >"$WORK/$t.log" 2>&1
}

stage_fuzz() {
  local targets=("$@") failed=0
  [[ ${#targets[@]} -gt 0 ]] || targets=("${FUZZ_TARGETS[@]}")
  mkdir -p "$WORK/protocol-seeds" || return 1
  "$BUILD_DIR/bin/haptictwin-fuzz-protocol-seeds" "$WORK/protocol-seeds" || return 1
  # Issue 13's hostile shapes, too big to commit (~240 KB each): 80,000 unclosed elements, and
  # 25,000 attributes on one element; each must be refused fast.
  mkdir -p "$WORK/urdf-seeds" || return 1
  { printf '<robot name="n">'; printf '<x>%.0s' {1..80000}; } >"$WORK/urdf-seeds/deep-nesting.urdf"
  { printf '<robot name="m"><link name="a"'; for i in {1..25000}; do printf ' a%d=""' "$i"; done
    printf '/></robot>\n'; } >"$WORK/urdf-seeds/many-attributes.urdf"
  for t in "${targets[@]}"; do
    local start=$SECONDS
    if fuzz_one "$t"; then
      log "$t: clean for ${FUZZ_SECONDS} s ($(grep -o 'stat::number_of_executed_units: [0-9]*' \
        "$WORK/$t.log" | grep -o '[0-9]*$') inputs, $((SECONDS - start)) s)"
    else
      failed=1
      log "$t: FINDING after $((SECONDS - start)) s; the end of $WORK/$t.log:"
      grep -E 'FUZZ FINDING|ERROR: |SUMMARY: |runtime error|Test unit written' "$WORK/$t.log" |
        head -20
    fi
  done
  return "$failed"
}

stages=()
targets=()
for arg in "$@"; do
  case "$arg" in
    deps | build | test | fuzz) stages+=("$arg") ;;
    fuzz_*) targets+=("$arg") ;;
    *) echo "usage: $0 [deps|build|test|fuzz]... [fuzz_TARGET...]" >&2; exit 2 ;;
  esac
done
if [[ ${#stages[@]} -eq 0 ]]; then
  if [[ ${#targets[@]} -gt 0 ]]; then stages=(fuzz); else stages=(deps build test fuzz); fi
fi

status=0
for s in "${stages[@]}"; do
  start=$SECONDS
  log "stage $s ..."
  if [[ $s == fuzz ]]; then
    stage_fuzz "${targets[@]}" || status=1
  else
    "stage_$s" || { status=1; log "stage $s FAILED"; [[ $s == test ]] || break; }
  fi
  log "stage $s: $((SECONDS - start)) s"
done
exit "$status"
