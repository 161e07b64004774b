#!/usr/bin/env bash
# Smoke test of `semshade experiment clutter-zoom` at a tiny size (no timing assertions): it
# exits 0 and writes the 20 renders, the CSV (header, 4 zoom levels x 5 configurations, every
# clutter value at least the regularisers' 1.248283 and equal to `semshade clutter` of its own
# PNG), the Markdown table, the contact sheet (size from the layout, not blank) and the plot.
# Bad --size values fail with one line.
#
#   tests/clutter_zoom_smoke.sh build/bin/semshade
set -euo pipefail
semshade=$(readlink -f "$1")
py=/usr/bin/python3
[ -x "$py" ] || py=python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out="$tmp/exp"

fail() { echo "clutter_zoom_smoke: FAIL: $*" >&2; [ -f "$tmp/log.txt" ] && sed 's/^/  | /' "$tmp/log.txt" >&2; exit 1; }

"$semshade" experiment clutter-zoom --out "$out" --width 96 --height 54 >"$tmp/log.txt" 2>&1 || fail "exit status $?"
grep -q '^\[20/20\] zoom 4' "$tmp/log.txt" || fail "no progress line for the 20th render"
for f in clutter-zoom.csv clutter-zoom.md clutter-zoom-sheet.png clutter-zoom-plot.png; do
    [ -s "$out/$f" ] || fail "$f missing or empty"
done
# Atomic writes leave no temporaries behind.
leftover=$(find "$out" -name '.*' -type f | head -1)
[ -z "$leftover" ] || fail "temporary file left: $leftover"

# semshade clutter on one render gives the CSV's value.
"$semshade" clutter --json "$out/zoom3-semantic.png" >"$tmp/one.json" || fail "semshade clutter on a render failed"

"$py" - "$out" "$tmp/one.json" <<'EOF' || fail "outputs are not what they claim"
import csv, json, os, sys
from PIL import Image
out, one = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(os.path.join(out, "clutter-zoom.csv"))))
assert list(rows[0].keys()) == ["zoom", "distance", "config", "clutter", "color", "contrast", "orientation", "image"], rows[0].keys()
configs = ["ssao", "semantic", "semantic-shadows", "flat", "semantic-outlines"]
assert [(int(r["zoom"]), r["config"]) for r in rows] == [(z, c) for z in range(1, 5) for c in configs], rows
distances = [float(r["distance"]) for r in rows[::5]]
assert distances == sorted(distances, reverse=True) and len(set(distances)) == 4, distances
for r in rows:
    assert float(r["clutter"]) >= 1.248283 - 1e-6, r
    img = Image.open(os.path.join(out, r["image"]))
    assert img.size == (96, 54), (r["image"], img.size)
    assert len(set(img.convert("L").getdata())) > 4, r["image"] + " is (nearly) uniform"
mine = json.load(open(one))[0]
row = next(r for r in rows if r["image"] == "zoom3-semantic.png")
assert abs(mine["clutter"] - float(row["clutter"])) <= 2e-6 * mine["clutter"] + 1e-6, (mine, row)
md = open(os.path.join(out, "clutter-zoom.md")).read().splitlines()
table = [l for l in md if l.startswith("|")]
assert len(table) == 2 + 5 + 1, table
for label, c in zip(["SSAO baseline", "semantic SSDO", "semantic SSDO + shadows", "flat (reference)",
                     "semantic SSDO + outlines"], configs):
    line = next(l for l in table if l.startswith("| " + label + " |"))
    values = [float(v) for v in line.strip("|").split("|")[1:]]
    assert values == [round(float(r["clutter"]), 3) for r in rows if r["config"] == c], (line, c)
sheet = Image.open(os.path.join(out, "clutter-zoom-sheet.png")).convert("RGB")
assert sheet.width > 4 * 96 and sheet.height > 5 * 54, sheet.size
grey = sheet.convert("L")
assert min(grey.getdata()) < 60 and max(grey.getdata()) > 200, "sheet has no text/contrast"
plot = Image.open(os.path.join(out, "clutter-zoom-plot.png"))
assert plot.width >= 400 and plot.height >= 300, plot.size
print("clutter_zoom_smoke: csv, table, sheet %dx%d, plot %dx%d ok" % (sheet.width, sheet.height, plot.width, plot.height))
EOF

for bad in 10x10 abc 96x 96x54x2; do
    status=0
    "$semshade" experiment clutter-zoom --out "$tmp/bad" --size "$bad" >"$tmp/bad.txt" 2>&1 || status=$?
    [ "$status" -ne 0 ] || fail "--size $bad accepted"
    [ "$(wc -l <"$tmp/bad.txt")" -eq 1 ] || fail "--size $bad: not a one-line error: $(cat "$tmp/bad.txt")"
    grep -q -- "--size $bad" "$tmp/bad.txt" || fail "--size $bad: error does not name the flag: $(cat "$tmp/bad.txt")"
done
echo "clutter_zoom_smoke: ok"
