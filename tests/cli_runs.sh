#!/usr/bin/env bash
# The CLI when it should succeed: a render with its AOV exrs and a valid --stats JSON, flags
# that equal scene-spec parameters, presets by name, colour codes, defaults, and --help of
# every subcommand. Bad input is tests/bad_inputs/ (the table of cases that must fail).
#
# usage: tests/cli_runs.sh path/to/semshade      (ctest runs it as `cli_runs`)
set -uo pipefail

BIN=${1:?usage: cli_runs.sh path/to/semshade}
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
SRC=$(cd "$(dirname "$0")/.." && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/semshade-cli.XXXXXX")
trap 'chmod -R u+w "$WORK" 2>/dev/null; rm -rf "$WORK"' EXIT

failures=0
cases=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}

# run_as TAG DIR ARGS...: runs the binary in DIR; leaves $WORK/TAG.{out,err,rc}.
run_as() {
    local tag=$1 dir=$2
    shift 2
    (cd "$dir" && "$BIN" "$@") >"$WORK/$tag.out" 2>"$WORK/$tag.err"
    echo $? >"$WORK/$tag.rc"
}
# run_in DIR ARGS...: runs the binary in DIR; leaves rc, $WORK/last.out and $WORK/last.err.
run_in() {
    run_as last "$@"
    rc=$(cat "$WORK/last.rc")
}

# Success: the png, one exr per AOV, and a stats file that is valid JSON. --quiet: a cold
# kernel cache would print progress lines (tests/cli_progress.sh checks those).
ok="$WORK/ok"
mkdir -p "$ok"
run_in "$ok" render --quiet --scene 'builtin:spheres?atoms=2000' --width 96 --height 64 --out ok.png \
    --aov depth,normal,id --stats ok.json
cases=$((cases + 1))
if [ "$rc" -ne 0 ]; then
    fail "successful render exited $rc: $(cat "$WORK/last.err")"
else
    if [ -s "$WORK/last.err" ]; then fail "successful render wrote to stderr: $(cat "$WORK/last.err")"; fi
    listing=$(ls -A "$ok" | sort | tr '\n' ' ')
    if [ "$listing" != "ok.depth.exr ok.id.exr ok.json ok.normal.exr ok.png " ]; then
        fail "successful render wrote: $listing"
    fi
    python3 - "$ok" <<'EOF' || fail "successful render: outputs are not what they claim"
import json, struct, sys
d = sys.argv[1]
with open(f"{d}/ok.png", "rb") as f:
    head = f.read(24)
assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
assert struct.unpack(">II", head[16:24]) == (96, 64), "PNG size"
for a in ("depth", "normal", "id"):
    with open(f"{d}/ok.{a}.exr", "rb") as f:
        assert f.read(4) == b"\x76\x2f\x31\x01", f"ok.{a}.exr is not OpenEXR"
with open(f"{d}/ok.json") as f:
    stats = json.load(f)
assert stats["width"] == 96 and stats["height"] == 64, stats
assert stats["scene"]["atoms"] > 0, stats
assert stats["gbuffer"]["device_bytes"] > 0, stats
EOF
fi

# --model and --assembly give what the spec parameters give.
NMR=/usr/share/freesasa/test-data/1d3z.pdb
cases=$((cases + 1))
run_as flag "$WORK" info --scene "$NMR" --model 2 --assembly 0 --show hydrogen --json
run_as spec "$WORK" info --scene "$NMR?model=2&assembly=0" --show hydrogen --json
if [ "$(cat "$WORK/flag.rc")" -ne 0 ] || [ "$(cat "$WORK/spec.rc")" -ne 0 ]; then
    fail "info --model 2: exit $(cat "$WORK/flag.rc"), ?model=2: exit $(cat "$WORK/spec.rc"): $(cat "$WORK/flag.err" "$WORK/spec.err")"
elif ! python3 - "$WORK/flag.out" "$WORK/spec.out" <<'EOF'; then
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for j in (a, b):
    j.pop("load_seconds")
assert a == b, "flags and spec parameters differ"
assert a["atoms"] == 1231, a["atoms"]  # ATOM/HETATM records of 1d3z MODEL 2 (hydrogens shown)
EOF
    fail "info --model 2 differs from ?model=2"
fi

# Presets by name: list, check and diff take names as render --preset does.
cases=$((cases + 1))
run_in "$WORK" preset list
if [ "$rc" -ne 0 ] || ! grep -qE '^hiv-illustration +shipped +The default look' "$WORK/last.out"; then
    fail "preset list: exit $rc: $(head -c 300 "$WORK/last.out" "$WORK/last.err")"
fi
cases=$((cases + 1))
run_in "$WORK" preset check semantic hiv-zoom-2
if [ "$rc" -ne 0 ] || [ "$(grep -c ': ok (' "$WORK/last.out")" -ne 2 ]; then fail "preset check by name: exit $rc"; fi
cases=$((cases + 1))
run_in "$WORK" preset diff hiv-illustration hiv-ssao
if [ "$rc" -ne 0 ] || ! grep -qE '^shading.mode +semantic +→ +ssao' "$WORK/last.out"; then
    fail "preset diff by name: exit $rc: $(cat "$WORK/last.out" "$WORK/last.err")"
fi

# Colours: #rrggbb is the sRGB code of the linear value given as r,g,b.
cases=$((cases + 1))
run_in "$WORK" render --scene builtin:sphere --width 48 --height 32 --out hex.png --image-background '#c08040'
run_in "$WORK" render --scene builtin:sphere --width 48 --height 32 --out lin.png \
    --image-background 0.527115126,0.2158605,0.0512694584
if [ "$rc" -ne 0 ] || ! cmp -s "$WORK/hex.png" "$WORK/lin.png"; then fail "--image-background '#c08040' differs from its linear value"; fi

# A recipe that does not fit: ?partial=1 keeps what fits, exit 0, one warning line naming the count.
cases=$((cases + 1))
printf '{"format_version": "2.1", "name": "overfull", "bounding_box": [[0, 0, 0], [300, 300, 300]],
 "objects": {"ball": {"radius": 14}},
 "composition": {"space": {"regions": {"interior": [{"object": "ball", "count": 50000}]}}}}' >"$WORK/overfull.json"
run_in "$WORK" info --quiet --json --scene "$WORK/overfull.json?partial=1"
if [ "$rc" -ne 0 ] || [ "$(grep -c '^semshade: warning: recipe .*overfull.json: placed [0-9,]* of 50,000 molecules (partial=1); short:' "$WORK/last.err")" -ne 1 ] ||
    [ "$(wc -l <"$WORK/last.err")" -ne 1 ]; then
    fail "info of an overfull recipe with ?partial=1: exit $rc: $(head -c 400 "$WORK/last.err")"
fi

# info and export-scene default to builtin:hiv, as render does.
cases=$((cases + 1))
run_in "$WORK" info --json
if [ "$rc" -ne 0 ] || ! grep -q '"scene": *"builtin:hiv"' "$WORK/last.out"; then fail "info without --scene: exit $rc"; fi

# --help names real types: no option of any command is typed TEXT.
for cmd in render info export-scene "bench gbuffer" "bench passes" "bench accuracy" "bench lod" "bench motion" \
    "preset check" "preset diff" clutter "experiment clutter-zoom"; do
    cases=$((cases + 1))
    # shellcheck disable=SC2086
    run_in "$WORK" $cmd --help
    if grep -q 'TEXT' "$WORK/last.out"; then fail "semshade $cmd --help: $(grep TEXT "$WORK/last.out" | head -3)"; fi
done

# --help of every (sub)command exits 0 and prints usage.
for cmd in "" devices render bench "bench gbuffer" "bench passes" "bench accuracy" "bench lod" "bench motion" preset "preset list" "preset check" "preset diff" info export-scene clutter experiment "experiment clutter-zoom" warm-kernels; do
    cases=$((cases + 1))
    # shellcheck disable=SC2086
    run_in "$WORK" $cmd --help
    if [ "$rc" -ne 0 ]; then fail "semshade $cmd --help exited $rc"; fi
    if ! grep -q "Usage:" "$WORK/last.out"; then fail "semshade $cmd --help printed no usage"; fi
done
cases=$((cases + 1))
run_in "$WORK" devices
if [ "$rc" -ne 0 ] || ! grep -q '^\*' "$WORK/last.out"; then fail "semshade devices: exit $rc, no default marked"; fi

if [ "$failures" -ne 0 ]; then
    echo "cli_runs: $failures failure(s) in $cases cases" >&2
    exit 1
fi
echo "cli_runs: all $cases cases passed"
