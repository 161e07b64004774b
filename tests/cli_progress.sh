#!/usr/bin/env bash
# Progress of long steps on stderr (core/io/Progress.hpp): a stderr that is no terminal gets
# one plain line per step, "semshade: STEP: SUMMARY, 1.2 s", and nothing else (no \r, no
# escape sequences); --quiet gets nothing at all; a terminal (a pty from script(1)) gets the
# same final lines. SEMSHADE_PROGRESS_MIN_SECONDS=0 lets every step print however fast the
# machine is, and a fresh semshade kernel cache makes the kernel builds steps (PoCL's own cache
# stays as ctest sets it), so nothing here depends on a timing.
#
# Plus warm-kernels, the build's warm-up: it launches every kernel of kernels/*.cl that renders
# use (all but the roofline's), counted here from the sources.
#
# usage: tests/cli_progress.sh path/to/semshade SOURCE_DIR      (ctest runs it as `cli_progress`)
set -uo pipefail

BIN=${1:?usage: cli_progress.sh path/to/semshade SOURCE_DIR}
SRC=${2:?usage: cli_progress.sh path/to/semshade SOURCE_DIR}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/semshade-progress.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
export SEMSHADE_PROGRESS_MIN_SECONDS=0

failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}
# has FILE LABEL EXTENDED-REGEX: FILE has a line matching it.
has() {
    grep -Eq -- "$3" "$1" || fail "$2: no line matching '$3' in:$(printf '\n'; sed 's/^/    /' "$1")"
}

render=(render --scene 'builtin:spheres?atoms=2000' --width 64 --height 48)

# (1) Plain lines when stderr is a file.
SEMSHADE_CACHE_DIR="$WORK/cache-plain" "$BIN" "${render[@]}" --out "$WORK/a.png" >"$WORK/plain.out" 2>"$WORK/plain.err"
rc=$?
[ "$rc" -eq 0 ] || fail "plain render exited $rc: $(cat "$WORK/plain.err")"
has "$WORK/plain.out" "plain stdout" '^wrote .*a\.png'
has "$WORK/plain.err" "plain" '^semshade: compiling kernels/gbuffer\.cl \[LANES=[0-9]+\]: [0-9.]+ (s|min)'
has "$WORK/plain.err" "plain" '^semshade: building builtin:spheres: [0-9],[0-9]{3} atoms, [0-9.]+ s$'
has "$WORK/plain.err" "plain" '^semshade: building LOD: 3 templates, [0-9,]+ atoms, [0-9.]+ s$'
has "$WORK/plain.err" "plain" '^semshade: rendering 64x48: [0-9.]+ s$'
if grep -qvE '^semshade: .+: .*[0-9.]+ (s|min [0-9]+ s|h [0-9]+ min)$' "$WORK/plain.err"; then
    fail "plain: a line that is no step line:$(printf '\n'; grep -vE '^semshade: [^:]+: ' "$WORK/plain.err")"
fi
if LC_ALL=C grep -q $'[\r\033]' "$WORK/plain.err"; then fail "plain: carriage return or escape sequence on stderr"; fi
# Each program variant builds once ("[LANES=16 BLUR_PLANES=4]" tells them apart): no step line twice.
dups=$(grep '^semshade: compiling' "$WORK/plain.err" | sed 's/: [0-9.]* s$//' | sort | uniq -d)
[ -z "$dups" ] || fail "plain: the same kernel build reported twice: $dups"

# (2) The same render, a cold cache again, with --quiet and -q: stderr stays empty.
for flag in --quiet -q; do
    SEMSHADE_CACHE_DIR="$WORK/cache$flag" "$BIN" "${render[@]}" "$flag" --out "$WORK/q.png" >"$WORK/q.out" 2>"$WORK/q.err"
    rc=$?
    [ "$rc" -eq 0 ] || fail "$flag render exited $rc: $(cat "$WORK/q.err")"
    [ -s "$WORK/q.err" ] && fail "$flag: stderr not empty:$(printf '\n'; sed 's/^/    /' "$WORK/q.err")"
    has "$WORK/q.out" "$flag stdout" '^wrote '
done

# (3) Refinement frames are a step, with the frames and the estimated error.
"$BIN" "${render[@]}" --refine 6 --out "$WORK/r.png" >"$WORK/r.out" 2>"$WORK/r.err"
has "$WORK/r.err" "refine" '^semshade: refining: [0-9]+ frames, estimated error [0-9.]+, [0-9.]+ s$'

# (4) info and bench take --quiet too.
"$BIN" info --scene 'builtin:spheres?atoms=2000' --quiet >/dev/null 2>"$WORK/info.err" || fail "info --quiet failed"
[ -s "$WORK/info.err" ] && fail "info --quiet: stderr not empty: $(cat "$WORK/info.err")"
"$BIN" info --scene 'builtin:spheres?atoms=2000' >/dev/null 2>"$WORK/info.err" || fail "info failed"
has "$WORK/info.err" "info" '^semshade: building builtin:spheres: '

# (5) A terminal: script(1) (util-linux's bsdutils, in every Debian) gives the command a pty; the
# final lines arrive there too.
command -v script >/dev/null 2>&1 || fail "script(1) is missing: the terminal case cannot run"
{
    SEMSHADE_CACHE_DIR="$WORK/cache-tty" script -qec "'$BIN' render --scene 'builtin:spheres?atoms=2000' --width 64 --height 48 --out '$WORK/t.png'" /dev/null >"$WORK/tty.log" 2>&1
    tr -d '\r' <"$WORK/tty.log" | sed 's/\x1b\[K//g' >"$WORK/tty.txt"
    has "$WORK/tty.txt" "terminal" 'semshade: compiling kernels/gbuffer\.cl \[LANES=[0-9]+\]: [0-9.]+ s'
    has "$WORK/tty.txt" "terminal" 'wrote .*t\.png'
    SEMSHADE_CACHE_DIR="$WORK/cache-tty-q" script -qec "'$BIN' render -q --scene 'builtin:spheres?atoms=2000' --width 64 --height 48 --out '$WORK/t.png'" /dev/null >"$WORK/ttyq.log" 2>&1
    grep -q 'semshade: ' "$WORK/ttyq.log" && fail "terminal -q: progress printed: $(cat "$WORK/ttyq.log")"
}

# (6) warm-kernels launches every render kernel; with -q its stderr stays empty.
kernels=$(grep -hE '^(__)?kernel ' "$SRC"/kernels/*.cl | sed 's/(.*//' | awk '{print $NF}' | grep -vc '^roofline_')
"$BIN" warm-kernels -q >"$WORK/warm.out" 2>"$WORK/warm.err" || fail "warm-kernels failed: $(cat "$WORK/warm.err")"
[ -s "$WORK/warm.err" ] && fail "warm-kernels -q: stderr not empty: $(cat "$WORK/warm.err")"
has "$WORK/warm.out" "warm-kernels" "^warm-kernels: [0-9]+ programs \\([0-9]+ compiled, [0-9]+ from the cache\\), $kernels kernels launched "

if [ "$failures" -ne 0 ]; then
    echo "cli_progress: $failures failure(s)" >&2
    exit 1
fi
echo "cli_progress: all checks passed"
