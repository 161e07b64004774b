// Palette values (Palettes.hpp). Codes are sRGB, as colour pickers and papers give them.
#include "scene/Palettes.hpp"

#include "scene/ColorSpace.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>

namespace semshade::palette {
namespace {

using color::fromHex;

constexpr std::array<PackedColor, 12> kPastels = {
    fromHex(0xe8b27a), // apricot
    fromHex(0x8fb6dd), // sky
    fromHex(0xaacd84), // sage
    fromHex(0xe58f84), // salmon
    fromHex(0xbea6d9), // lavender
    fromHex(0xe9cf74), // butter
    fromHex(0x84c7ba), // seafoam
    fromHex(0xdb9dbd), // rose
    fromHex(0xc4ad88), // sand
    fromHex(0x9aaee6), // periwinkle
    fromHex(0xd6b97c), // straw
    fromHex(0xa0d09b), // mint
};

constexpr std::array<PackedColor, 8> kOkabeIto = {
    fromHex(0xe69f00), // orange
    fromHex(0x56b4e9), // sky blue
    fromHex(0x009e73), // bluish green
    fromHex(0xf0e442), // yellow
    fromHex(0x0072b2), // blue
    fromHex(0xd55e00), // vermillion
    fromHex(0xcc79a7), // reddish purple
    fromHex(0x999999), // grey (Okabe-Ito's black)
};

struct ElementColor {
    const char* symbol;
    uint32_t rgb;
};
// Jmol's CPK colours for the elements of biomolecules, their ligands and common ions.
constexpr ElementColor kElements[] = {
    {"H", 0xffffff},  {"D", 0xffffc0},  {"HE", 0xd9ffff}, {"LI", 0xcc80ff}, {"BE", 0xc2ff00},
    {"B", 0xffb5b5},  {"C", 0x909090},  {"N", 0x3050f8},  {"O", 0xff0d0d},  {"F", 0x90e050},
    {"NE", 0xb3e3f5}, {"NA", 0xab5cf2}, {"MG", 0x8aff00}, {"AL", 0xbfa6a6}, {"SI", 0xf0c8a0},
    {"P", 0xff8000},  {"S", 0xffff30},  {"CL", 0x1ff01f}, {"AR", 0x80d1e3}, {"K", 0x8f40d4},
    {"CA", 0x3dff00}, {"MN", 0x9c7ac7}, {"FE", 0xe06633}, {"CO", 0xf090a0}, {"NI", 0x50d050},
    {"CU", 0xc88033}, {"ZN", 0x7d80b0}, {"SE", 0xffa100}, {"BR", 0xa62929}, {"I", 0x940094},
};

std::string upper(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        c = char(std::toupper(static_cast<unsigned char>(c)));
    return out;
}

bool isOneOf(const std::string& name, std::initializer_list<const char*> names) {
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return name == n; });
}

} // namespace

std::span<const PackedColor> pastels() {
    return kPastels;
}

std::span<const PackedColor> categorical() {
    return kOkabeIto;
}

PackedColor elementColor(std::string_view symbol) {
    const std::string s = upper(symbol);
    for (const ElementColor& e : kElements)
        if (s == e.symbol) return fromHex(e.rgb);
    return kUnknownElement;
}

ResidueClass residueClass(std::string_view residue) {
    const std::string n = upper(residue);
    if (n.empty()) return ResidueClass::Unknown;
    if (isOneOf(n, {"ALA", "VAL", "LEU", "ILE", "MET", "PHE", "TRP", "PRO", "GLY", "MSE"}))
        return ResidueClass::Hydrophobic;
    if (isOneOf(n, {"SER", "THR", "ASN", "GLN", "CYS", "TYR"})) return ResidueClass::Polar;
    if (isOneOf(n, {"ASP", "GLU"})) return ResidueClass::Acidic;
    if (isOneOf(n, {"LYS", "ARG", "HIS"})) return ResidueClass::Basic;
    if (isOneOf(n, {"A", "G", "DA", "DG", "I", "DI"})) return ResidueClass::Purine;
    if (isOneOf(n, {"C", "U", "T", "DC", "DT", "DU"})) return ResidueClass::Pyrimidine;
    if (isOneOf(n, {"HOH", "WAT", "DOD", "H2O"})) return ResidueClass::Water;
    return ResidueClass::Other;
}

PackedColor residueClassColor(ResidueClass c) {
    // Warm for the protein core, cool for the charged pair, Okabe-Ito hues for the rest.
    switch (c) {
    case ResidueClass::Hydrophobic:
        return fromHex(0xe8cf9a); // sand
    case ResidueClass::Polar:
        return fromHex(0x8fd1b4); // green
    case ResidueClass::Acidic:
        return fromHex(0xd55e00); // vermillion
    case ResidueClass::Basic:
        return fromHex(0x0072b2); // blue
    case ResidueClass::Purine:
        return fromHex(0xcc79a7); // reddish purple
    case ResidueClass::Pyrimidine:
        return fromHex(0xf0e442); // yellow
    case ResidueClass::Water:
        return fromHex(0x56b4e9); // sky blue
    case ResidueClass::Other:
        return fromHex(0x999999); // ligands, ions
    case ResidueClass::Unknown:
        break;
    }
    return fromHex(0xc8c8c8);
}

} // namespace semshade::palette
