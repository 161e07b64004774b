#!/usr/bin/env bash
# The CLI on bad input: every case must exit non-zero with ONE stderr line
# "semshade: error: ..." naming the culprit, print nothing on stdout, leave no file behind
# and leave an existing output file untouched. Plus one successful render (png, AOV exrs,
# valid --stats JSON) and --help of every subcommand.
#
# usage: tests/cli_errors.sh path/to/semshade      (ctest runs it as `cli_errors`)
set -uo pipefail

BIN=${1:?usage: cli_errors.sh path/to/semshade}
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

# check_message TAG LABEL NEEDLES: run TAG failed with one 'semshade: error:' line that
# contains every ';'-separated needle, and printed nothing on stdout.
check_message() {
    local tag=$1 label=$2 needles=$3 lines first needle status
    local err="$WORK/$tag.err" out="$WORK/$tag.out"
    status=$(cat "$WORK/$tag.rc")
    lines=$(wc -l <"$err")
    first=$(head -n 1 "$err")
    if [ "$status" -eq 0 ]; then fail "$label: exit status 0"; fi
    if [ "$lines" -ne 1 ]; then
        fail "$label: stderr has $lines lines, expected 1:"
        sed 's/^/    /' "$err" >&2
    fi
    case $first in
    "semshade: error: "*) ;;
    *) fail "$label: stderr does not start with 'semshade: error: ': $first" ;;
    esac
    IFS=';' read -r -a list <<<"$needles"
    for needle in "${list[@]}"; do
        if ! grep -qF -- "$needle" "$err"; then fail "$label: message does not name '$needle': $first"; fi
    done
    if [ -s "$out" ]; then fail "$label: wrote to stdout: $(head -c 200 "$out")"; fi
}

# expect_error NEEDLES ARGS...: runs ARGS twice, in an empty directory (which must stay
# empty) and in one holding out.png, out.depth.exr and stats.json (which must stay as they were).
expect_error() {
    local needles=$1
    shift
    cases=$((cases + 1))
    local label="semshade $*"
    local empty="$WORK/case$cases-empty" full="$WORK/case$cases-full"
    mkdir -p "$empty" "$full"

    for f in out.png out.depth.exr stats.json; do printf 'keep %s\n' "$f" >"$full/$f"; done
    # Both at once: most of a failing run is the dynamic loader (OIIO pulls in ~260 libraries).
    run_as empty "$empty" "$@" &
    run_as full "$full" "$@"
    wait
    check_message empty "$label" "$needles"
    if [ -n "$(ls -A "$empty")" ]; then fail "$label: left files behind: $(ls -A "$empty" | tr '\n' ' ')"; fi
    check_message full "$label (existing outputs)" "$needles"
    for f in out.png out.depth.exr stats.json; do
        if [ "$(cat "$full/$f")" != "keep $f" ]; then fail "$label: changed the existing $f"; fi
    done
    local listing
    listing=$(ls -A "$full" | sort | tr '\n' ' ')
    if [ "$listing" != "out.depth.exr out.png stats.json " ]; then fail "$label: left files behind: $listing"; fi
}

# expect_exit STATUS NEEDLES ARGS...: expect_error, and the exit status is STATUS (2 for usage
# errors: unknown or malformed flags and commands, bad flag values; 1 for run-time failures).
expect_exit() {
    local want=$1 got
    shift
    expect_error "$@"
    got=$(cat "$WORK/empty.rc")
    if [ "$got" -ne "$want" ]; then fail "semshade ${*:2}: exit status $got, expected $want"; fi
}

R=(render --out out.png)

# Exit status and did-you-mean.
expect_exit 2 "unknown option '--scen';did you mean --scene?" render --scen x --out out.png
expect_exit 2 "unknown command 'rendr';did you mean render?" rendr
expect_exit 2 "unknown command 'pases';did you mean passes?" bench pases
expect_exit 2 "--preset semantik;did you mean 'semantic'?;preset list" "${R[@]}" --preset semantik
expect_exit 2 "--occlusion-samples 999;[0, 256]" "${R[@]}" --occlusion-samples 999
expect_exit 2 "--light-key-color;'#12345' is not #rrggbb" "${R[@]}" --light-key-color '#12345'
expect_exit 2 "--shading;'fancy';{semantic|ssdo|ssao|flat}" "${R[@]}" --shading fancy
expect_exit 1 "$WORK/missing.json;no such file" info --scene "$WORK/missing.json"
expect_exit 2 "semantik;did you mean 'semantic'?" preset check semantik

# Usage errors (CLI11).
expect_error "--bogus" "${R[@]}" --bogus
expect_error "frobnicate" frobnicate
expect_error "--width;abc" "${R[@]}" --width abc
expect_error "--out" render --scene builtin:sphere
expect_error "--scene" "${R[@]}" --scene
expect_error "--width" "${R[@]}" --width 1 --width 2
# Size limits: the flag, the value and the limit.
expect_error "--width 0;16384" "${R[@]}" --width 0
expect_error "--width -5;16384" "${R[@]}" --width -5
expect_error "--width 100000;16384" "${R[@]}" --width 100000
expect_error "--height 0;16384" "${R[@]}" --height 0
expect_error "16000x16000;8192x8192" "${R[@]}" --width 16000 --height 16000
# Scenes.
expect_error "empty scene name" "${R[@]}" --scene ''
expect_error "empty scene name" "${R[@]}" --scene '?atoms=10'
expect_error "builtin:nope;builtin:spheres" "${R[@]}" --scene builtin:nope
expect_error "'frob';known: atoms, seed" "${R[@]}" --scene 'builtin:spheres?frob=1'
expect_error "atoms='many'" "${R[@]}" --scene 'builtin:spheres?atoms=many'
expect_error "$WORK/missing.pdb;no such file" "${R[@]}" --scene "$WORK/missing.pdb"
printf 'ATOM\n' >"$WORK/existing.pdb"
expect_error "$WORK/existing.pdb;line 1" "${R[@]}" --scene "$WORK/existing.pdb"
# Bad input files (README "Bad input"): each names the file and the line or JSON path.
SD="$SRC/tests/data/scenes"
RD="$SRC/tests/data/recipes"
expect_error "bad-truncated.json:3:;not valid JSON" "${R[@]}" --scene "$SD/bad-truncated.json"
expect_error "bad-binary.json:1:;not valid JSON" "${R[@]}" --scene "$SD/bad-binary.json"
expect_error "bad-nan.json:2:;not valid JSON" info --scene "$SD/bad-nan.json"
expect_error "bad-zero-radius.json: /templates/0/spheres/1/3;radius must be > 0" info --scene "$SD/bad-zero-radius.json"
expect_error "bad-atom-count.json" export-scene --scene "$SD/bad-atom-count.json" --out out.json
expect_error "$WORK/missing.json;no such file" info --scene "$WORK/missing.json"
printf 'not a scene\n' >"$WORK/scene.txt"
expect_error "$WORK/scene.txt;unknown file type" info --scene "$WORK/scene.txt"
expect_error "bad-unknown-object.json: /composition/space/regions/interior/1/object;unknown object 'nope'" \
    info --scene "$RD/bad-unknown-object.json"
expect_error "bad-count.json: /composition/space/regions/interior/0/count;limit of 1000000 molecules" \
    info --scene "$RD/bad-count.json"
expect_error "bad-unknown-entry.json: /composition/space/regions/interior/0;unknown composition entry" \
    info --scene "$RD/bad-unknown-entry.json"
printf '{"format_version": "2.1", "bounding_box": [[0, 0, 0], [100, 100, 100]], "objects": {"a": {"radius": 0}},
 "composition": {"space": {"regions": {"interior": [{"object": "a", "count": 3}]}}}}' >"$WORK/zero-radius-recipe.json"
expect_error "zero-radius-recipe.json: /objects/a/radius;(0, 1e4]" info --scene "$WORK/zero-radius-recipe.json"
printf '{"format_version": "2.1", "bounding_box": [[0, 0, 0], [100, 100, 100]], "objects": {"b": {"radius": 1}},
 "composition": {"space": {"regions": {"interior": ["v"]}}, "v": {"object": "b", "count": 5000, "regions": {}}}}' \
    >"$WORK/many-compartments.json"
expect_error "many-compartments.json: /composition/v/count;limit of 1000 compartments" info --scene "$WORK/many-compartments.json"
head -c 512 /bin/sh >"$WORK/binary.cif"
expect_error "structure file $WORK/binary.cif" info --scene "$WORK/binary.cif"
head -c 512 /bin/sh >"$WORK/binary.pdb"
expect_error "structure file $WORK/binary.pdb" info --scene "$WORK/binary.pdb"
printf 'data_EMPTY\n_entry.id EMPTY\n' >"$WORK/empty.cif"
expect_error "structure file $WORK/empty.cif;no atoms" info --scene "$WORK/empty.cif"
printf 'ATOM      1  N   GLY A   1       1.000    nan   3.000  1.00 20.00           N\nEND\n' >"$WORK/nan.pdb"
expect_error "structure file $WORK/nan.pdb;non-finite" info --scene "$WORK/nan.pdb"
head -c 2000 /usr/share/freesasa/test-data/1ubq.pdb >"$WORK/truncated.pdb"
printf 'ATOM      1  N   MET A   1      27.3' >>"$WORK/truncated.pdb"
expect_error "structure file $WORK/truncated.pdb" info --scene "$WORK/truncated.pdb"
# --model / --assembly: the flags of file?model=N&assembly=N; ranges named.
NMR=/usr/share/freesasa/test-data/1d3z.pdb
BIO=/usr/lib/python3/dist-packages/pdbfixer/tests/data/4JSV.pdb
expect_error "$NMR;model=11 is out of range;valid 1-10" info --scene "$NMR" --model 11
expect_error "$NMR;model=11 is out of range;valid 1-10" "${R[@]}" --scene "$NMR" --model 11
expect_error "--model 0;[1, 1000000]" export-scene --scene "$NMR" --model 0 --out out.json
expect_error "--model 3;model=2" info --scene "$NMR?model=2" --model 3
expect_error "$BIO;no assembly 9;assemblies: 1, 2" info --scene "$BIO" --assembly 9
expect_error "--assembly;only structure files;builtin:sphere" info --scene builtin:sphere --assembly 1
expect_error "--model;abc" info --scene "$NMR" --model abc
# Output paths.
expect_error "out.jpg;.png or .exr" render --out out.jpg
expect_error "$WORK/no-such-dir/out.png;does not exist" render --out "$WORK/no-such-dir/out.png"
expect_error "$WORK/no-such-dir/s.json;does not exist" "${R[@]}" --stats "$WORK/no-such-dir/s.json"
# An unwritable directory: permissions stop everyone but root; sysfs refuses root too.
if [ "$(id -u)" -eq 0 ]; then
    ro=/sys
else
    ro="$WORK/read-only"
    mkdir -p "$ro"
    chmod 555 "$ro"
fi
expect_error "$ro/out.png;not writable" render --out "$ro/out.png"
# Buffers and camera.
expect_error "'bogus';known: position,normal,depth,id,albedo" "${R[@]}" --aov depth,bogus
expect_error "'bogus'" "${R[@]}" --aov depth,bogus --stats stats.json
expect_error "--view-dir;1,2" "${R[@]}" --view-dir 1,2
expect_error "--view-dir;x" "${R[@]}" --view-dir 1,x,0
expect_error "--up;parallel;--view-dir" "${R[@]}" --view-dir 0,0,1 --up 0,0,-3
expect_error "--up;non-zero" "${R[@]}" --up 0,0,0
expect_error "--fov" "${R[@]}" --fov 180
expect_error "--fov;--ortho" "${R[@]}" --fov 30 --ortho 10
expect_error "--device;no-such-device" "${R[@]}" --device no-such-device
expect_error "--runs" bench gbuffer --runs 2
expect_error "--runs" bench accuracy --runs 2
expect_error "reference mode 'foo';matched" bench accuracy --reference-mode foo
expect_error "--views;'stage9'" bench accuracy --views stage1,stage9
expect_error "--reference-rays" bench accuracy --reference-rays 2
expect_error "--runs" bench lod --runs 2
expect_error "--quality;fancy" bench lod --quality fancy
expect_error "--lod-pixels 0;[0.01, 64]" "${R[@]}" --lod-pixels 0
printf '{"version":1,"occlusion":{"samples":999}}' > "$WORK/bad-preset.json"
expect_error "bad-preset.json: /occlusion/samples;[0, 256]" preset check "$WORK/bad-preset.json"
expect_error "bad-preset.json: /occlusion/samples" "${R[@]}" --preset "$WORK/bad-preset.json"
expect_error "--preset nope;no such file" "${R[@]}" --preset nope
expect_error "--occlusion-samples 999;[0, 256]" "${R[@]}" --occlusion-samples 999
expect_error "--shading;fancy" "${R[@]}" --shading-mode fancy

# Hostile input: nesting, non-regular files, long values, colliding outputs, absurd numbers.
python3 -c "print('{\"version\":1,\"occlusion\":{\"near_radius\":' + '['*100000 + ']'*100000 + '}}')" >"$WORK/deep.json"
expect_error "deep.json: /occlusion/near_radius/0/0;nested deeper than 64 levels" preset check "$WORK/deep.json"
expect_error "deep.json: /occlusion/near_radius/0/0;nested deeper than 64 levels" "${R[@]}" --preset "$WORK/deep.json"
python3 -c "print('{\"version\":1,\"compartments\":[' + '{\"name\":\"a\",\"children\":['*80 + ']}'*80 + ']}')" >"$WORK/deep-scene.json"
expect_error "deep-scene.json: /compartments/0/children/0;nested deeper than 64 levels" info --scene "$WORK/deep-scene.json"
mkfifo "$WORK/fifo.json"
expect_error "fifo.json: is a FIFO, not a regular file" preset check "$WORK/fifo.json"
mkdir "$WORK/dir-preset.json"
expect_error "dir-preset.json: is a directory" preset check "$WORK/dir-preset.json"
ln -s "$WORK/loop-b.json" "$WORK/loop-a.json"
ln -s "$WORK/loop-a.json" "$WORK/loop-b.json"
expect_error "loop-a.json: a symbolic link loop" preset check "$WORK/loop-a.json"
python3 -c "print('{\"version\":1,\"occlusion\":{\"near_radius\":[' + ','.join(['1'] * 100000) + ']}}')" >"$WORK/long.json"
expect_error "/occlusion/near_radius;got [1,1,1" preset check "$WORK/long.json"
if [ "$(wc -c <"$WORK/empty.err")" -gt 300 ]; then fail "a long bad value is quoted whole: $(wc -c <"$WORK/empty.err") bytes"; fi
printf '{"version":1,"compartments":[{"name":"a"}],"templates":[{"name":"t","spheres":[[0,0,0,1]]}],"instances":[{"template":"t","compartment":"a","position":[1e308,0,0]}]}' >"$WORK/far.json"
expect_error "far.json: /instances/0/position/0;1e9" info --scene "$WORK/far.json"
expect_exit 2 "--stats;the same file as --out" render --scene builtin:sphere --out out.png --stats out.png
expect_exit 2 "--aov depth;the same file as --aov depth" "${R[@]}" --aov depth,normal,depth
expect_exit 2 "--fov;1e-30" "${R[@]}" --fov 1e-30
expect_exit 2 "--atoms;'-5'" bench gbuffer --atoms=-5
expect_exit 2 "--atoms;'1e3x'" bench gbuffer --atoms 1000,1e3x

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
cases=$((cases + 1))
run_as flag "$WORK" info --scene "$NMR" --model 2 --assembly 0 --json
run_as spec "$WORK" info --scene "$NMR?model=2&assembly=0" --json
if [ "$(cat "$WORK/flag.rc")" -ne 0 ] || [ "$(cat "$WORK/spec.rc")" -ne 0 ]; then
    fail "info --model 2: exit $(cat "$WORK/flag.rc"), ?model=2: exit $(cat "$WORK/spec.rc"): $(cat "$WORK/flag.err" "$WORK/spec.err")"
elif ! python3 - "$WORK/flag.out" "$WORK/spec.out" <<'EOF'; then
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for j in (a, b):
    j.pop("load_seconds")
assert a == b, "flags and spec parameters differ"
assert a["atoms"] == 1231, a["atoms"]  # ATOM/HETATM records of 1d3z MODEL 2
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
    echo "cli_errors: $failures failure(s) in $cases cases" >&2
    exit 1
fi
echo "cli_errors: all $cases cases passed"
