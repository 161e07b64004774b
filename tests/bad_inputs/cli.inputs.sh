# Generated inputs for cli.tsv (sourced by run.sh with $IN set): files that are cheaper to
# make than to keep (a 100,000-deep preset), or that git cannot keep (FIFOs, link loops).
printf 'ATOM\n' >"$IN/existing.pdb"
printf 'not a scene\n' >"$IN/scene.txt"
printf '{"format_version": "2.1", "bounding_box": [[0, 0, 0], [100, 100, 100]], "objects": {"a": {"radius": 0}},
 "composition": {"space": {"regions": {"interior": [{"object": "a", "count": 3}]}}}}' >"$IN/zero-radius-recipe.json"
printf '{"format_version": "2.1", "bounding_box": [[0, 0, 0], [100, 100, 100]], "objects": {"b": {"radius": 1}},
 "composition": {"space": {"regions": {"interior": ["v"]}}, "v": {"object": "b", "count": 5000, "regions": {}}}}' \
    >"$IN/many-compartments.json"
head -c 512 /bin/sh >"$IN/binary.cif"
head -c 512 /bin/sh >"$IN/binary.pdb"
printf 'data_EMPTY\n_entry.id EMPTY\n' >"$IN/empty.cif"
printf 'ATOM      1  N   GLY A   1       1.000    nan   3.000  1.00 20.00           N\nEND\n' >"$IN/nan.pdb"
head -c 2000 /usr/share/freesasa/test-data/1ubq.pdb >"$IN/truncated.pdb"
printf 'ATOM      1  N   MET A   1      27.3' >>"$IN/truncated.pdb"
# An unwritable directory: permissions stop everyone but root; sysfs refuses root too.
if [ "$(id -u)" -eq 0 ]; then
    RO=/sys
else
    RO="$IN/read-only"
    mkdir -p "$RO"
    chmod 555 "$RO"
fi
printf '{"version":1,"occlusion":{"samples":999}}' >"$IN/bad-preset.json"
python3 -c "print('{\"version\":1,\"occlusion\":{\"near_radius\":' + '['*100000 + ']'*100000 + '}}')" >"$IN/deep.json"
python3 -c "print('{\"version\":1,\"compartments\":[' + '{\"name\":\"a\",\"children\":['*80 + ']}'*80 + ']}')" >"$IN/deep-scene.json"
mkfifo "$IN/fifo.json"
mkdir "$IN/dir-preset.json"
ln -s "$IN/loop-b.json" "$IN/loop-a.json"
ln -s "$IN/loop-a.json" "$IN/loop-b.json"
python3 -c "print('{\"version\":1,\"occlusion\":{\"near_radius\":[' + ','.join(['1'] * 100000) + ']}}')" >"$IN/long.json"
printf '{"version":1,"compartments":[{"name":"a"}],"templates":[{"name":"t","spheres":[[0,0,0,1]]}],"instances":[{"template":"t","compartment":"a","position":[1e308,0,0]}]}' >"$IN/far.json"
# Colour schemes: an unknown scheme, a region colour that is no colour, one for no compartment.
printf '{"version":1,"color":{"scheme":"rainbow"}}' >"$IN/bad-scheme.json"
printf '{"version":1,"regions":{"virion":{"color":"orange"}}}' >"$IN/bad-region-color.json"
printf '{"version":1,"regions":{"sphere/nowhere":{"color":"#ff8800"}}}' >"$IN/region-color-nowhere.json"
# Preset selections: an unknown key, a selection matching nothing.
printf '{"version":1,"selections":{"[C]":{"colour":"#ff0000"}}}' >"$IN/selection-key.json"
printf '{"version":1,"selections":{"/*/Q":{"visible":false}}}' >"$IN/selection-none.json"
