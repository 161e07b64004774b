# Inputs of tests/bad_inputs/outputs.tsv (sourced by tests/bad_inputs/run.sh with $IN and $SRC):
# small images, a preset and a scene to collide with, and destinations that are directories.
ppm() { # ppm FILE: a 32x32 noise image (PPM, which OIIO reads)
    { printf 'P6\n32 32\n255\n'; head -c 3072 /dev/urandom; } >"$1"
}
mkdir -p "$IN/a" "$IN/b" "$IN/dirdest/out.depth.exr" "$IN/dirdest/m_b.png" "$IN/dirdest/acc.json" \
    "$IN/zoom/clutter-zoom-sheet.png"
ppm "$IN/a/x.ppm"
ppm "$IN/b/x.ppm"
ppm "$IN/a.ppm"
ppm "$IN/b.ppm"
cp "$SRC/tests/data/readme/accuracy-pareto.png" "$IN/img.png"
cp "$SRC/presets/flat.json" "$IN/preset.json"
cp "$SRC/tests/data/scenes/minimal.json" "$IN/scene.json"
printf 'not an image\n' >"$IN/broken.png"
