#!/usr/bin/env bash
# Output promises under signals and failures (README "Bad input and fuzzing"): a render with
# several outputs (--out, AOVs, --stats) writes all of them or none.
#   SIGTERM, SIGINT while it writes: exit status 128+signal, no temporary left, old outputs untouched.
#   SIGKILL while it writes: a temporary is left (nothing can catch SIGKILL); the next run to
#     the same names removes it (its PID is dead: stale).
#   a destination turning into a directory while the others are written, and a write failing
#     after the first output (a file-size limit): exit 1, none written, old outputs untouched.
# The signals land in the write, not by timing: each run is polled until a temporary of its
# first output has content, and must still be running then (or the test fails).
#
# usage: tests/output_kill_test.sh path/to/semshade      (ctest runs it as `output_kill`)
set -uo pipefail

BIN=${1:?usage: output_kill_test.sh path/to/semshade}
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
WORK=$(mktemp -d "${TMPDIR:-/tmp}/semshade-kill.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

OUTPUTS=(out.png out.depth.exr out.normal.exr out.position.exr stats.json)
# Big enough that writing the outputs (2048x2048, ~65 MB) takes seconds: the window the signals hit.
BIG=(render --scene builtin:sphere --width 2048 --height 2048 --aov depth,normal,position --stats stats.json
    --out out.png --quiet)
SMALL=(render --scene builtin:sphere --width 64 --height 64 --aov depth,normal,position --stats stats.json
    --out out.png --quiet)

# The old outputs every failed run must leave byte for byte: a real small render (which also
# warms the kernel caches, so later runs write nothing else).
mkdir "$WORK/old"
if ! (cd "$WORK/old" && "$BIN" "${SMALL[@]}" >/dev/null 2>"$WORK/old.err"); then
    echo "FAIL: the reference render failed: $(cat "$WORK/old.err")" >&2
    exit 1
fi
(cd "$WORK/old" && sha256sum "${OUTPUTS[@]}") >"$WORK/old.sha256"

# fresh_dir NAME: a directory holding copies of the old outputs; prints its path.
fresh_dir() {
    rm -rf "${WORK:?}/$1"
    cp -r "$WORK/old" "$WORK/$1"
    echo "$WORK/$1"
}
temporaries() { find "$1" -maxdepth 1 -name '.*.tmp*' -printf '%f\n' | sort; }
check_old_untouched() {
    if ! (cd "$1" && sha256sum --quiet -c "$WORK/old.sha256" >/dev/null 2>&1); then
        fail "$2: old outputs changed: $(cd "$1" && sha256sum -c "$WORK/old.sha256" 2>&1 | grep -v ': OK$' | tr '\n' ' ')"
    fi
    local extra
    extra=$(cd "$1" && ls -A | grep -vxF -f <(printf '%s\n' "${OUTPUTS[@]}") | tr '\n' ' ')
    [ -z "$extra" ] || fail "$2: files left besides the old outputs: $extra"
}

# start_big DIR: the big render in DIR in the background, with SIGINT and SIGTERM at their
# default action (a shell's background jobs ignore SIGINT); sets $pid.
start_big() {
    (cd "$1" && exec env --default-signal=INT,TERM "$BIN" "${BIG[@]}" >"$WORK/big.out" 2>"$WORK/big.err") &
    pid=$!
}

# wait_writing DIR: polls until a temporary of out.png, the first output, has content (the
# run is writing its outputs; the 0-byte probes of the start-up checks do not count). Fails
# when the run ends first or after 10 minutes.
wait_writing() {
    local i
    for ((i = 0; i < 12000; i++)); do
        if [ -n "$(find "$1" -maxdepth 1 -name '.out.tmp*.png' -size +0c -print -quit)" ]; then return 0; fi
        kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.05
    done
    return 1
}

for sig in TERM INT; do
    dir=$(fresh_dir "sig$sig")
    start_big "$dir"
    if ! wait_writing "$dir"; then
        wait "$pid"
        fail "SIG$sig: the run ended (status $?) before it was writing: $(head -c 300 "$WORK/big.err")"
        continue
    fi
    kill -s "$sig" "$pid"
    wait "$pid"
    status=$?
    expected=$((128 + $(kill -l "$sig")))
    [ "$status" -eq "$expected" ] || fail "SIG$sig: exit status $status, expected $expected (killed by the signal)"
    left=$(temporaries "$dir")
    [ -z "$left" ] || fail "SIG$sig: temporaries left: $left"
    check_old_untouched "$dir" "SIG$sig"
done

# SIGKILL: the temporaries stay, and the next run writing the same names removes them.
dir=$(fresh_dir sigKILL)
start_big "$dir"
if wait_writing "$dir"; then
    kill -s KILL "$pid"
    wait "$pid"
    status=$?
    [ "$status" -eq 137 ] || fail "SIGKILL: exit status $status, expected 137"
    left=$(temporaries "$dir")
    [ -n "$left" ] || fail "SIGKILL: no temporary left (the test did not hit the write)"
    (cd "$dir" && sha256sum --quiet -c "$WORK/old.sha256" >/dev/null 2>&1) || fail "SIGKILL: old outputs changed"
    if (cd "$dir" && "$BIN" "${SMALL[@]}" >/dev/null 2>"$WORK/next.err"); then
        left=$(temporaries "$dir")
        [ -z "$left" ] || fail "SIGKILL: the next run left the stale temporaries: $left"
        cmp -s "$dir/stats.json" "$WORK/old/stats.json" && fail "SIGKILL: the next run did not write stats.json"
    else
        fail "SIGKILL: the next run failed: $(cat "$WORK/next.err")"
    fi
else
    wait "$pid"
    fail "SIGKILL: the run ended (status $?) before it was writing: $(head -c 300 "$WORK/big.err")"
fi

# A destination that becomes a directory while the outputs are written: commit() checks every
# destination before the first rename, so out.png is not written either.
dir=$(fresh_dir dirDest)
rm "$dir/out.position.exr"
start_big "$dir"
if wait_writing "$dir"; then
    mkdir "$dir/out.position.exr"
    wait "$pid"
    status=$?
    [ "$status" -eq 1 ] || fail "directory destination: exit status $status, expected 1"
    grep -qF "out.position.exr: is a directory; no output written" "$WORK/big.err" ||
        fail "directory destination: message: $(cat "$WORK/big.err")"
    rmdir "$dir/out.position.exr"
    cp "$WORK/old/out.position.exr" "$dir/"
    check_old_untouched "$dir" "directory destination"
else
    wait "$pid"
    fail "directory destination: the run ended (status $?) before it was writing"
fi

# A write failing after the first output: a file-size limit between the size of out.png and
# that of the first AOV (measured on a successful run), so out.png is staged and the normal
# buffer's write fails (SIGXFSZ ignored: write(2) returns EFBIG instead).
MID=(render --scene builtin:sphere --width 1024 --height 1024 --aov normal --out out.png --quiet)
mkdir "$WORK/measure"
(cd "$WORK/measure" && "$BIN" "${MID[@]}" >/dev/null 2>&1) || fail "size limit: the measuring run failed"
png=$(stat -c %s "$WORK/measure/out.png" 2>/dev/null || echo 0)
aov=$(stat -c %s "$WORK/measure/out.normal.exr" 2>/dev/null || echo 0)
if [ "$aov" -gt $((2 * png + 4096)) ]; then
    limit_kib=$(((png + aov) / 2 / 1024))
    dir=$(fresh_dir sizeLimit)
    (cd "$dir" && trap '' XFSZ && ulimit -f "$limit_kib" && exec "$BIN" "${MID[@]}") >/dev/null 2>"$WORK/limit.err"
    status=$?
    [ "$status" -eq 1 ] || fail "size limit: exit status $status, expected 1: $(cat "$WORK/limit.err")"
    grep -qF "out.normal.exr" "$WORK/limit.err" || fail "size limit: message does not name the AOV: $(cat "$WORK/limit.err")"
    [ "$(wc -l <"$WORK/limit.err")" -eq 1 ] || fail "size limit: not one line: $(cat "$WORK/limit.err")"
    check_old_untouched "$dir" "size limit"
else
    fail "size limit: the normal buffer ($aov bytes) is not much larger than out.png ($png bytes)"
fi

if [ "$failures" -ne 0 ]; then
    echo "output_kill: $failures failure(s)" >&2
    exit 1
fi
echo "output_kill: SIGTERM, SIGINT, SIGKILL + stale cleanup, directory destination, size limit: ok"
