#!/usr/bin/env bash
# The antialiasing table of README "Antialiasing": RMSE of the 8-bit display image against an
# 8x8-supersampled reference of the same view (--supersample 8: 64 samples per output pixel
# through the same Blackman-Harris filter), for one frame, --refine 16 and --supersample 2 and
# 3, with the median of RUNS timings of each (the stats file's job_wall_ms: every frame, the
# read-back and the downsample; not the scene build or the file write).
#
# usage: tests/bench/antialias_table.sh path/to/semshade [OUTDIR] [RUNS] [WIDTHxHEIGHT]
# RMSE is idiff's over all channels, in display units (sRGB code / 255).
set -euo pipefail
BIN=$(readlink -f "$1")
OUT=${2:-$(mktemp -d)}
RUNS=${3:-5}
SIZE=${4:-320x180}
W=${SIZE%x*}
H=${SIZE#*x}
[ "$RUNS" -ge 5 ] || { echo "RUNS must be at least 5 (medians of >= 5 timings)" >&2; exit 2; }
mkdir -p "$OUT"
PROTEIN=/usr/share/pymol/data/demo/1tii.pdb # Debian package pymol-data

declare -A VIEW
VIEW[hiv-envelope-2600]="--scene builtin:hiv --distance 2600"
VIEW[protein-1tii]="--scene $PROTEIN"
CONFIGS=("1 frame|" "--refine 16|--refine 16" "--supersample 2|--supersample 2" "--supersample 3|--supersample 3")

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
jobms() { sed -n 's/^ *"job_wall_ms": \([0-9.eE+-]*\),*$/\1/p' "$1"; }
frames() { sed -n 's/^ *"frames": \([0-9]*\),*$/\1/p' "$1"; }

printf '| view | method | frames | RMSE vs 8x8 reference | median ms (of %d) |\n|---|---|---|---|---|\n' "$RUNS"
for view in hiv-envelope-2600 protein-1tii; do
    # shellcheck disable=SC2086
    "$BIN" render -q ${VIEW[$view]} --width "$W" --height "$H" --supersample 8 --out "$OUT/$view-ref.png" >/dev/null
    for c in "${CONFIGS[@]}"; do
        label=${c%%|*}
        flags=${c#*|}
        tag=$(echo "$label" | tr -cd 'a-z0-9')
        for run in $(seq "$RUNS"); do
            # shellcheck disable=SC2086
            "$BIN" render -q ${VIEW[$view]} --width "$W" --height "$H" $flags \
                --out "$OUT/$view-$tag.png" --stats "$OUT/$view-$tag-$run.json" >/dev/null
        done
        ms=$(for run in $(seq "$RUNS"); do jobms "$OUT/$view-$tag-$run.json"; done | median)
        # idiff exits non-zero when the images differ, which they do.
        rmse=$( (idiff "$OUT/$view-$tag.png" "$OUT/$view-ref.png" 2>&1 || true) |
            sed -n 's/.*RMS error = \([0-9.eE+-]*\).*/\1/p' | head -1)
        printf '| %s | `%s` | %s | %s | %.0f |\n' "$view" "$label" "$(frames "$OUT/$view-$tag-1.json")" "$rmse" "$ms"
    done
done
echo "(images in $OUT)" >&2
