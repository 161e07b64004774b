#!/usr/bin/env bash
# Runs every loader fuzz target for a while (README "Bad input and fuzzing").
#
# usage: tests/fuzz/run.sh BUILD_DIR [SECONDS_PER_TARGET] [TARGET...]
#   BUILD_DIR  a build configured with -DSEMSHADE_FUZZ=ON (clang), targets built
#   SECONDS    per target, default 120
# Work folders go to ${FUZZ_WORK:-/tmp/semshade-fuzz}/<target>/{corpus,artifacts}; the corpus is seeded
# from tests/data/fuzz/<target>/. Findings land in artifacts/ (crash-*, timeout-*, leak-*, oom-*).
# Keep them in tests/data/fuzz/<target>/ once fixed, and shrink the corpus back with
#   BUILD/bin/fuzz_T -merge=1 NEW_DIR tests/data/fuzz/T WORK/T/corpus
set -euo pipefail
BUILD=$(cd "${1:?usage: run.sh BUILD_DIR [SECONDS] [TARGET...]}" && pwd)
SECONDS_EACH=${2:-120}
shift $(($# >= 2 ? 2 : 1))
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(preset scene recipe pdb mmcif)
SRC=$(cd "$(dirname "$0")/../.." && pwd)
WORK=${FUZZ_WORK:-/tmp/semshade-fuzz}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:suppressions=$SRC/tests/fuzz/ubsan.supp}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
for t in "${TARGETS[@]}"; do
    mkdir -p "$WORK/$t/corpus" "$WORK/$t/artifacts"
    echo "== fuzz_$t for ${SECONDS_EACH}s"
    # Scene files name structure files relative to themselves: run where no such files are.
    (cd "$WORK/$t" && "$BUILD/bin/fuzz_$t" corpus "$SRC/tests/data/fuzz/$t" \
        -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -timeout=20 -max_len=65536 \
        -artifact_prefix=artifacts/ -print_final_stats=1 2>&1 | grep -E "^(#[0-9]+.*DONE|==|SUMMARY|stat::|artifact|Test unit|ERROR|INFO: Running)" || true)
done
