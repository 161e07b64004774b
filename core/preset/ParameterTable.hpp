// The one parameter table (Mol*'s PD.Numeric(...)): name, kind, range, unit, description and
// the Settings field it reads and writes. Defaults are the values of a default-constructed
// Settings. Presets (JSON paths = names), CLI flags (--name with '.' and '_' → '-') and
// studio widgets are all generated from this list.
#pragma once

#include "preset/Settings.hpp"

#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace semshade {

enum class ParamKind { Float, Int, Bool, Enum, Color, Direction, FloatList, IntList };

/// Typed access to one Settings field: `ref` for writers, `read` for readers of a const
/// Settings (two functions, so that no reader needs a const_cast).
template <class T> struct FieldAccess {
    T& (*ref)(Settings&);
    const T& (*read)(const Settings&);
};
/// A parameter's field, one alternative per field type the table holds.
using ParamField = std::variant<FieldAccess<float>, FieldAccess<int>, FieldAccess<bool>,
                                FieldAccess<ShadingMode>, FieldAccess<ToneMapping>, FieldAccess<ColorScheme>,
                                FieldAccess<FogMode>, FieldAccess<FogUnits>, FieldAccess<Rgb>,
                                FieldAccess<std::vector<float>>, FieldAccess<std::vector<int>>>;

struct ParamDef {
    std::string_view name; ///< JSON path, e.g. "occlusion.samples"
    ParamKind kind;
    double min = 0.0, max = 0.0; ///< inclusive range of numbers (and of list elements / colour channels)
    std::string_view unit;       ///< "Å", "px", "stops", "" ...
    std::string_view description;
    std::vector<std::string_view> enumNames; ///< Enum only, in enum order
    ParamField field;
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

    /// The field as a T (throws std::bad_variant_access if it is not one: a table bug, which
    /// the parameter-table test would meet first).
    template <class T> T& ref(Settings& s) const { return std::get<FieldAccess<T>>(field).ref(s); }
    template <class T> const T& read(const Settings& s) const {
        return std::get<FieldAccess<T>>(field).read(s);
    }
    /// Enum only: the value's index in enumNames, and setting it by index.
    int enumIndex(const Settings& s) const;
    void setEnumIndex(Settings& s, int index) const;
    /// Whether the field's type is the one `kind` stores (the table test checks every row).
    bool fieldMatchesKind() const;
};

const std::vector<ParamDef>& parameterTable();
/// nullptr when unknown.
const ParamDef* findParameter(std::string_view name);
/// Shortest text that reads back as the same float ("0.85", not "0.850000024"): how values,
/// ranges and defaults are printed.
std::string formatParameterNumber(double v);
/// Closest parameter name for did-you-mean messages (empty if nothing is close).
std::string closestParameterName(std::string_view name);

} // namespace semshade
