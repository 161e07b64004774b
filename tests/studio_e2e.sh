#!/usr/bin/env bash
# End to end with real X events (Xvfb + xdotool): open a small builtin:hiv with a copy of a
# shipped preset, save it once (the normalised baseline), switch to paint mode with the P key,
# click a region in the viewport, press Ctrl+S; the saved preset must differ from the
# baseline in exactly that region's casts_shadow flag. A screenshot of the screen (ImageMagick
# import) must show a viewport that is neither empty nor uniform. Ctrl+Q then quits with 0.
# The save is an atomic write (io::OutputSet): it removes a stale temporary of edit.json (dead
# PID), leaves a live writer's, and leaves none of its own.
#
#   tests/studio_e2e.sh build/bin/semshade-studio [SOURCE_DIR]
set -euo pipefail
studio=$(readlink -f "$1")
src=$(readlink -f "${2:-$(dirname "$0")/..}")
for tool in xvfb-run xdotool import oiiotool python3; do
    command -v "$tool" >/dev/null || { echo "studio_e2e: FAIL: $tool is missing (./setup.sh installs it)" >&2; exit 1; }
done
tmp=$(mktemp -d)
live=
trap '[ -n "$live" ] && kill "$live" 2>/dev/null; rm -rf "$tmp"' EXIT
cp "$src/presets/semantic-shadows.json" "$tmp/edit.json"
export XDG_CONFIG_HOME="$tmp/config"

cat >"$tmp/drive.sh" <<'EOF'
#!/usr/bin/env bash
# Runs inside xvfb-run: DISPLAY is the fresh server.
set -uo pipefail
studio=$1 tmp=$2
log="$tmp/out.txt"
fail() { echo "studio_e2e: FAIL: $*" >&2; kill "$pid" 2>/dev/null; exit 1; }
wait_for() { # pattern timeout_s
    local end=$((SECONDS + $2))
    until grep -q "$1" "$log"; do
        [ $SECONDS -lt $end ] || return 1
        kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.2
    done
}
cd "$tmp"
"$studio" --scene 'builtin:hiv?scale=0.3' --preset "$tmp/edit.json" --width 1600 --height 1000 --no-ini >"$log" 2>&1 &
pid=$!
wait_for '^studio: frame 1 ' 300 || fail "no first frame"
# Window layout is fixed: the viewport's image spans x 340..1184, y 40..700 at 1600x1000.
xdotool mousemove 600 200
sleep 0.3
xdotool key ctrl+s
wait_for '^studio: saved ' 30 || fail "Ctrl+S did not save"
cp "$tmp/edit.json" "$tmp/baseline.json"
xdotool key p
sleep 0.3
# Click regions until one is painted (the first point may be background).
for point in "762 370" "700 330" "830 420" "650 450" "880 300"; do
    set -- $point
    xdotool mousemove "$1" "$2"
    sleep 0.5
    xdotool click 1
    sleep 0.5
    grep -q '^studio: edit paint ' "$log" && break
done
grep -q '^studio: edit paint ' "$log" || fail "no click painted a region"
saves=$(grep -c '^studio: saved ' "$log")
xdotool key ctrl+s
end=$((SECONDS + 30))
until [ "$(grep -c '^studio: saved ' "$log")" -gt "$saves" ]; do
    [ $SECONDS -lt $end ] || fail "second Ctrl+S did not save"
    sleep 0.2
done
# Let the repainted frame arrive, move the cursor off the viewport, then photograph the screen.
sleep 2
xdotool mousemove 5 990
sleep 1
import -window root "$tmp/screen.png" || fail "import could not take a screenshot"
xdotool key ctrl+q
for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$pid" 2>/dev/null && fail "Ctrl+Q did not quit"
wait "$pid" || fail "studio exited with $?"
exit 0
EOF
chmod +x "$tmp/drive.sh"

true &
dead=$!
wait "$dead"
: >"$tmp/.edit.tmp$dead-0.json" # left by a killed save
sleep 900 &
live=$!
: >"$tmp/.edit.tmp$live-0.json" # being written by a live process

status=0
xvfb-run -a -s '-screen 0 1600x1000x24' "$tmp/drive.sh" "$studio" "$tmp" || status=$?
if [ "$status" -ne 0 ]; then
    sed 's/^/  | /' "$tmp/out.txt" >&2 || true
    exit 1
fi

[ ! -e "$tmp/.edit.tmp$dead-0.json" ] || { echo "studio_e2e: FAIL: the save left a dead PID's temporary" >&2; exit 1; }
[ -e "$tmp/.edit.tmp$live-0.json" ] || { echo "studio_e2e: FAIL: the save removed a live writer's temporary" >&2; exit 1; }
left=$(find "$tmp" -maxdepth 1 -name '.edit.tmp*' ! -name ".edit.tmp$live-0.json" -printf '%f ')
[ -z "$left" ] || { echo "studio_e2e: FAIL: temporaries left by the studio: $left" >&2; exit 1; }

# Exactly that region's casts_shadow changed (to false), nothing else.
painted=$(sed -n 's/^studio: edit paint casts shadow off: //p' "$tmp/out.txt" | head -1)
[ -n "$painted" ] || { echo "studio_e2e: FAIL: no paint edit logged" >&2; exit 1; }
python3 - "$tmp/baseline.json" "$tmp/edit.json" "$painted" <<'EOF'
import json, sys
base, saved, painted = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), sys.argv[3]
def leaves(j, prefix=()):
    if isinstance(j, dict):
        for k, v in j.items():
            yield from leaves(v, prefix + (k,))
    else:
        yield prefix, json.dumps(j)
a, b = dict(leaves(base)), dict(leaves(saved))
diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
expected = [("regions", painted, "casts_shadow")]
if diff != expected or b[expected[0]] != "false":
    sys.exit(f"studio_e2e: FAIL: saved preset differs in {diff}, expected only {expected} = false")
print(f"studio_e2e: saved preset changed exactly regions/{painted}/casts_shadow to false")
EOF

# The viewport in the screenshot: not empty, not uniform.
oiiotool "$tmp/screen.png" --cut 600x500+460+120 -o "$tmp/viewport.png"
stats=$(oiiotool --stats "$tmp/viewport.png")
max=$(echo "$stats" | awk '/Stats Max:/ {m = $3; if ($4 > m) m = $4; if ($5 > m) m = $5; print m}')
dev=$(echo "$stats" | awk '/Stats StdDev:/ {print ($3 + $4 + $5) / 3}')
echo "studio_e2e: viewport max $max, mean stddev $dev (of 255)"
awk -v m="$max" 'BEGIN { exit !(m >= 120) }' || { echo "studio_e2e: FAIL: viewport is (nearly) black" >&2; exit 1; }
awk -v d="$dev" 'BEGIN { exit !(d >= 15) }' || { echo "studio_e2e: FAIL: viewport is (nearly) uniform" >&2; exit 1; }
# SEMSHADE_STUDIO_SHOTS=DIR keeps the screenshot for a person to look at.
[ -n "${SEMSHADE_STUDIO_SHOTS:-}" ] && cp "$tmp/screen.png" "$SEMSHADE_STUDIO_SHOTS/studio_e2e.png"
echo "studio_e2e: ok"
