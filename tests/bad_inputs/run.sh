#!/usr/bin/env bash
# The table of bad inputs (README "Bad input and fuzzing"): every row of tests/bad_inputs/*.tsv
# is one semshade command that must fail in a particular way.
#
#   EXIT <TAB> NEEDLES <TAB> ARGS
#
# EXIT is the exact exit status (2: usage error — flags, commands, flag values; 1: run-time
# failure — files, scenes). NEEDLES are ';'-separated fragments that the one stderr line must
# contain. ARGS are semshade's arguments in shell syntax, evaluated with $IN (generated inputs,
# made by the *.inputs.sh scripts beside the tables), $SRC (the source tree) and $FILES
# (tests/bad_inputs/files) set. Lines starting with '#' and empty lines are comments.
#
# Each row runs twice: in an empty directory, which must stay empty, and in one holding
# out.png, out.depth.exr and stats.json, which must stay as they were. Every failure prints
# exactly one line "semshade: error: ...", at most 400 bytes, without control characters,
# and nothing on stdout; no run may take longer than its time limit (a hang is a failure).
#
# usage: tests/bad_inputs/run.sh path/to/semshade [TABLE...]     (ctest: bad_inputs)
set -uo pipefail

BIN=${1:?usage: run.sh path/to/semshade [TABLE...]}
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
shift
HERE=$(cd "$(dirname "$0")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
FILES=$HERE/files
TABLES=("$@")
[ ${#TABLES[@]} -eq 0 ] && TABLES=("$HERE"/*.tsv)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/semshade-bad.XXXXXX")
trap 'chmod -R u+w "$WORK" 2>/dev/null; rm -rf "$WORK"' EXIT
IN=$WORK/in
mkdir -p "$IN"
# A hang is a failure: every run gets this long (a cold kernel cache is never needed: all of
# these fail before any rendering).
LIMIT=${SEMSHADE_BAD_INPUT_TIMEOUT:-60}

for gen in "$HERE"/*.inputs.sh; do
    # shellcheck disable=SC1090
    [ -e "$gen" ] && source "$gen"
done

failures=0
rows=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

# run_in DIR TAG ARGS...: leaves $WORK/TAG.{out,err,rc}.
run_in() {
    local dir=$1 tag=$2
    shift 2
    (cd "$dir" && timeout -k 5 "$LIMIT" "$BIN" "$@") >"$WORK/$tag.out" 2>"$WORK/$tag.err"
    echo $? >"$WORK/$tag.rc"
}

# check LABEL TAG WANT NEEDLES
check() {
    local label=$1 tag=$2 want=$3 needles=$4 status lines first needle
    local err="$WORK/$tag.err" out="$WORK/$tag.out"
    status=$(cat "$WORK/$tag.rc")
    lines=$(wc -l <"$err")
    first=$(head -n 1 "$err")
    if [ "$status" -eq 124 ] || [ "$status" -eq 137 ]; then
        fail "$label: still running after ${LIMIT}s"
        return
    fi
    if [ "$status" -ne "$want" ]; then fail "$label: exit status $status, expected $want"; fi
    if [ "$lines" -ne 1 ]; then
        fail "$label: stderr has $lines lines, expected 1:"
        head -c 2000 "$err" | sed 's/^/    /' >&2
    fi
    case $first in
    "semshade: error: "*) ;;
    *) fail "$label: stderr does not start with 'semshade: error: ': ${first:0:300}" ;;
    esac
    if [ "$(wc -c <"$err")" -gt 401 ]; then fail "$label: the message is $(wc -c <"$err") bytes long"; fi
    if LC_ALL=C grep -q '[[:cntrl:]]' <(tr -d '\n' <"$err"); then fail "$label: control characters in the message"; fi
    # Needles may name the generated inputs and the trees: $IN, $SRC, $FILES and the variables
    # the *.inputs.sh scripts set are expanded.
    local name
    while [[ $needles =~ \$([A-Z][A-Z0-9_]*) ]]; do
        name=${BASH_REMATCH[1]}
        needles=${needles//\$$name/${!name:-}}
    done
    IFS=';' read -r -a list <<<"$needles"
    for needle in "${list[@]}"; do
        [ -n "$needle" ] || continue
        if ! grep -qF -- "$needle" "$err"; then fail "$label: message does not name '$needle': ${first:0:300}"; fi
    done
    if [ -s "$out" ]; then fail "$label: wrote to stdout: $(head -c 200 "$out")"; fi
}

for table in "${TABLES[@]}"; do
    lineno=0
    while IFS= read -r line || [ -n "$line" ]; do
        lineno=$((lineno + 1))
        case $line in '' | '#'*) continue ;; esac
        IFS=$'\t' read -r want needles argtext <<<"$line"
        label="$(basename "$table"):$lineno: semshade $argtext"
        if ! [[ $want =~ ^[0-9]+$ ]] || [ -z "${argtext:-}" ]; then
            fail "$label: not a row (EXIT<TAB>NEEDLES<TAB>ARGS)"
            continue
        fi
        if ! eval "args=($argtext)"; then
            fail "$label: ARGS is not shell syntax"
            continue
        fi
        rows=$((rows + 1))
        empty="$WORK/row$rows-empty" full="$WORK/row$rows-full"
        mkdir -p "$empty" "$full"
        for f in out.png out.depth.exr stats.json; do printf 'keep %s\n' "$f" >"$full/$f"; done
        # Both at once: most of a failing run is the dynamic loader (OIIO pulls in ~260 libraries).
        run_in "$empty" empty "${args[@]}" &
        run_in "$full" full "${args[@]}"
        wait
        check "$label" empty "$want" "$needles"
        if [ -n "$(ls -A "$empty")" ]; then fail "$label: left files behind: $(ls -A "$empty" | tr '\n' ' ')"; fi
        check "$label (existing outputs)" full "$want" "$needles"
        for f in out.png out.depth.exr stats.json; do
            if [ "$(cat "$full/$f")" != "keep $f" ]; then fail "$label: changed the existing $f"; fi
        done
        listing=$(ls -A "$full" | sort | tr '\n' ' ')
        if [ "$listing" != "out.depth.exr out.png stats.json " ]; then fail "$label: left files behind: $listing"; fi
        rm -rf "$empty" "$full"
    done <"$table"
done

if [ "$failures" -ne 0 ]; then
    echo "bad_inputs: $failures failure(s) in $rows rows" >&2
    exit 1
fi
echo "bad_inputs: all $rows rows passed (${#TABLES[@]} tables)"
