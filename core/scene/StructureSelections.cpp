// Shown and hidden atoms of a structure file (StructureSelections.hpp).
#include "scene/StructureSelections.hpp"

#include "io/InputFile.hpp"
#include "io/OneLine.hpp"

#include <algorithm>
#include <gemmi/model.hpp>
// select.hpp formats numbers through gemmi's sprintf.hpp, which warns (an error here) when it
// finds Debian's unbundled stb_sprintf; the C library's snprintf serves as well.
#define USE_STD_SNPRINTF 1
#include <gemmi/select.hpp>
#include <stdexcept>

namespace semshade {
namespace {

enum class Named { None, Water, Hydrogen };

Named namedSelection(const std::string& text) {
    if (text == "water" || text == "waters") return Named::Water;
    if (text == "hydrogen" || text == "hydrogens") return Named::Hydrogen;
    return Named::None;
}

std::string describe(const StructureSelection& s) {
    return (s.where.empty() ? std::string() : s.where + " ") + "selection '" +
           io::quoteForMessage(s.text, 80) + "'";
}

/// A rule ready to match: a named one or gemmi's parsed CID.
struct Matcher {
    Named named = Named::None;
    gemmi::Selection cid;

    bool matches(const gemmi::Model& m, const gemmi::Chain& c, const gemmi::Residue& r,
                 const gemmi::Atom& a) const {
        switch (named) {
        case Named::Water:
            return r.is_water();
        case Named::Hydrogen:
            return a.is_hydrogen();
        case Named::None:
            break;
        }
        return cid.matches(m) && cid.matches(c) && cid.matches(r) && cid.matches(a);
    }
};

Matcher compile(const StructureSelection& s) {
    Matcher m;
    m.named = namedSelection(s.text);
    if (m.named != Named::None) return m;
    if (s.text.empty())
        throw std::invalid_argument(describe(s) + ": empty (gemmi syntax: /model/chain/residues/atoms)");
    try {
        m.cid = gemmi::Selection(s.text);
    } catch (const std::exception& e) {
        throw std::invalid_argument(io::oneLine(
            describe(s) + ": " + e.what() + " (gemmi syntax: /model/chain/residues/atoms, e.g. /*/A/10-20)"));
    }
    return m;
}

} // namespace

void checkSelectionSyntax(const StructureSelection& selection) {
    (void)compile(selection);
}

void applyStructureSelections(gemmi::Model& model, const std::vector<StructureSelection>& rules,
                              bool hideWaterAndHydrogens) {
    std::vector<Matcher> matchers;
    for (const StructureSelection& r : rules)
        matchers.push_back(compile(r));
    std::vector<size_t> matched(rules.size(), 0);
    for (gemmi::Chain& chain : model.chains) {
        for (gemmi::Residue& res : chain.residues) {
            const bool water = res.is_water();
            auto hidden = [&](const gemmi::Atom& a) {
                bool shown = !(hideWaterAndHydrogens && (water || a.is_hydrogen()));
                for (size_t i = 0; i < rules.size(); ++i)
                    if (matchers[i].matches(model, chain, res, a)) {
                        ++matched[i];
                        if (rules[i].visible) shown = *rules[i].visible;
                    }
                return !shown;
            };
            res.atoms.erase(std::remove_if(res.atoms.begin(), res.atoms.end(), hidden), res.atoms.end());
        }
        chain.residues.erase(std::remove_if(chain.residues.begin(), chain.residues.end(),
                                            [](const gemmi::Residue& r) { return r.atoms.empty(); }),
                             chain.residues.end());
    }
    for (size_t i = 0; i < rules.size(); ++i)
        if (matched[i] == 0)
            throw std::invalid_argument(describe(rules[i]) + " matches no atom of model " + model.name);
    model.chains.erase(std::remove_if(model.chains.begin(), model.chains.end(),
                                      [](const gemmi::Chain& c) { return c.residues.empty(); }),
                       model.chains.end());
}

} // namespace semshade
