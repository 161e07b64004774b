// builtin:hiv's building state and part builders, shared by HivScene.cpp (envelope, matrix,
// lumen, plasma, the order of the parts) and HivCapsid.cpp (capsid and genome). Internal to the
// scene library: the public interface is HivScene.hpp.
//
// Every part draws from its own fork of one root stream, and the forks are taken in a fixed
// order (kHivParts in HivScene.cpp), so a part's draws never shift another's and the scene is the
// same for the same parameters.
#pragma once

#include "scene/HivScene.hpp"
#include "scene/Packer.hpp"

#include <deque>
#include <map>
#include <utility>
#include <vector>

namespace semshade {

class ProgressSink;

namespace hiv {

constexpr double kPi = 3.141592653589793;

/// A colour from components in 0–1, rounded to bytes.
PackedColor rgb(double r, double g, double b);

/// Everything the part builders share while builtin:hiv is built.
struct Build {
    Build(const HivParams& params, Scene& scene, ProgressSink* progress);

    const HivParams& params;
    Scene& scene;
    ProgressSink* progress;
    Packer packer;
    Rng root;
    HivLayout layout;
    uint32_t plasma = 0, virion = 0, envelope = 0, capsid = 0, genome = 0; ///< node indices
    /// The capsomers' extent along their axis (outside +z), set by the capsid for the genome.
    double capTop = 0.0, capBottom = 0.0;
    std::deque<HivCount> counts; ///< in order of first use; references stay valid as kinds are added

    /// Adds a template (bounds computed) and returns its index.
    uint32_t add(MoleculeTemplate t);
    /// The count of template `t` in node `node`, made on first use.
    HivCount& count(uint32_t t, uint32_t node);
    /// Packs `requests` as one step "packing PART" and adds the outcomes to the counts.
    void pack(const char* part, const std::vector<PackRequest>& requests, Rng& rng);

  private:
    std::map<std::pair<uint32_t, uint32_t>, size_t> countIndex_;
};

/// A procedural virion protein and how many copies of it a part asks for.
struct ProteinKind {
    const char* name;
    double massDa;
    int subunits;
    uint32_t seed;
    PackedColor color;
    /// Copies: `copies` × scale³, or with perNucleotides > 0, `copies` × nucleotides / perNucleotides.
    double copies;
    double perNucleotides = 0.0;
};

/// Makes each kind's template and its request for node `node` in `volume` (at least one copy).
std::vector<PackRequest> proteinRequests(Build& b, const std::vector<ProteinKind>& kinds, uint32_t node,
                                         const VolumePtr& volume, int nucleotides = 0);

/// Capsid: the CA lattice on a round cone (sets the capsid's layout, capTop and capBottom).
void buildCapsid(Build& b);
/// Genome inside the capsid: NC, RT and IN, then two RNA strands threading them.
void buildGenome(Build& b);

} // namespace hiv
} // namespace semshade
