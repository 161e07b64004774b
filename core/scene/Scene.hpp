// The multiscale scene: a hierarchy of named compartments holding molecule instances, which
// reference shared molecule templates of atoms. Memory scales with templates + instances:
// atoms are stored once per template, never per instance.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

namespace semshade {

/// Packed colour: 0xAABBGGRR with sRGB-encoded R, G, B (as in 8-bit images).
using PackedColor = uint32_t;
constexpr PackedColor packColor(uint8_t r, uint8_t g, uint8_t b, uint8_t a = 255) {
    return uint32_t(r) | uint32_t(g) << 8 | uint32_t(b) << 16 | uint32_t(a) << 24;
}

struct MoleculeTemplate {
    std::string name;
    std::vector<glm::vec4> atoms;          ///< local position (Å) in xyz, radius (Å) in w
    std::vector<PackedColor> colors;       ///< one per atom
    std::vector<std::string> elements;     ///< one per atom, may be empty
    std::vector<std::string> residueNames; ///< one per atom (e.g. "ALA", "HOH"), may be empty
    /// One per atom: the index of its residue within this template (structure files, residues
    /// in file order), or empty where the template has no residues. Templates that have it
    /// give the scene a residue level between molecules and atoms (RegionLevels).
    std::vector<uint32_t> residueOfAtom;

    // Bounding sphere in template-local coordinates, kept by computeBounds().
    glm::vec3 boundsCentre{0.0f};
    float boundsRadius = 0.0f;
    void computeBounds();
};

struct HierarchyNode {
    std::string name;
    int parent = -1; ///< -1 for top-level compartments (depth 0)
    int depth = 0;
    std::vector<int> children;
    PackedColor color = packColor(200, 200, 200);
};

struct Instance {
    uint32_t templateIndex = 0;
    uint32_t node = 0;        ///< hierarchy node (compartment) holding this molecule
    glm::dvec3 position{0.0}; ///< Å, double so scenes far from the origin stay exact
    glm::dquat rotation{1, 0, 0, 0};
    PackedColor color = 0; ///< alpha 0: use the template's per-atom colours
};

struct Bounds {
    glm::dvec3 min{0.0}, max{0.0};
    double sphereRadius = 0.0; ///< bounding sphere about centre(), tighter than the box diagonal
    glm::dvec3 centre() const { return 0.5 * (min + max); }
    double radius() const { return sphereRadius; }
};

class Scene {
  public:
    std::string name;
    std::vector<HierarchyNode> nodes;
    std::vector<MoleculeTemplate> templates;
    std::vector<Instance> instances;
    /// What loading it left to tell the user without failing (a recipe packed with ?partial=1
    /// that placed fewer molecules than it asked for): one line each, for the front-ends to show.
    std::vector<std::string> warnings;
    /// Names of the semantic levels coarse to fine (compartment depths, molecules, [residues,]
    /// atoms) where the source has its own ("structure", "entity", "chain", "residue", "atom");
    /// empty: the generic names.
    std::vector<std::string> levelNames;
    /// The level a framed view should show where the derived thresholds choose (RegionLevels):
    /// -1 the coarsest; a structure file asks for its molecules (chains).
    int framingLevel = -1;
    /// Default framing fits the projected bounding box of the molecules rather than the bounding
    /// sphere (structure files and recipes; the built-in scenes keep the sphere).
    bool frameProjectedBounds = false;

    int addNode(const std::string& nodeName, int parent = -1, PackedColor color = packColor(200, 200, 200));
    /// "virion/capsid" style path of a node.
    std::string path(int node) const;
    /// The compartment that stands for `node` at semantic level `depth`: `node` itself when it
    /// lies at most that deep, else its ancestor at `depth` (-1 for a negative depth).
    int ancestorAtDepth(int node, int depth) const;
    /// Node with this path, or -1.
    int findNode(const std::string& path) const;
    int maxDepth() const;
    /// Whether any template has residue indices (MoleculeTemplate::residueOfAtom).
    bool hasResidues() const;

    /// Recomputes template bounds and the scene's bounds (atoms' spheres included).
    void finalize();
    const Bounds& bounds() const { return bounds_; }
    glm::dvec3 centre() const { return bounds_.centre(); }

    uint64_t atomCount() const;
    size_t hostBytes() const;
    /// Throws std::invalid_argument naming the first inconsistency (bad template index, ...).
    void validate() const;

  private:
    Bounds bounds_;
};

} // namespace semshade
