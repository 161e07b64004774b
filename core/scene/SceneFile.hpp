// Scene files: JSON, versioned. `semshade export-scene` writes any loaded scene (builtin:hiv
// included) in this format; `--scene FILE.json` reads it back into the same scene.
//
// Schema, version 1 (unknown keys are errors; every error names the file and the JSON path,
// e.g. "scene.json: /instances/12/template: unknown template 'foo'"):
//
//   {
//     "version": 1,                                   required, must be 1
//     "name": "my scene",                             optional
//     "compartments": [                               required: the hierarchy, top level first
//       { "name": "virion",                           required, non-empty, no '/', unique among siblings
//         "color": "#f09632",                         optional (see colours below)
//         "children": [ { "name": "capsid", ... } ] } optional, same form, nested up to depth 32
//     ],
//     "templates": [                                  required: molecule templates, one of three sources
//       { "name": "albumin",                          required, unique
//         "procedural": {                             a stand-in sized from its mass (ProceduralMolecule.hpp)
//           "mass_da": 66500,                         required, (0, 1e8]
//           "seed": 3,                                optional, default 1
//           "shape": "globular",                      optional: globular|sphere|chain|trinodular|y
//           "subunits": 3, "length": 0,               optional (shape-specific; 0 = default)
//           "density": 1.35, "atom_volume": 20,       optional: g/cm^3; Å^3 per sphere (20 = heavy atoms)
//           "roughness": 2.5,                         optional: Å of surface bumps
//           "color": "#dbc494" } },                   optional
//       { "name": "lipid",
//         "spheres": [[0, 0, 6.5, 4], ...],           explicit atoms: x, y, z, radius in Å (radius > 0,
//         finite) "color": "#a3db75"  or  "colors": [...],    one colour, or one per sphere; default grey
//         "element": "C"      or  "elements": [...] },optional, one or one per sphere
//       { "name": "ubq",
//         "structure": { "path": "1ubq.pdb",          required: .pdb/.ent/.cif/.mmcif (+.gz), relative to
//         this file
//                        "chains": ["A"],             optional: chains to keep (default: every chain of the
//                        model) "model": 1 },                optional: 1-based model (StructureImport.hpp)
//         "color": "#rrggbb" },                       optional: recolours every atom (default: chain palette)
//     ],
//     "instances": [                                  required (may be empty)
//       { "template": "albumin",                      required: a template name
//         "compartment": "plasma",                    required: a compartment path, e.g. "virion/capsid"
//         "position": [x, y, z],                      required, Å, finite
//         "rotation": [w, x, y, z],                   optional unit quaternion (normalised on load), default
//         identity "color": "#rrggbb" }                        optional: overrides the template's colours
//     ]
//   }
//
// Colours: "#rrggbb" or "#rrggbbaa" (sRGB hex), or [r, g, b] / [r, g, b, a] with components in
// [0, 1]. An instance colour with alpha 00 means "use the template's colours".
//
// Limits (beyond them a file is refused, never half-loaded): file size 1 GiB; 10,000
// compartments; 100,000 templates; 5,000,000 spheres per template and 50,000,000 over all
// templates; 20,000,000 instances; 10^10 atoms over all instances.
#pragma once

#include "scene/Scene.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace semshade {

class ProgressSink;

constexpr int kSceneFileVersion = 1;
constexpr uint64_t kMaxSceneFileBytes = uint64_t(1) << 30;
constexpr size_t kMaxSceneCompartments = 10'000;
constexpr int kMaxSceneDepth = 32;
constexpr size_t kMaxSceneTemplates = 100'000;
constexpr size_t kMaxTemplateSpheres = 5'000'000;
constexpr size_t kMaxSceneTemplateSpheres = 50'000'000;
constexpr size_t kMaxSceneInstances = 20'000'000;
constexpr uint64_t kMaxSceneAtoms = 10'000'000'000ull;
/// Largest |coordinate| of a template sphere or an instance position, in Å (a metre is 1e10).
constexpr double kMaxSceneCoordinate = 1e9;

/// True when the path names a scene file (extension .json, any case).
bool isSceneFilePath(const std::filesystem::path& path);

/// Parses scene-file text (or a cellPACK 2.x recipe, which it packs: CellpackRecipe.hpp);
/// `label` names the file in error messages. Throws
/// std::invalid_argument("label: /json/path: what") or ("label:line:column: ...") for syntax.
/// `progress` (optional) hears "reading scene file LABEL" and a recipe's packing.
/// `allowPartialRecipe` (scene spec recipe.json?partial=1): a recipe whose molecules do not all
/// fit is packed as far as it goes with a warning instead of refused; a scene file with it is
/// refused (nothing is packed there).
Scene parseSceneJson(const std::string& text, const std::string& label, ProgressSink* progress = nullptr,
                     bool allowPartialRecipe = false);

/// Reads and parses a scene file (size limit checked before reading).
Scene readSceneFile(const std::filesystem::path& path, ProgressSink* progress = nullptr,
                    bool allowPartialRecipe = false);

/// The scene as scene-file text: templates as explicit sphere lists, numbers in their
/// shortest exact form, one instance per line. parseSceneJson(sceneToJson(s)) == s.
std::string sceneToJson(const Scene& scene);

/// Writes sceneToJson(scene) atomically (temporary file + rename).
void writeSceneFile(const std::filesystem::path& path, const Scene& scene);

} // namespace semshade
