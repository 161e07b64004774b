// Atomic structure files (PDB, mmCIF, and either gzipped) read with gemmi and mapped onto a Scene.
//
// Mapping (README "Structure files"):
//   structure   -> one top-level compartment (depth 0) named after the entry: gemmi's structure
//                  name (mmCIF: the data block name; PDB: gemmi takes the file name, 1ubq.pdb -> 1ubq),
//                  else the file name without its .gz/.pdb/.ent/.cif/.mmcif extensions.
//   entity      -> one compartment below the structure's (depth 1), named by the file's
//                  description (mmCIF _entity.pdbx_description, PDB COMPND MOLECULE; a name
//                  several of gemmi's entities share gets " (entity ID)" after the first), else
//                  "entity NAME" after gemmi's entity (mmCIF _entity.id: "entity 1"; PDB files:
//                  gemmi's setup_entities() names polymer entities after the first chain of their
//                  SEQRES, "entity water", ligands after their residue: "entity ADP"), created in
//                  chain order. A chain belongs to the entity of its first polymer residue, else
//                  of its first residue: ligands and waters that share an author chain with a
//                  polymer stay in that chain's template and compartment.
//   chain       -> one MoleculeTemplate named "ENTRY/CHAIN" holding the chain's shown atoms
//                  (all residues: polymer, ligands, waters if shown; all alternate locations;
//                  hydrogens if shown: StructureSelections.hpp), in chain-local coordinates about
//                  the chain's centroid; plus one Instance in its entity's compartment whose
//                  position is that centroid and whose rotation is the identity.
//   residue     -> MoleculeTemplate::residueOfAtom (residues in file order within the template):
//                  the scene's residue level. Scene::levelNames are structure, entity, chain,
//                  residue, atom; the framed view asks for the chains (Scene::framingLevel).
//   atom        -> one sphere: radius = gemmi::vdw_radius(element) (Bondi 1964 for the common
//                  elements, Mantina 2009 / cctbx for the rest; unknown elements 1.0 Å), colour =
//                  the chain's colour from a fixed 12-colour palette in file order, element
//                  symbol kept in MoleculeTemplate::elements.
//   model       -> the first model by default; model=N picks the N-th model in the file (1-based).
//   assembly=N  -> the biological assembly gemmi calls "N" (mmCIF _pdbx_struct_assembly_gen, PDB
//                  REMARK 350): for every generator, operator and selected chain, one Instance
//                  with the operator's rotation and translation applied to the chain's template.
//                  Templates are shared by every copy; a generator that selects only some of a
//                  chain's subchains (mmCIF label_asym_id) gets one template for that subset.
//                  assembly=0 (the default) is the deposited asymmetric unit.
//
// Errors are std::invalid_argument with one line starting "structure file PATH: ", naming the
// line where gemmi reports one: missing or unreadable file, parse errors, no such model or
// assembly, an empty model, non-finite coordinates (or beyond ±1e9 Å), non-rigid assembly operators.
#pragma once

#include "scene/Scene.hpp"
#include "scene/StructureSelections.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace semshade {
/// Structure files read: at most this many bytes on disk, and this many once inflated (.gz).
/// The largest PDB entries (ribosomes, ~10^6 atoms) are ~100 MB of mmCIF text.
constexpr uint64_t kMaxStructureFileBytes = 1ull << 30;
constexpr uint64_t kMaxStructureTextBytes = 2ull << 30;

class ProgressSink;

struct StructureImportOptions {
    int model = 1;                     ///< 1-based index of the model in the file
    int assembly = 0;                  ///< 0: asymmetric unit; N: gemmi's assembly named "N"
    ProgressSink* progress = nullptr;  ///< reports "reading structure PATH" (large mmCIF files take seconds)
    bool hideWaterAndHydrogens = true; ///< the default look (StructureSelections.hpp)
    std::vector<StructureSelection> selections; ///< applied after the default, in order
};

/// True for .pdb, .ent, .cif, .mmcif, each optionally followed by .gz (case-insensitive).
bool isStructureFilePath(const std::filesystem::path& path);

/// Reads a structure file into a finalized Scene (see the mapping above).
Scene importStructure(const std::string& path, const StructureImportOptions& options = {});

/// importStructure for text in memory (the fuzz targets and their replay test use it): `label`
/// stands for the path in messages and names the entry when the text has no name of its own.
Scene importStructureText(const std::string& text, const std::string& label, bool mmcif,
                          const StructureImportOptions& options = {});

/// One template from a structure file, for scene files' "structure" templates: the atoms of
/// `chains` (empty: every chain) of model `model`, about their centroid, coloured by chain as
/// above. Errors as for importStructure, plus an unknown chain (the message lists the chains).
MoleculeTemplate importStructureTemplate(const std::string& path, const std::string& name,
                                         const std::vector<std::string>& chains = {}, int model = 1);

} // namespace semshade
