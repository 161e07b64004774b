// Which atoms of a structure file are shown: waters and hydrogens hidden by default (as Mol*
// and ChimeraX do), then selection rules in gemmi's own syntax (gemmi/select.hpp, the
// MMDB-style "/model/chain/residues/atoms[elements]:altloc" CID: "/*/A", "//10-20",
// "(HOH)", "[C,N]") applied in order, the last rule that matches an atom deciding.
// Two named selections stand for what gemmi's syntax cannot say in one CID: "water" (every
// residue gemmi calls water) and "hydrogen" (H and D atoms).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gemmi {
struct Model;
}

namespace semshade {

struct StructureSelection {
    std::string text;            ///< gemmi CID, or "water" / "hydrogen"
    std::optional<bool> visible; ///< unset: the rule changes nothing that is shown
    std::string where;           ///< where the rule came from, for messages ("--hide", "/selections")
    bool operator==(const StructureSelection&) const = default;
};

/// Throws std::invalid_argument "SELECTION: ..." (one line) for text gemmi cannot parse.
void checkSelectionSyntax(const StructureSelection& selection);

/// Removes the hidden atoms from `model` (then empty residues and chains). Throws
/// std::invalid_argument (one line, naming the rule and where it came from) for a rule whose
/// selection is malformed or matches no atom of the model.
void applyStructureSelections(gemmi::Model& model, const std::vector<StructureSelection>& rules,
                              bool hideWaterAndHydrogens);

} // namespace semshade
