// The colour schemes' palettes (values written for semshade after the field's conventions):
// Goodsell/Illustrate-like watercolour pastels, the Okabe-Ito colour-blind-safe categorical
// set, Jmol's CPK element colours and a residue-class scheme for amino acids and nucleotides.
#pragma once

#include "scene/Scene.hpp"

#include <span>
#include <string_view>

namespace semshade::palette {

/// Soft, low-chroma colours in the manner of Goodsell's watercolours: compartments. A step
/// darker than paper-white pastels, which key, fill and back light together wash out to white.
std::span<const PackedColor> pastels();
/// Okabe & Ito (2008), "Color Universal Design": distinguishable with every common colour
/// vision deficiency. Their black is replaced by a mid grey (an albedo of 0 shows no shading).
std::span<const PackedColor> categorical();

/// Jmol's CPK colour of an element symbol (case-insensitive: "C", "FE", "Fe"); unknown or
/// empty symbols get Jmol's colour of unknown atoms, deep pink.
PackedColor elementColor(std::string_view symbol);
inline constexpr PackedColor kUnknownElement = packColor(0xff, 0x14, 0x93);

enum class ResidueClass { Hydrophobic, Polar, Acidic, Basic, Purine, Pyrimidine, Water, Other, Unknown };
/// Class of a PDB residue name ("ALA", "DG", "HOH"); empty: Unknown (the scene has no names).
ResidueClass residueClass(std::string_view name);
PackedColor residueClassColor(ResidueClass c);

} // namespace semshade::palette
