#!/usr/bin/env bash
# Sanitizer builds and runs of the unit tests: the .ci/run stages "asan+ubsan" and "tsan".
#
#   tests/sanitize.sh address [GTEST_FILTER]   ASan + UBSan: builds semshade_tests and
#                                              semshade_studio_tests into build-asan/, runs both
#   tests/sanitize.sh thread [GTEST_FILTER]    TSan: builds semshade_studio_tests into build-tsan/,
#                                              runs the render worker's tests (RenderWorker*)
#
# Only these targets are built (CMake option SEMSHADE_SANITIZE, -O1 with line tables), with the
# compiler the rest of the build uses (Debian 12: GCC 12, whose libasan8/libubsan1/libtsan2
# come with g++). Any sanitizer report fails the run: ASan and TSan exit with an error on their
# first report (TSan: halt_on_error), UBSan halts on its first (halt_on_error=1). UBSan stays
# recoverable at compile time only so that its suppression file can silence the findings inside
# gemmi's headers (tests/fuzz/ubsan.supp; -fno-sanitize-recover would abort before a suppression
# is looked at). Suppressions (tests/sanitizers/*.supp) name third-party frames only.
# The packages are setup.sh's; run ./setup.sh --test (or ./setup.sh) once first on a new machine.
set -euo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."
src=$PWD

kind=${1:-}
filter=${2:-*}
case $kind in
address)
    build=build-asan
    sanitize=address,undefined
    targets=(semshade_tests semshade_studio_tests)
    ;;
thread)
    build=build-tsan
    sanitize=thread
    targets=(semshade_studio_tests)
    [ "$filter" != "*" ] || filter='RenderWorker*'
    ;;
*)
    sed -n '2,7s/^# \{0,1\}//p' "$0" >&2
    exit 2
    ;;
esac

jobs=$(nproc 2>/dev/null || echo 2)
start=$SECONDS
mkdir -p "$build"
launcher=()
! command -v ccache >/dev/null 2>&1 || launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$build" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" \
    -DSEMSHADE_SANITIZE="$sanitize" -DSEMSHADE_WARM_KERNELS=OFF >"$build/configure.log" ||
    { cat "$build/configure.log" >&2; exit 1; }
TIMEFORMAT="sanitize: $kind build: %0R s wall, %0U s user + %0S s sys CPU"
time cmake --build "$build" -j"$jobs" --target "${targets[@]}"
echo "sanitize: $kind build took $((SECONDS - start)) s"

# Kernel binaries: the sanitizers instrument host code only, so the Release build's caches
# (build/, filled by ./setup.sh --test, which .ci/run runs first) serve these runs as they are:
# both caches are keyed by the expanded kernel source, the build options and the device
# (core/cl/ProgramCache.cpp; PoCL hashes source and options), and entries are only added. Without
# them the first run compiles every kernel into $build/.
if [ -z "${POCL_CACHE_DIR:-}" ] && [ -z "${SEMSHADE_CACHE_DIR:-}" ] && [ -d build/pocl-cache ] &&
    [ -d build/kernel-cache ]; then
    export POCL_CACHE_DIR="$PWD/build/pocl-cache" SEMSHADE_CACHE_DIR="$PWD/build/kernel-cache"
else
    export POCL_CACHE_DIR="${POCL_CACHE_DIR:-$PWD/$build/pocl-cache}"
    export SEMSHADE_CACHE_DIR="${SEMSHADE_CACHE_DIR:-$PWD/$build/kernel-cache}"
fi
mkdir -p "$POCL_CACHE_DIR" "$SEMSHADE_CACHE_DIR"
echo "sanitize: kernel caches $POCL_CACHE_DIR, $SEMSHADE_CACHE_DIR"
supp=$src/tests/sanitizers
# use_sigaltstack=0: a thread of the studio tests' process exits with an alternate signal stack
# that is not ASan's (heap memory; none of our code calls sigaltstack), and ASan, which unmaps the
# alternate stack of every exiting thread as if it were its own, stops with "CHECK failed:
# unable to unmap" (deterministic in semshade_studio_tests, 2026-12-17). Without its own
# alternate stack ASan leaves them alone; it then reports a stack overflow with less detail.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:use_sigaltstack=0"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$src/tests/fuzz/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"

status=0
for t in "${targets[@]}"; do
    run_start=$SECONDS
    echo "sanitize: $build/bin/$t --gtest_filter='$filter'"
    TIMEFORMAT="sanitize: $t under $kind: %0R s wall, %0U s user + %0S s sys CPU"
    time "$build/bin/$t" --gtest_filter="$filter" --gtest_brief=1 || status=$?
    echo "sanitize: $t under $kind took $((SECONDS - run_start)) s, exit status $status"
    [ "$status" -eq 0 ] || break
done
echo "sanitize: $kind total $((SECONDS - start)) s"
exit "$status"
