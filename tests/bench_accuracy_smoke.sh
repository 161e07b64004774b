#!/bin/sh
# Smoke test of `semshade bench accuracy --quick` on a tiny configuration: the CSV and JSON
# have the documented columns and keys, one row per view × configuration, finite errors in
# range, and the Pareto plot script turns the JSON into a PNG. No timing is asserted.
# usage: bench_accuracy_smoke.sh SEMSHADE_BINARY SOURCE_DIR
set -eu
bin=$1
src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# SEMSHADE_PROGRESS_MIN_SECONDS=0: every step's progress line, however fast the machine.
SEMSHADE_PROGRESS_MIN_SECONDS=0 "$bin" bench accuracy --quick --views stage1,hard --width 64 --height 36 \
    --reference-rays 16 --converged-frames 1 --reference-cache "$dir/cache" --out "$dir/acc" >"$dir/stdout" 2>"$dir/stderr"
grep -q 'mean standard error' "$dir/stdout"
grep -q 'wrote ' "$dir/stdout"
grep -q '^semshade: \[2/2\] hard reference: 64x36 pixels, 16 rays per pixel and radius, ' "$dir/stderr" # the progress lines
grep -q '^semshade: \[1/2\] stage1 configurations: 6 configurations, ' "$dir/stderr"
/usr/bin/python3 - "$dir/acc.csv" "$dir/acc.json" <<'PY'
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
header = ["view", "family", "config", "quality", "samples", "halton", "rotation", "blur", "shadow_steps", "scale",
          "ms_total", "ms_gbuffer", "ms_occlusion", "ms_blur_occlusion", "ms_shadow", "ms_blur_shadow",
          "ms_composite", "ref_vis_rmse", "ref_vis_mae", "ref_img_rmse", "ref_img_mae", "conv_vis_rmse",
          "conv_vis_mae", "conv_img_rmse", "conv_img_mae"]
assert list(rows[0].keys()) == header, rows[0].keys()
data = json.load(open(sys.argv[2]))
for key in ["device", "scene", "width", "height", "runs", "roofline", "reference", "views", "configs", "summary"]:
    assert key in data, key
assert data["reference"]["rays"] == 16 and data["reference"]["mode"] == "matched"
assert [v["view"] for v in data["views"]] == ["stage1", "hard"]
n = len(data["summary"])
assert n == 6, n  # --quick: four quality levels and two sample counts
assert len(rows) == 2 * n == len(data["configs"])
assert sorted(r["quality"] for r in rows if r["quality"]) == sorted(["low", "medium", "high", "ultra"] * 2)
for r in rows:
    assert float(r["ms_total"]) > 0
    for k in header[17:]:
        v = float(r[k])
        assert math.isfinite(v) and 0 <= v <= 1, (k, v)
    assert float(r["ref_vis_mae"]) <= float(r["ref_vis_rmse"]) + 1e-12
for v in data["views"]:
    assert v["pixels"] > 100, v
    assert 0 < v["reference_mean_standard_error"] < 0.2, v
PY
# Again from the reference cache: the same references, so the same errors vs the reference.
"$bin" bench accuracy --quick --views stage1,hard --width 64 --height 36 --reference-rays 16 --converged-frames 1 \
    --reference-cache "$dir/cache" --out "$dir/again" >"$dir/stdout2" 2>"$dir/stderr2"
test "$(grep -c 'reference read from' "$dir/stderr2")" = 2
/usr/bin/python3 - "$dir/acc.json" "$dir/again.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for x, y in zip(a["views"], b["views"]):
    assert x["reference_mean_standard_error"] == y["reference_mean_standard_error"], (x, y)
PY
/usr/bin/python3 "$src/tests/bench/pareto_plot.py" "$dir/acc.json" "$dir/pareto.png" >/dev/null
head -c 8 "$dir/pareto.png" | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a'
echo "bench accuracy smoke: ok"
