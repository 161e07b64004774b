#!/usr/bin/env bash
# Runs every fuzz target for a while (README "Bad input and fuzzing").
#
# usage: tests/fuzz/run.sh [--check] [--jobs N] BUILD_DIR [SECONDS_PER_TARGET] [TARGET...]
#   BUILD_DIR  a build configured with -DSEMSHADE_FUZZ=ON (clang), target semshade_fuzz built
#   SECONDS    per target, default 120
#   --jobs N   run N targets at a time (default 1); each target is one process
#   --check    CI mode: a fresh work folder, and exit status 1 when any target finds something
#              (an artifact: crash-*, timeout-*, leak-*, oom-*; slow-unit-* only reported) or does not start
#              or finish cleanly
# Prints per target the executions and CPU seconds, then the totals.
# Work folders go to ${FUZZ_WORK:-/tmp/semshade-fuzz}/<target>/{corpus,artifacts} (--check: a
# new temporary folder unless FUZZ_WORK is set); the corpus is seeded from tests/data/fuzz/<target>/.
# Keep findings in tests/data/fuzz/<target>/ once fixed, and shrink the corpus back with
#   BUILD/bin/fuzz_T -merge=1 NEW_DIR tests/data/fuzz/T WORK/T/corpus
set -euo pipefail
check=0
jobs=1
while [ $# -gt 0 ]; do
    case $1 in
    --check) check=1 ;;
    --jobs)
        jobs=${2:?--jobs needs a number}
        shift
        ;;
    *) break ;;
    esac
    shift
done
BUILD=$(cd "${1:?usage: run.sh [--check] [--jobs N] BUILD_DIR [SECONDS] [TARGET...]}" && pwd)
SECONDS_EACH=${2:-120}
shift $(($# >= 2 ? 2 : 1))
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(preset scene recipe pdb mmcif image scenespec cli)
SRC=$(cd "$(dirname "$0")/../.." && pwd)
if [ "$check" = 1 ] && [ -z "${FUZZ_WORK:-}" ]; then
    WORK=$(mktemp -d "${TMPDIR:-/tmp}/semshade-fuzz.XXXXXX")
else
    WORK=${FUZZ_WORK:-/tmp/semshade-fuzz}
fi
echo "fuzz: ${#TARGETS[@]} target(s), ${SECONDS_EACH}s each, $jobs at a time, work in $WORK"

# Sanitizer reports go to files as well as the log: the image reader sends stderr to /dev/null
# while a decoder runs (core/io/Image.cpp), and a report from inside a decoder must survive that.
sanitizer_options() {
    local t=$1
    echo "ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:log_path=$WORK/$t/sanitizer}" \
        "UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$SRC/tests/fuzz/ubsan.supp:log_path=$WORK/$t/sanitizer}" \
        "LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$SRC/tests/fuzz/lsan.supp}"
}

# Seconds in a `times` report: its second line ("0m1.5s 0m0.2s") is the user and system time of
# the shell's finished children. `times` must run in that shell itself, not in a pipe or $(...).
cpu_seconds_of() {
    tail -n 1 "$1" | awk '{ s = 0; for (i = 1; i <= 2; ++i) { split($i, a, /[ms]/); s += a[1] * 60 + a[2] } printf "%.1f", s }'
}

# fuzz_one TARGET: runs in its own subshell; leaves WORK/T/result = "EXECS CPU STATUS".
fuzz_one() {
    local t=$1 status=0
    local bin="$BUILD/bin/fuzz_$t"
    mkdir -p "$WORK/$t/corpus" "$WORK/$t/artifacts"
    if [ ! -x "$bin" ]; then
        echo "fuzz: $bin is missing (cmake --build $BUILD --target semshade_fuzz)" >"$WORK/$t/log"
        echo "0 0 missing" >"$WORK/$t/result"
        return
    fi
    local dict=()
    [ -f "$SRC/tests/fuzz/$t.dict" ] && dict=(-dict="$SRC/tests/fuzz/$t.dict")
    # Scene files name structure files relative to themselves: run where no such files are.
    (cd "$WORK/$t" && env $(sanitizer_options "$t") "$bin" corpus "$SRC/tests/data/fuzz/$t" "${dict[@]}" \
        -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -timeout=20 -max_len=65536 \
        -artifact_prefix=artifacts/ -print_final_stats=1) >"$WORK/$t/log" 2>&1 || status=$?
    local execs
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$WORK/$t/log" | tail -n 1)
    times >"$WORK/$t/times"
    local cpu
    cpu=$(cpu_seconds_of "$WORK/$t/times")
    echo "${execs:-0} $cpu $status" >"$WORK/$t/result"
}

running=0
for t in "${TARGETS[@]}"; do
    fuzz_one "$t" &
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then
        wait -n || true
        running=$((running - 1))
    fi
done
wait

findings=0
total_execs=0
total_cpu=0
printf '%-10s %12s %8s  %s\n' target executions cpu_s result
for t in "${TARGETS[@]}"; do
    read -r execs cpu status <"$WORK/$t/result"
    # slow-unit-* (an input over 10 s, -report_slow_units) is reported, not a finding: on a loaded
    # machine a sanitized decode can take that long; -timeout=20 decides what is a hang.
    slow=$(ls -A "$WORK/$t/artifacts" 2>/dev/null | grep -c '^slow-unit-' || true)
    artifacts=$(ls -A "$WORK/$t/artifacts" 2>/dev/null | grep -v '^slow-unit-' | tr '\n' ' ' || true)
    result=clean
    if [ -n "$artifacts" ]; then
        result="FOUND: $artifacts"
    elif [ "$status" != 0 ]; then
        result="FAILED (exit status $status)"
    elif [ "$execs" = 0 ]; then
        result="FAILED (no executions reported)"
    fi
    [ "$slow" -gt 0 ] && result="$result ($slow slow unit(s) kept)"
    printf '%-10s %12s %8s  %s\n' "$t" "$execs" "$cpu" "$result"
    total_execs=$((total_execs + execs))
    total_cpu=$(awk -v a="$total_cpu" -v b="$cpu" 'BEGIN { printf "%.1f", a + b }')
    if [ "${result%% (*}" != clean ]; then
        findings=$((findings + 1))
        # What it said: libFuzzer's summary lines and any sanitizer report.
        grep -E "^(==[0-9]+==ERROR|SUMMARY|fuzz:|artifact|.*runtime error)" "$WORK/$t/log" | head -n 10 |
            cut -c 1-400 | sed "s/^/  $t: /" || true
        cat "$WORK/$t"/sanitizer.* 2>/dev/null | grep -v '^ *#[0-9]* 0x[0-9a-f]* in \(fuzzer::\|__\|std::\|_start\|main \)' |
            head -n 30 | cut -c 1-300 | sed "s/^/  $t: /" || true
    fi
done
echo "fuzz: ${#TARGETS[@]} target(s), $total_execs executions, $total_cpu CPU seconds, $findings with findings or failures"
if [ "$check" = 1 ] && [ "$findings" -ne 0 ]; then
    echo "fuzz: findings kept in $WORK/<target>/artifacts" >&2
    exit 1
fi
