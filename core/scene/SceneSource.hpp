// Resolving a scene spec given on the command line: "builtin:NAME?key=value&..." for the
// embedded scenes, or a scene file, cellPACK recipe or structure file (with ?model=&assembly=).
#pragma once

#include "scene/HivScene.hpp"
#include "scene/Scene.hpp"
#include "scene/StructureImport.hpp"

#include <map>
#include <string>
#include <string_view>

namespace semshade {

class ProgressSink;

struct SceneSpec {
    std::string name;                          ///< "builtin:spheres" or a path
    std::map<std::string, std::string> params; ///< the ?key=value pairs
};

/// Splits "builtin:spheres?count=3000&seed=7"; throws std::invalid_argument on malformed text.
SceneSpec parseSceneSpec(const std::string& text);

/// --help text of every scene spec and its parameters (what loadScene accepts), made from
/// SEMSHADE_SCENE_PARAMS (kernels/shared/schema.h) like the parser's ranges.
extern const std::string kSceneSpecHelp;

/// What a spec asks for, every parameter parsed and range-checked but nothing built or read
/// (the scene-spec fuzz target stops here; loadScene goes on).
struct SceneRequest {
    enum class Kind { Sphere, Spheres, Hiv, SceneFile, Structure } kind = Kind::Sphere;
    std::string name;                 ///< the built-in scene's name or the file's path
    double radius = 10.0;             ///< Sphere
    int atoms = 3000;                 ///< Spheres
    uint32_t seed = 1;                ///< Spheres
    HivParams hiv;                    ///< Hiv
    StructureImportOptions structure; ///< Structure: model and assembly
    bool partial = false;             ///< SceneFile: a recipe may place fewer molecules (?partial=1)
};

/// The help text of a scene-spec parameter ("the N-th model (1-based; default 1)"); throws
/// std::logic_error for a key the kind does not have.
std::string_view sceneParamHelp(SceneRequest::Kind kind, std::string_view key);

/// Resolves a spec; throws std::invalid_argument (one line, the spec quoted at most ~80
/// characters) for malformed text, unknown scenes or parameters, bad numbers, or a path that
/// is neither a scene file nor a structure file (only this last case looks at the file system).
SceneRequest resolveSceneSpec(const std::string& text);

/// Loads a scene; errors name the spec and the offending parameter. Building, packing and
/// reading report to `progress` (optional). `selections` (--hide, --show, a preset's
/// "selections") apply to structure files only: for any other scene they are an error.
Scene loadScene(const std::string& text, ProgressSink* progress = nullptr,
                const std::vector<StructureSelection>& selections = {});

/// One sphere of radius 10 Å at `centre` (default the origin) in compartment "sphere".
Scene makeSphereScene(glm::dvec3 centre = glm::dvec3(0.0), double radius = 10.0);

/// A seeded cluster of small molecules (about 12 atoms each) in three compartments:
/// "cluster", "cluster/core" and "satellite". `atoms` is the approximate total atom count.
Scene makeSpheresScene(int atoms = 3000, uint32_t seed = 1);

} // namespace semshade
