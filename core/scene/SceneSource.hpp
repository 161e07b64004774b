// Resolving a scene spec given on the command line: "builtin:NAME?key=value&..." for the
// embedded scenes, or a scene file, cellPACK recipe or structure file (with ?model=&assembly=).
#pragma once

#include "scene/Scene.hpp"

#include <map>
#include <string>

namespace semshade {

class ProgressSink;

struct SceneSpec {
    std::string name;                          ///< "builtin:spheres" or a path
    std::map<std::string, std::string> params; ///< the ?key=value pairs
};

/// Splits "builtin:spheres?count=3000&seed=7"; throws std::invalid_argument on malformed text.
SceneSpec parseSceneSpec(const std::string& text);

/// --help text of every scene spec and its parameters (what loadScene accepts); kept beside it.
extern const char* const kSceneSpecHelp;

/// Loads a scene; errors name the spec and the offending parameter. Building, packing and
/// reading report to `progress` (optional).
Scene loadScene(const std::string& text, ProgressSink* progress = nullptr);

/// One sphere of radius 10 Å at `centre` (default the origin) in compartment "sphere".
Scene makeSphereScene(glm::dvec3 centre = glm::dvec3(0.0), double radius = 10.0);

/// A seeded cluster of small molecules (about 12 atoms each) in three compartments:
/// "cluster", "cluster/core" and "satellite". `atoms` is the approximate total atom count.
Scene makeSpheresScene(int atoms = 3000, uint32_t seed = 1);

} // namespace semshade
