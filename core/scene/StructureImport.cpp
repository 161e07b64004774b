// PDB and mmCIF files read with gemmi and mapped onto a Scene (StructureImport.hpp).
#include "scene/StructureImport.hpp"

#include "io/InputFile.hpp"
#include "io/OneLine.hpp"
#include "io/Progress.hpp"
#include "scene/StructureSelections.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <gemmi/elem.hpp>
#include <gemmi/mmread.hpp>
#include <gemmi/polyheur.hpp>
#include <map>
#include <stdexcept>
#include <string_view>

namespace semshade {
namespace {

std::string lower(std::string s) {
    for (char& c : s)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// Lower-case name without a trailing ".gz".
std::string baseName(const std::filesystem::path& path) {
    std::string name = lower(path.filename().string());
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0) name.resize(name.size() - 3);
    return name;
}

bool endsWith(const std::string& s, const char* suffix) {
    const std::string x(suffix);
    return s.size() > x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0;
}

enum class Format { None, Pdb, Mmcif };

Format formatOf(const std::filesystem::path& path) {
    const std::string name = baseName(path);
    if (endsWith(name, ".pdb") || endsWith(name, ".ent")) return Format::Pdb;
    if (endsWith(name, ".cif") || endsWith(name, ".mmcif")) return Format::Mmcif;
    return Format::None;
}

/// File name without .gz and the structure extension, in its original case.
std::string stem(const std::filesystem::path& path) {
    std::string name = path.filename().string();
    for (const char* ext : {".gz", ".pdb", ".ent", ".mmcif", ".cif"}) {
        const std::string low = lower(name);
        if (endsWith(low, ext)) name.resize(name.size() - std::string(ext).size());
    }
    return name.empty() ? path.filename().string() : name;
}

/// Fixed palette for chains, in file order (colour-blind-friendly Tableau-like colours).
constexpr PackedColor kChainPalette[] = {
    packColor(78, 121, 167), packColor(242, 142, 43),  packColor(225, 87, 89),   packColor(118, 183, 178),
    packColor(89, 161, 79),  packColor(237, 201, 72),  packColor(176, 122, 161), packColor(255, 157, 167),
    packColor(156, 117, 95), packColor(186, 176, 172), packColor(148, 103, 189), packColor(23, 190, 207),
};
constexpr size_t kPaletteSize = sizeof(kChainPalette) / sizeof(kChainPalette[0]);

/// One line: gemmi's messages may hold newlines.
std::string oneLine(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
        s.pop_back();
    return io::oneLine(s);
}

/// Coordinates a scene can hold: finite, and within float range once about the chain's centroid
/// (the scene-file limit, SceneFile.hpp). PDB's 8 columns fit "99999e99".
constexpr double kMaxCoordinate = 1e9;
bool finite(const gemmi::Vec3& p) {
    return std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate &&
           std::abs(p.z) <= kMaxCoordinate;
}

/// The molecule names a file gives its entities: mmCIF _entity.pdbx_description by entity id,
/// PDB COMPND MOLECULE by chain (gemmi keeps neither).
struct EntityDescriptions {
    std::map<std::string, std::string> byEntity, byChain;
};

/// COMPND records: "MOL_ID: 1; MOLECULE: NAME; CHAIN: A, B; ..." over continuation lines.
EntityDescriptions pdbCompoundNames(const std::string& text) {
    std::string compnd;
    for (size_t start = 0; start < text.size();) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        if (text.compare(start, 6, "COMPND") == 0 && end > start + 10)
            compnd += text.substr(start + 10, end - start - 10);
        if (text.compare(start, 6, "ATOM  ") == 0) break; // the header is over
        start = end + 1;
    }
    EntityDescriptions out;
    std::string molecule;
    const auto trim = [](std::string v) {
        while (!v.empty() && (v.back() == ' ' || v.back() == '\r'))
            v.pop_back();
        while (!v.empty() && v.front() == ' ')
            v.erase(v.begin());
        return v;
    };
    for (size_t start = 0; start < compnd.size();) {
        size_t end = compnd.find(';', start);
        if (end == std::string::npos) end = compnd.size();
        const std::string token = compnd.substr(start, end - start);
        start = end + 1;
        const size_t colon = token.find(':');
        if (colon == std::string::npos) continue;
        const std::string key = trim(token.substr(0, colon)), value = trim(token.substr(colon + 1));
        if (key == "MOL_ID") molecule.clear();
        if (key == "MOLECULE") molecule = value;
        if (key != "CHAIN" || molecule.empty()) continue;
        for (size_t c = 0; c <= value.size();) {
            size_t comma = value.find(',', c);
            if (comma == std::string::npos) comma = value.size();
            const std::string chain = trim(value.substr(c, comma - c));
            if (!chain.empty()) out.byChain.emplace(chain, molecule);
            c = comma + 1;
        }
    }
    return out;
}

/// Compartment name of an entity: its description from the file (mmCIF pdbx_description, PDB
/// COMPND MOLECULE), else "entity NAME" (gemmi's entity id; for PDB files the chain of its
/// first SEQRES, "water", or a ligand's residue name); '/' replaced as paths use it.
std::string entityNodeName(const gemmi::Entity* entity, const std::string& chain,
                           const EntityDescriptions& d) {
    if (!entity) return "no entity";
    std::string name = entity->name, description;
    if (!name.empty() && name.back() == '!') name.pop_back(); // gemmi's mark of a ligand entity
    if (const auto it = d.byEntity.find(name); it != d.byEntity.end()) description = it->second;
    if (const auto it = d.byChain.find(chain);
        description.empty() && entity->entity_type == gemmi::EntityType::Polymer && it != d.byChain.end())
        description = it->second;
    if (description == "?" || description == ".") description.clear();
    std::string out = description.empty() ? (name.empty() ? std::string() : "entity " + name) : description;
    for (char& c : out)
        if (c == '/') c = '_';
    return out.empty() ? "no entity" : io::oneLine(out);
}

/// The entity a chain (or the subset of its subchains) belongs to: that of its first polymer
/// residue, else that of its first residue. Ligands and waters sharing an author chain with a
/// polymer go with the polymer, since the chain is one template.
const gemmi::Entity* chainEntity(const gemmi::Structure& st, const gemmi::Chain& chain,
                                 const std::vector<std::string>* subchains) {
    const gemmi::Residue* first = nullptr;
    for (const gemmi::Residue& r : chain.residues) {
        if (subchains && std::find(subchains->begin(), subchains->end(), r.subchain) == subchains->end())
            continue;
        if (r.entity_type == gemmi::EntityType::Polymer) {
            first = &r;
            break;
        }
        if (!first) first = &r;
    }
    if (!first || first->subchain.empty()) return nullptr;
    return gemmi::find_entity_of_subchain(first->subchain, st.entities);
}

struct Builder {
    const std::string& path;
    Scene& scene;
    const gemmi::Structure& st;
    const gemmi::Model& model;
    std::string entry;
    uint32_t node = 0;                             ///< the structure's compartment
    std::map<std::string, uint32_t> templateByKey; ///< "chainIndex|subchain,subchain" -> template
    std::map<std::string, uint32_t> nodeByEntity;  ///< gemmi entity name -> node under `node`
    const EntityDescriptions& descriptions;

    [[noreturn]] void fail(const std::string& what) const {
        throw std::invalid_argument(io::oneLine("structure file " + path + ": " + what));
    }

    /// Template for the chain's residues (all, or those whose subchain is listed); returns the
    /// index and the template's origin (the atoms' centroid, in file coordinates).
    std::pair<uint32_t, glm::dvec3> chainTemplate(size_t chainIndex,
                                                  const std::vector<std::string>* subchains) {
        const gemmi::Chain& chain = model.chains[chainIndex];
        std::string key = std::to_string(chainIndex) + "|";
        if (subchains) {
            std::vector<std::string> used;
            for (const gemmi::Residue& r : chain.residues)
                if (std::find(subchains->begin(), subchains->end(), r.subchain) != subchains->end() &&
                    std::find(used.begin(), used.end(), r.subchain) == used.end())
                    used.push_back(r.subchain);
            for (const std::string& s : used)
                key += s + ",";
        } else {
            key += "*";
        }
        if (const auto it = templateByKey.find(key); it != templateByKey.end())
            return {it->second, origins.at(it->second)};

        MoleculeTemplate t;
        t.name = entry + "/" + chain.name;
        if (subchains && key.back() == ',')
            t.name += "[" + key.substr(key.find('|') + 1, key.size() - key.find('|') - 2) + "]";
        const PackedColor colour = kChainPalette[chainIndex % kPaletteSize];
        glm::dvec3 sum(0.0);
        std::vector<glm::dvec3> positions;
        uint32_t residue = 0; // the residue level's index, in file order within the template
        for (const gemmi::Residue& r : chain.residues) {
            if (subchains && std::find(subchains->begin(), subchains->end(), r.subchain) == subchains->end())
                continue;
            if (r.atoms.empty()) continue;
            for (const gemmi::Atom& a : r.atoms) {
                if (!finite(a.pos))
                    fail("non-finite coordinates (or beyond ±1e9 Å) for atom " + a.name + " of residue " +
                         r.name + " " + r.seqid.str() + " in chain " + chain.name);
                const glm::dvec3 p(a.pos.x, a.pos.y, a.pos.z);
                positions.push_back(p);
                sum += p;
                gemmi::El el = a.element.elem;
                if (el == gemmi::El::D) el = gemmi::El::H; // deuterium: hydrogen's radius
                t.atoms.push_back(glm::vec4(0.0f, 0.0f, 0.0f, gemmi::vdw_radius(el)));
                t.colors.push_back(colour);
                t.elements.push_back(a.element.name());
                t.residueNames.push_back(r.name);
                t.residueOfAtom.push_back(residue);
            }
            ++residue;
        }
        const glm::dvec3 origin = positions.empty() ? glm::dvec3(0.0) : sum / double(positions.size());
        for (size_t i = 0; i < positions.size(); ++i) {
            const glm::dvec3 local = positions[i] - origin;
            t.atoms[i] = glm::vec4(glm::vec3(local), t.atoms[i].w);
        }
        const uint32_t index = uint32_t(scene.templates.size());
        scene.templates.push_back(std::move(t));
        templateByKey.emplace(key, index);
        origins.emplace(index, origin);
        return {index, origin};
    }

    /// The entity compartment (a child of the structure's) that holds the chain's instances;
    /// created on first use, so compartments appear in chain order, coloured from the palette.
    uint32_t entityNode(size_t chainIndex, const std::vector<std::string>* subchains) {
        const gemmi::Chain& chain = model.chains[chainIndex];
        const gemmi::Entity* entity = chainEntity(st, chain, subchains);
        const std::string key = entity ? entity->name : std::string();
        if (const auto it = nodeByEntity.find(key); it != nodeByEntity.end()) return it->second;
        std::string name = entityNodeName(entity, chain.name, descriptions);
        // A PDB file's COMPND may give several of gemmi's entities (different SEQRES) one name.
        for (const auto& [other, n] : nodeByEntity)
            if (scene.nodes[n].name == name) {
                std::string id = key;
                if (!id.empty() && id.back() == '!') id.pop_back();
                name += " (entity " + id + ")";
                break;
            }
        const PackedColor colour = kChainPalette[(nodeByEntity.size() + 1) % kPaletteSize];
        const uint32_t n = uint32_t(scene.addNode(name, int(node), colour));
        nodeByEntity.emplace(key, n);
        return n;
    }

    void addInstance(uint32_t templateIndex, uint32_t entityNode, glm::dvec3 position, glm::dquat rotation) {
        if (scene.templates[templateIndex].atoms.empty()) return; // a generator subset with no atoms
        Instance inst;
        inst.templateIndex = templateIndex;
        inst.node = entityNode;
        inst.position = position;
        inst.rotation = rotation;
        scene.instances.push_back(inst);
    }

    std::map<uint32_t, glm::dvec3> origins;
};

bool anySubchainMatches(const gemmi::Chain& chain, const std::vector<std::string>& subchains) {
    for (const gemmi::Residue& r : chain.residues)
        if (std::find(subchains.begin(), subchains.end(), r.subchain) != subchains.end()) return true;
    return false;
}

} // namespace

bool isStructureFilePath(const std::filesystem::path& path) {
    return formatOf(path) != Format::None;
}

namespace {

[[noreturn]] void failFile(const std::string& path, const std::string& what) {
    throw std::invalid_argument(io::oneLine("structure file " + path + ": " + what));
}

/// gemmi reads PDB coordinates with a fast atof that stops at the first stray character, so
/// "abc.def" would be 0 and "1.5x" 1.5: every ATOM/HETATM record's x, y, z (columns 31-38,
/// 39-46, 47-54) must be one whole number.
void checkPdbCoordinates(const std::string& path, const std::string& text) {
    size_t lineNo = 0;
    for (size_t start = 0; start < text.size();) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        ++lineNo;
        const std::string_view line(text.data() + start, end - start);
        start = end + 1;
        if (line.rfind("ATOM  ", 0) != 0 && line.rfind("HETATM", 0) != 0) continue;
        for (int axis = 0; axis < 3; ++axis) {
            const size_t from = 30 + size_t(axis) * 8;
            std::string_view field = from < line.size() ? line.substr(from, 8) : std::string_view();
            while (!field.empty() && (field.front() == ' '))
                field.remove_prefix(1);
            while (!field.empty() && (field.back() == ' ' || field.back() == '\r'))
                field.remove_suffix(1);
            double value = 0.0;
            const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
            if (field.empty() || ec != std::errc() || ptr != field.data() + field.size())
                failFile(path, "line " + std::to_string(lineNo) + ", columns " + std::to_string(from + 1) +
                                   "-" + std::to_string(from + 8) + ": " + "xyz"[axis] + " coordinate '" +
                                   io::quoteForMessage(std::string(field)) + "' is not a number");
        }
    }
}

/// gemmi's make_structure indexes the first block unchecked: an empty file (or one of only
/// comments) has none.
gemmi::Structure structureFromCif(const std::string& path, const std::string& text,
                                  EntityDescriptions& names) {
    gemmi::cif::Document doc = gemmi::cif::read_memory(text.data(), text.size(), path.c_str());
    if (doc.blocks.empty()) throw std::runtime_error("no atoms (no data block)"); // failParse names the file
    for (const auto& row : doc.blocks[0].find("_entity.", {"id", "pdbx_description"}))
        if (row.has2(0) && row.has2(1)) names.byEntity.emplace(row.str(0), row.str(1));
    return gemmi::make_structure(std::move(doc));
}

void checkOptions(const std::string& path, const StructureImportOptions& options) {
    if (options.model < 1)
        failFile(path, "model=" + std::to_string(options.model) + " is not a model number (from 1)");
    if (options.assembly < 0) failFile(path, "assembly=" + std::to_string(options.assembly) + " is negative");
}

/// gemmi's exception text as one semshade line: its own copy of the path dropped, CIF
/// "LINE:COLUMN:" positions spelled out.
[[noreturn]] void failParse(const std::string& path, const std::exception& e) {
    std::string msg = oneLine(e.what());
    if (msg.rfind(path + ":", 0) == 0) msg = msg.substr(path.size() + 1);
    while (!msg.empty() && msg.front() == ' ')
        msg.erase(msg.begin());
    size_t line = 0, column = 0;
    int used = 0;
    if (std::sscanf(msg.c_str(), "%zu:%zu:%n", &line, &column, &used) >= 2 && used > 0)
        msg = "line " + std::to_string(line) + ", column " + std::to_string(column) + ":" +
              msg.substr(size_t(used));
    // gemmi quotes the offending text whole (fuzz_mmcif: a 300-byte "Not a single character"): cut it.
    failFile(path, msg.empty() ? std::string("unreadable") : io::quoteForMessage(msg, 200));
}

Scene buildScene(const std::string& path, gemmi::Structure& st, const StructureImportOptions& options,
                 const EntityDescriptions& descriptions) {
    const auto failWith = [&](const std::string& what) -> void { failFile(path, what); };
    // Entities for files without them (PDB without SEQRES, mmCIF without _entity): gemmi's
    // own heuristics, the ones its writers use.
    gemmi::setup_entities(st);
    if (st.models.empty()) failWith("no atoms (no model found)");
    if (size_t(options.model) > st.models.size())
        failWith("model=" + std::to_string(options.model) + " is out of range: the file has " +
                 std::to_string(st.models.size()) + " model(s), valid 1-" + std::to_string(st.models.size()));
    gemmi::Model& model = st.models[size_t(options.model - 1)];
    try {
        applyStructureSelections(model, options.selections, options.hideWaterAndHydrogens);
    } catch (const std::invalid_argument& e) {
        failWith(e.what());
    }
    size_t atomCount = 0;
    for (const gemmi::Chain& c : model.chains)
        for (const gemmi::Residue& r : c.residues)
            atomCount += r.atoms.size();
    if (atomCount == 0)
        failWith("model " + std::to_string(options.model) + " is empty (no atoms" +
                 (options.selections.empty() && !options.hideWaterAndHydrogens ? "" : " shown") + ")");

    Scene scene;
    scene.name = path;
    // structure -> entity -> chain (molecules) -> residue -> atom; the framed view shows chains.
    scene.levelNames = {"structure", "entity", "chain", "residue", "atom"};
    scene.framingLevel = 2;
    scene.frameProjectedBounds = true;
    Builder b{path, scene, st, model, st.name.empty() ? stem(path) : st.name, 0, {}, {}, descriptions, {}};
    b.node = uint32_t(scene.addNode(b.entry, -1, kChainPalette[0]));

    if (options.assembly == 0) {
        for (size_t c = 0; c < model.chains.size(); ++c) {
            const auto [t, origin] = b.chainTemplate(c, nullptr);
            b.addInstance(t, b.entityNode(c, nullptr), origin, glm::dquat(1, 0, 0, 0));
        }
    } else {
        const std::string id = std::to_string(options.assembly);
        const gemmi::Assembly* assembly = st.find_assembly(id);
        if (!assembly) {
            std::string ids;
            for (const gemmi::Assembly& a : st.assemblies)
                ids += (ids.empty() ? "" : ", ") + a.name;
            failWith("no assembly " + id + " (assemblies: " + (ids.empty() ? "none" : ids) + ")");
        }
        for (const gemmi::Assembly::Gen& gen : assembly->generators)
            for (const gemmi::Assembly::Operator& op : gen.operators) {
                const gemmi::Mat33& m = op.transform.mat;
                glm::dmat3 rot; // glm is column-major: rot[col][row]
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c)
                        rot[c][r] = m.a[r][c];
                const double det = glm::determinant(rot);
                const glm::dmat3 rtr = glm::transpose(rot) * rot;
                double offIdentity = 0.0;
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c)
                        offIdentity = std::max(offIdentity, std::abs(rtr[c][r] - (r == c)));
                if (!(std::abs(det - 1.0) < 1e-3 && offIdentity < 1e-3))
                    failWith("assembly " + id + " operator '" + op.name +
                             "' is not a rotation plus translation (instances are rigid copies)");
                const glm::dquat q = glm::normalize(glm::quat_cast(rot));
                const glm::dvec3 shift(op.transform.vec.x, op.transform.vec.y, op.transform.vec.z);
                if (!finite(op.transform.vec))
                    failWith("assembly " + id + " operator '" + op.name +
                             "' translates by a non-finite vector (or beyond ±1e9 Å)");
                const bool all = !gen.chains.empty() && gen.chains[0] == "(all)";
                for (size_t c = 0; c < model.chains.size(); ++c) {
                    const gemmi::Chain& chain = model.chains[c];
                    const bool whole = all || std::find(gen.chains.begin(), gen.chains.end(), chain.name) !=
                                                  gen.chains.end();
                    if (!whole && (gen.subchains.empty() || !anySubchainMatches(chain, gen.subchains)))
                        continue;
                    const std::vector<std::string>* subset = whole ? nullptr : &gen.subchains;
                    const auto [t, origin] = b.chainTemplate(c, subset);
                    b.addInstance(t, b.entityNode(c, subset), rot * origin + shift, q);
                }
            }
        if (scene.instances.empty())
            failWith("assembly " + id + " selects no atoms of model " + std::to_string(options.model));
    }
    // Templates created for empty subsets are harmless but useless: none are referenced then.
    scene.finalize();
    scene.validate();
    return scene;
}

} // namespace

Scene importStructure(const std::string& path, const StructureImportOptions& options) {
    const Format format = formatOf(path);
    if (format == Format::None)
        failFile(path, "unknown extension (structure files: .pdb, .ent, .cif, .mmcif, optionally .gz)");
    checkOptions(path, options);
    ProgressStep step = startStep(options.progress, "reading structure " + path);
    // Read (and inflate) here rather than in gemmi: a FIFO or /dev/zero is refused, sizes are
    // capped, a corrupt .gz says so instead of parsing its readable prefix, and the PDB text
    // gets the column checks gemmi does not make.
    std::string text;
    try {
        text = io::readMaybeGzippedInputFile(path, "structure file", kMaxStructureFileBytes,
                                             kMaxStructureTextBytes);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(oneLine(e.what()));
    }
    if (format == Format::Pdb) checkPdbCoordinates(path, text);
    gemmi::Structure st;
    EntityDescriptions names;
    try {
        if (format == Format::Pdb) names = pdbCompoundNames(text);
        st = format == Format::Pdb ? gemmi::read_pdb_from_memory(text.data(), text.size(), path)
                                   : structureFromCif(path, text, names);
    } catch (const std::exception& e) {
        failParse(path, e);
    }
    try {
        Scene scene = buildScene(path, st, options, names);
        step.done(formatCount(scene.atomCount()) + " atoms");
        return scene;
    } catch (const std::runtime_error& e) { // gemmi's own failures while mapping
        failParse(path, e);
    }
}

Scene importStructureText(const std::string& text, const std::string& label, bool mmcif,
                          const StructureImportOptions& options) {
    checkOptions(label, options);
    if (!mmcif) checkPdbCoordinates(label, text);
    gemmi::Structure st;
    EntityDescriptions names;
    try {
        if (!mmcif) names = pdbCompoundNames(text);
        st = mmcif ? structureFromCif(label, text, names)
                   : gemmi::read_pdb_from_memory(text.data(), text.size(), label);
    } catch (const std::exception& e) {
        failParse(label, e);
    }
    try {
        return buildScene(label, st, options, names);
    } catch (const std::runtime_error& e) {
        failParse(label, e);
    }
}

MoleculeTemplate importStructureTemplate(const std::string& path, const std::string& name,
                                         const std::vector<std::string>& chains, int model) {
    StructureImportOptions o;
    o.model = model;
    o.hideWaterAndHydrogens = false; // a template holds exactly the atoms gemmi reports
    const Scene s = importStructure(path, o);
    const std::string prefix = s.nodes.at(0).name + "/";
    MoleculeTemplate out;
    out.name = name;
    std::vector<glm::dvec3> world;
    std::string available;
    std::vector<std::string> found;
    for (const Instance& inst : s.instances) {
        const MoleculeTemplate& t = s.templates[inst.templateIndex];
        const std::string chainName = t.name.substr(prefix.size());
        available += (available.empty() ? "" : ", ") + chainName;
        if (!chains.empty() && std::find(chains.begin(), chains.end(), chainName) == chains.end()) continue;
        found.push_back(chainName);
        for (size_t i = 0; i < t.atoms.size(); ++i) {
            world.push_back(inst.position + glm::dvec3(glm::vec3(t.atoms[i])));
            out.atoms.push_back(t.atoms[i]);
            out.colors.push_back(t.colors[i]);
            out.elements.push_back(t.elements[i]);
            out.residueNames.push_back(t.residueNames[i]);
        }
    }
    for (const std::string& c : chains)
        if (std::find(found.begin(), found.end(), c) == found.end())
            throw std::invalid_argument("structure file " + path + ": no chain '" + c + "' in model " +
                                        std::to_string(model) + " (chains: " + available + ")");
    glm::dvec3 centre(0.0);
    for (const glm::dvec3& p : world)
        centre += p;
    centre /= double(world.size());
    for (size_t i = 0; i < world.size(); ++i)
        out.atoms[i] = glm::vec4(glm::vec3(world[i] - centre), out.atoms[i].w);
    out.computeBounds();
    return out;
}

} // namespace semshade
