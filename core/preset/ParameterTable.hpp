// The one parameter table (Mol*'s PD.Numeric(...)): name, kind, range, unit, description and
// the Settings field it reads and writes. Defaults are the values of a default-constructed
// Settings. Presets (JSON paths = names), CLI flags (--name with '.' and '_' → '-') and
// studio widgets are all generated from this list.
#pragma once

#include "preset/Settings.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace semshade {

enum class ParamKind { Float, Int, Bool, Enum, Color, Direction, FloatList, IntList };

struct ParamDef {
    std::string_view name; ///< JSON path, e.g. "occlusion.samples"
    ParamKind kind;
    double min = 0.0, max = 0.0; ///< inclusive range of numbers (and of list elements / colour channels)
    std::string_view unit;       ///< "Å", "px", "stops", "" ...
    std::string_view description;
    std::vector<std::string_view> enumNames; ///< Enum only, in enum order
    void* (*field)(Settings&) = nullptr;
    /// A shorter command-line name ("--shading" for shading.mode); the derived one stays an alias.
    std::string_view shortFlag = {};
    /// FloatList only: each element must be smaller than the one before (distance thresholds).
    bool strictlyDescending = false;

    std::string flag() const; ///< "--occlusion-samples", or shortFlag when set
    /// Every command-line name: flag(), plus the derived one when shortFlag replaces it.
    std::vector<std::string> flagNames() const;
    /// The value's type as --help shows it: "FLOAT [0, 1]", "INT [1, 64]", "BOOL", "{a|b}",
    /// "r,g,b|#rrggbb", "x,y,z", "FLOAT,...".
    std::string typeName() const;
    /// Parses and validates `text`, then stores it; throws std::invalid_argument naming the
    /// parameter and the allowed range or names.
    void set(Settings& s, const std::string& text) const;
    /// Text form of the current value ("16", "0.5", "semantic", "1,0.9,0.8", "3000,800").
    std::string get(const Settings& s) const;
    std::string rangeText() const;
};

const std::vector<ParamDef>& parameterTable();
/// nullptr when unknown.
const ParamDef* findParameter(std::string_view name);
/// Closest parameter name for did-you-mean messages (empty if nothing is close).
std::string closestParameterName(std::string_view name);

} // namespace semshade
