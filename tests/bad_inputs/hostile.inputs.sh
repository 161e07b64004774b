# Generated inputs for hostile.tsv (sourced by run.sh with $IN set).
# A recipe asking for ~170 times what its box holds: refused in seconds, naming the count.
printf '{"format_version": "2.1", "name": "overfull", "bounding_box": [[0, 0, 0], [600, 600, 600]],
 "objects": {"ball": {"radius": 14}},
 "composition": {"space": {"regions": {"interior": [{"object": "ball", "count": 900000}]}}}}' >"$IN/overfull-recipe.json"
printf '{"version": 1, "compartments": [{"name": "a"}], "templates": [{"name": "t", "spheres": [[0, 0, 0, 1]]}],
 "instances": [{"template": "t", "compartment": "a", "position": [0, 0, 0]}]}' >"$IN/plain-scene.json"
# PDB coordinates that gemmi's atof would read as numbers.
printf 'ATOM      1  N   GLY A   1     abc.def   2.000   3.000  1.00 20.00           N\nEND\n' >"$IN/letters.pdb"
printf 'ATOM      1  N   GLY A   1       1.000   2.5x0   3.000  1.00 20.00           N\nEND\n' >"$IN/suffix.pdb"
printf 'ATOM      1  N   GLY A   1       1.000   2.000\nEND\n' >"$IN/short-line.pdb"
# gzip: cut in the middle, and not gzip past its magic bytes.
gzip -c /usr/share/freesasa/test-data/1ubq.pdb | head -c 3000 >"$IN/cut.pdb.gz"
printf '\037\213\010\000garbage, not deflate data' >"$IN/corrupt.pdb.gz"
: >"$IN/zero-bytes.cif"
: >"$IN/zero-bytes.pdb"
mkfifo "$IN/fifo.pdb"
ln -s /dev/zero "$IN/zero.pdb"
ln -s /dev/zero "$IN/zero.json"
# Presets that `render` refuses: preset check must refuse them too.
printf '{"version": 1, "levels": {"thresholds": [100, 500, 50]}}' >"$IN/ascending.json"
printf '{"version": 1, "camera": {"bookmarks": [{"name": "top", "distance": 100, "view_dir": [0, 1, 0], "up": [0, -2, 0]}]}}' \
    >"$IN/parallel-bookmark.json"
printf '{"version": 1, "camera": {"bookmarks": [{"name": "side", "distance": 100, "view_dir": [1, 0, 0], "up": [0, 1, 0]}]}}' \
    >"$IN/side-bookmark.json"
# A value with a NUL and terminal escapes in it.
printf '{"version": 1, "shading": {"mode": "sem\\u0000antic\\u001b[2J"}}' >"$IN/control-chars.json"
