# Inputs of tests/bad_inputs/outputs.tsv (sourced by tests/bad_inputs/run.sh with $IN and $SRC),
# all under $OUTPUTS: small images, a preset and a scene to collide with, an image that is
# none, and destinations that are directories.
OUTPUTS=$IN/outputs
outputs_noise_ppm() { # FILE: a 32x32 noise image (PPM, which OIIO reads)
    { printf 'P6\n32 32\n255\n'; head -c 3072 /dev/urandom; } >"$1"
}
mkdir -p "$OUTPUTS/a" "$OUTPUTS/b" "$OUTPUTS/dirdest/out.depth.exr" "$OUTPUTS/dirdest/m_b.png" \
    "$OUTPUTS/dirdest/acc.json" "$OUTPUTS/zoom/clutter-zoom-sheet.png"
outputs_noise_ppm "$OUTPUTS/a/x.ppm"
outputs_noise_ppm "$OUTPUTS/b/x.ppm"
outputs_noise_ppm "$OUTPUTS/a.ppm"
outputs_noise_ppm "$OUTPUTS/b.ppm"
cp "$SRC/tests/data/readme/accuracy-pareto.png" "$OUTPUTS/img.png"
cp "$SRC/presets/flat.json" "$OUTPUTS/preset.json"
cp "$SRC/tests/data/scenes/minimal.json" "$OUTPUTS/scene.json"
printf 'not an image\n' >"$OUTPUTS/broken.png"
