#!/usr/bin/env bash
# Smoke test of semshade-studio under Xvfb: it starts, renders the spheres scene, writes a
# screenshot of its window and exits 0; the viewport part of the screenshot shows shaded
# molecules (not black, not uniform); no layout file lands in the working directory. The UI's
# frame rate while rendering is printed, not asserted (benchmarks are not tests: a loaded CI
# machine must not fail it); SEMSHADE_STUDIO_MIN_FPS=20 turns it into a check on a quiet machine.
#
#   tests/studio_smoke.sh build/bin/semshade-studio
set -euo pipefail
studio=$(readlink -f "$1")
min_fps=${SEMSHADE_STUDIO_MIN_FPS:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
export XDG_CONFIG_HOME="$tmp/config"

fail() { echo "studio_smoke: FAIL: $*" >&2; [ -f "$tmp/out.txt" ] && sed 's/^/  | /' "$tmp/out.txt" >&2; exit 1; }

status=0
xvfb-run -a -s '-screen 0 1600x1000x24' "$studio" --scene 'builtin:spheres' --width 1600 --height 1000 \
    --frames 10 --screenshot "$tmp/shot.png" --no-ini >"$tmp/out.txt" 2>&1 || status=$?
[ "$status" -eq 0 ] || fail "exit status $status"
[ -s "$tmp/shot.png" ] || fail "no screenshot written"
grep -q '^studio: frame [0-9]* [0-9]*x[0-9]* ' "$tmp/out.txt" || fail "no frame was rendered"
[ ! -e "$tmp/imgui.ini" ] || fail "imgui.ini written into the working directory"

# The viewport's centre (the window layout is fixed: viewport spans x 340..1184 at 1600x1000).
oiiotool "$tmp/shot.png" --cut 400x300+560+200 -o "$tmp/viewport.png"
stats=$(oiiotool --stats "$tmp/viewport.png")
max=$(echo "$stats" | awk '/Stats Max:/ {m = $3; if ($4 > m) m = $4; if ($5 > m) m = $5; print m}')
dev=$(echo "$stats" | awk '/Stats StdDev:/ {print ($3 + $4 + $5) / 3}')
echo "studio_smoke: viewport max $max, mean stddev $dev (of 255)"
awk -v m="$max" 'BEGIN { exit !(m >= 120) }' || fail "viewport is (nearly) black: max $max"
awk -v d="$dev" 'BEGIN { exit !(d >= 15) }' || fail "viewport is (nearly) uniform: stddev $dev"

fps=$(sed -n 's/^studio: ui \([0-9.]*\) frames\/s while rendering.*/\1/p' "$tmp/out.txt" | tail -1)
if [ -n "$fps" ]; then
    echo "studio_smoke: UI $fps frames/s while rendering"
    [ -z "$min_fps" ] || awk -v f="$fps" -v m="$min_fps" 'BEGIN { exit !(f >= m) }' || fail "UI only $fps frames/s while rendering (need $min_fps)"
fi
# SEMSHADE_STUDIO_SHOTS=DIR keeps the screenshot for a person to look at.
[ -n "${SEMSHADE_STUDIO_SHOTS:-}" ] && cp "$tmp/shot.png" "$SEMSHADE_STUDIO_SHOTS/studio_smoke.png"
echo "studio_smoke: ok"
