// Level of detail for molecule templates (cellVIEW's scheme): per template, coarser sphere
// sets made by k-means clustering of its atoms, each cluster one sphere. The G-buffer picks a
// level per instance from how large the level's spheres project (GBufferPass). Stored per
// template, so memory grows with the templates, never with the instances.
#pragma once

#include "scene/Scene.hpp"

#include <cstdint>
#include <vector>

namespace semshade {

class ProgressSink;

/// One coarse sphere set of a template.
struct LodLevel {
    std::vector<glm::vec4> spheres;  ///< template-local centre (Å) in xyz, radius (Å) in w
    std::vector<PackedColor> colors; ///< mean colour of the members (averaged in linear light)
    std::vector<uint32_t> atom;      ///< representative member (the atom nearest the centre)
    std::vector<uint32_t> clusterOf; ///< per template atom: the sphere standing in for it
    float typicalRadius = 0.0f;      ///< mean sphere radius: what the level choice projects
};

/// Coarse levels of one template, finest first (levels[0] has ~1/factor of the atoms).
struct TemplateLod {
    std::vector<LodLevel> levels;
};

struct LodBuildOptions {
    int levels = 3;      ///< coarse levels at most: ~1/4, 1/16, 1/64 of the atoms
    int factor = 4;      ///< atoms per cluster grow by this factor per level
    int iterations = 10; ///< Lloyd iterations at most (stops once under 0.2% of the atoms move)
    /// Multiplies every cluster radius. 1 is the fitted radius; anything else is for tests
    /// showing that a wrong radius pops visibly.
    float radiusScale = 1.0f;
};

/// Deterministic: no random numbers, the same template always gives the same levels. Levels
/// stop once a level would not have fewer spheres than the one before; templates of one atom
/// get none.
TemplateLod buildTemplateLod(const MoleculeTemplate& t, const LodBuildOptions& o = {});
/// Every template's levels, in parallel; reports "building LOD" (atoms clustered) to `progress`.
std::vector<TemplateLod> buildSceneLod(const Scene& scene, const LodBuildOptions& o = {},
                                       ProgressSink* progress = nullptr);

/// Radius of the cluster sphere at `centre` standing in for the member atoms: the sphere of
/// the members' summed volume, cbrt(Σ r³), at most their bounding sphere (coincident atoms).
/// Keeping the volume keeps a molecule's silhouette and depth where its atoms put them: the
/// root-mean-square far extent swelled 4-atom clusters by a third and popped visibly at the
/// first switch (lod_test's SwitchingLevelsDoesNotPop measures it).
float clusterRadius(const glm::vec3& centre, const std::vector<glm::vec4>& atoms, const uint32_t* members,
                    size_t count);

} // namespace semshade
