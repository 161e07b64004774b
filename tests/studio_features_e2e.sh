#!/usr/bin/env bash
# End to end with real X events (Xvfb + xdotool) for the studio's newer features, on a small
# builtin:hiv with a copy of a shipped preset:
#   - progressive refinement: the view converges (log "refine N/N ... converged") and then the
#     process stops using the CPU (under 0.15 CPU-seconds in 3 s: with no input, the worker
#     asleep and no timer due the UI draws no frame at all and sleeps in glfwWaitEvents; a
#     refining worker alone takes up to 2 per s, and redrawing 10 frames/s in software GL once
#     took a whole core on a fresh Debian root);
#   - visibility: clicking virion/capsid's V box hides it (edit logged, the viewport changes);
#   - previews: dragging the view renders half-size single frames, the resting view full size;
#   - Views: "Add current view", orbit away with the arrow keys, "go" comes back (logged);
#   - Thumbnails: the grid shows, clicking the depth thumbnail shows depth in the viewport;
#   - Scene: a missing file is reported and the scene kept, then builtin:spheres opens;
#   - Ctrl+S: the saved preset has exactly regions/virion/capsid/visible = false and one
#     bookmark "view" looking down -z, besides the baseline.
# Positions are those of the fixed 1600x1000 layout (--no-ini).
#
#   tests/studio_features_e2e.sh build/bin/semshade-studio [SOURCE_DIR]
set -euo pipefail
studio=$(readlink -f "$1")
src=$(readlink -f "${2:-$(dirname "$0")/..}")
for tool in xvfb-run xdotool import oiiotool python3; do
    command -v "$tool" >/dev/null || { echo "studio_features_e2e: FAIL: $tool is missing (./setup.sh installs it)" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$src/presets/semantic-shadows.json" "$tmp/edit.json"
export XDG_CONFIG_HOME="$tmp/config"

cat >"$tmp/drive.sh" <<'EOF'
#!/usr/bin/env bash
set -uo pipefail
studio=$1 tmp=$2
log="$tmp/out.txt"
fail() { echo "studio_features_e2e: FAIL: $*" >&2; kill "$pid" 2>/dev/null; exit 1; }
wait_for() { # pattern timeout_s [min_count]
    local end=$((SECONDS + $2)) n=${3:-1}
    until [ "$(grep -c -- "$1" "$log")" -ge "$n" ]; do
        [ $SECONDS -lt $end ] || return 1
        kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.2
    done
}
mark() { wc -l <"$log"; }
wait_new() { # from_line pattern timeout_s: a line after from_line matches
    local end=$((SECONDS + $3))
    until tail -n +"$(($1 + 1))" "$log" | grep -q -- "$2"; do
        [ $SECONDS -lt $end ] || return 1
        kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.2
    done
}
click() { xdotool mousemove "$1" "$2"; sleep 0.6; xdotool click 1; sleep 0.6; }
cpu_ticks() { awk '{print $14 + $15}' "/proc/$pid/stat"; }
cd "$tmp"
"$studio" --scene 'builtin:hiv?scale=0.3' --preset "$tmp/edit.json" --width 1600 --height 1000 --no-ini \
    --refine 3 >"$log" 2>&1 &
pid=$!

# Refinement: 3 frames, then converged; afterwards the worker sleeps.
wait_for '^studio: frame 1 .* refine 3/3 .*converged' 300 || fail "the first view did not converge in 3 frames"
grep -q '^studio: frame 1 .* refine 1/3 ' "$log" || fail "no first refinement step logged"
xdotool mousemove 5 990
sleep 1
t0=$(cpu_ticks)
sleep 3
t1=$(cpu_ticks)
hz=$(getconf CLK_TCK)
echo "studio_features_e2e: CPU while converged: $(( (t1 - t0) * 1000 / hz )) ms in 3 s"
[ $(( (t1 - t0) * 1000 / hz )) -lt 150 ] || fail "still using the CPU after converging ($((t1 - t0)) ticks in 3 s)"
xdotool key ctrl+s
wait_for '^studio: saved ' 30 || fail "Ctrl+S did not save"
cp "$tmp/edit.json" "$tmp/baseline.json"
import -window root "$tmp/before.png"

# Visibility: the V box of virion/capsid (hierarchy row 4; V is the fifth of six flag columns).
click 281 155
wait_for '^studio: edit visible off: virion/capsid' 10 || fail "clicking capsid's V box did not hide it"
wait_for '^studio: frame 2 .*converged' 300 || fail "no converged frame after hiding the capsid"
xdotool mousemove 5 990
sleep 1
import -window root "$tmp/hidden.png"

# Views: add the current view, orbit away, go back.
click 514 826                         # Views tab
click 576 850                         # Add current view (name field holds "view")
wait_for '^studio: edit add view: view' 10 || fail "Add current view did not add a view"
xdotool mousemove 760 400; sleep 0.3
xdotool key Left Left Left
sleep 1
m=$(mark)
click 566 875                         # go (row 1)
wait_for '^studio: view view' 10 || fail "go did not move to the view"
# The drag below starts from rest: a slow first frame of the new view (PoCL compiling a kernel
# variant for it) would otherwise still be rendering through the whole drag, and its previews,
# each superseded by the next, would never be drawn.
wait_new "$m" "^studio: frame [0-9]* .* converged" 300 || fail "the view did not converge"

# Previews: while a drag orbits the camera the frames are previews (preview.scale 0.5 of the
# viewport, one frame each, no refinement); once it rests, the full size refines again.
full=$(sed -n 's/^studio: frame 1 \([0-9]*\)x\([0-9]*\) .*/\1 \2/p' "$log" | head -1)
read -r fw fh <<<"$full"
pw=$(awk -v w="$fw" 'BEGIN { printf "%d", int(w * 0.5 + 0.5) }')
ph=$(awk -v h="$fh" 'BEGIN { printf "%d", int(h * 0.5 + 0.5) }')
m=$(mark)
xdotool mousemove 700 400 mousedown 1
for i in $(seq 1 12); do xdotool mousemove_relative -- 6 1; sleep 0.12; done
import -window root "$tmp/moving.png"
xdotool mouseup 1
wait_new "$m" "^studio: frame [0-9]* ${pw}x${ph} .* refine 1/1 " 60 || fail "no ${pw}x${ph} preview while dragging"
wait_new "$m" "^studio: frame [0-9]* ${fw}x${fh} .* refine 3/3 .*converged" 300 ||
    fail "the resting view did not return to ${fw}x${fh} and converge"
xdotool mousemove 5 990
sleep 1

# Thumbnails: the grid, then the depth thumbnail into the viewport.
m=$(mark)
click 423 826
wait_new "$m" '^studio: frame .* final .*thumbnails' 300 || fail "no frame with the grid open"
sleep 3
import -window root "$tmp/thumbs.png"
m=$(mark)
click 543 867
wait_new "$m" '^studio: frame .* depth ' 300 || fail "clicking the depth thumbnail did not show depth"

# Scene: a missing file is reported and the scene stays; then builtin:spheres opens.
click 562 826                         # Scene tab
click 670 867                         # path field
xdotool type --delay 20 "$tmp/missing-scene.json"
xdotool key Return
wait_for "^studio: scene $tmp/missing-scene.json not opened" 30 || fail "a missing scene file was not reported"
kill -0 "$pid" 2>/dev/null || fail "the studio died on a missing scene file"
click 900 960                         # leave the text field (empty strip area)
xdotool key ctrl+s
wait_for '^studio: saved ' 30 2 || fail "second Ctrl+S did not save"
click 588 887                         # builtin:spheres
wait_for '^studio: opened scene builtin:spheres' 60 || fail "builtin:spheres did not open"
end=$((SECONDS + 300))
until sed -n '/^studio: opened scene builtin:spheres/,$p' "$log" | grep -q '^studio: frame .*converged'; do
    [ $SECONDS -lt $end ] || fail "no converged frame of the new scene"
    sleep 0.2
done
xdotool key ctrl+q
for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$pid" 2>/dev/null && fail "Ctrl+Q did not quit"
wait "$pid" || fail "studio exited with $?"
exit 0
EOF
chmod +x "$tmp/drive.sh"

status=0
xvfb-run -a -s '-screen 0 1600x1000x24' "$tmp/drive.sh" "$studio" "$tmp" || status=$?
if [ "$status" -ne 0 ]; then
    sed 's/^/  | /' "$tmp/out.txt" >&2 || true
    [ -n "${SEMSHADE_STUDIO_SHOTS:-}" ] && cp "$tmp"/*.png "$SEMSHADE_STUDIO_SHOTS/" 2>/dev/null
    exit 1
fi

# The saved preset: the capsid hidden and one bookmark, nothing else changed.
python3 - "$tmp/baseline.json" "$tmp/edit.json" <<'EOF'
import json, sys
base, saved = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
def leaves(j, prefix=()):
    if isinstance(j, dict):
        for k, v in j.items():
            yield from leaves(v, prefix + (k,))
    else:
        yield prefix, json.dumps(j)
a, b = dict(leaves(base)), dict(leaves(saved))
diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
expected = [("camera", "bookmarks"), ("regions", "virion/capsid", "visible")]
if diff != expected or b[expected[1]] != "false":
    sys.exit(f"studio_features_e2e: FAIL: saved preset differs in {diff}, expected {expected}")
marks = saved["camera"]["bookmarks"]
if len(marks) != 1 or marks[0]["name"] != "view" or marks[0]["view_dir"] != [0, 0, -1] or not marks[0]["distance"] > 0:
    sys.exit(f"studio_features_e2e: FAIL: unexpected bookmarks {marks}")
print("studio_features_e2e: saved preset hides virion/capsid and holds bookmark 'view'")
EOF

# Hiding the capsid changed the viewport's centre (the capsid sits in the middle of the virion;
# it covers a few percent of this crop, and the deterministic converged render of an unchanged
# view differs by 0).
oiiotool "$tmp/before.png" "$tmp/hidden.png" --absdiff --cut 300x300+610+220 -o "$tmp/change.png"
diff=$(oiiotool --stats "$tmp/change.png" | awk '/Stats Avg:/ {print ($3 + $4 + $5) / 3}')
echo "studio_features_e2e: mean change in the viewport centre after hiding the capsid: $diff (of 255)"
awk -v d="$diff" 'BEGIN { exit !(d >= 1) }' || { echo "studio_features_e2e: FAIL: hiding the capsid changed nothing" >&2; exit 1; }
# The thumbnail grid is not uniform.
oiiotool "$tmp/thumbs.png" --cut 820x130+350+850 -o "$tmp/grid.png"
dev=$(oiiotool --stats "$tmp/grid.png" | awk '/Stats StdDev:/ {print ($3 + $4 + $5) / 3}')
echo "studio_features_e2e: thumbnail grid stddev $dev (of 255)"
awk -v d="$dev" 'BEGIN { exit !(d >= 15) }' || { echo "studio_features_e2e: FAIL: the thumbnail grid is uniform" >&2; exit 1; }
[ -n "${SEMSHADE_STUDIO_SHOTS:-}" ] && cp "$tmp/hidden.png" "$SEMSHADE_STUDIO_SHOTS/studio_hidden.png" &&
    cp "$tmp/thumbs.png" "$SEMSHADE_STUDIO_SHOTS/studio_thumbnails.png" &&
    cp "$tmp/moving.png" "$SEMSHADE_STUDIO_SHOTS/studio_moving.png"
echo "studio_features_e2e: ok"
