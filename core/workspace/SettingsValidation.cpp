// Direct validation of Settings values against the parameter table (SettingsValidation.hpp).
#include "workspace/SettingsValidation.hpp"

#include "preset/ParameterTable.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace semshade {
namespace {

// Shortest text that reads back as the same float, as preset files write numbers.
std::string numberText(double v) {
    char buf[64];
    for (int digits = 6; digits <= 9; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (float(std::strtod(buf, nullptr)) == float(v)) break;
    }
    return buf;
}

[[noreturn]] void fail(const ParamDef& def, const std::string& what) {
    throw std::invalid_argument(std::string(def.name) + ": " + what);
}

void checkNumber(const ParamDef& def, double v, const std::string& element = {}) {
    if (!std::isfinite(v)) fail(def, element + "'" + numberText(v) + "' is not a number");
    if (v < def.min || v > def.max) fail(def, element + numberText(v) + " is outside " + def.rangeText());
}

template <typename T> void checkList(const ParamDef& def, const std::vector<T>& v) {
    for (size_t i = 0; i < v.size(); ++i)
        checkNumber(def, double(v[i]), v.size() > 1 ? "element " + std::to_string(i) + " " : "");
    for (size_t i = 1; def.strictlyDescending && i < v.size(); ++i)
        if (!(v[i] < v[i - 1]))
            fail(def, "must be strictly descending, but element " + std::to_string(i) + " (" +
                          numberText(v[i]) + ") is not below element " + std::to_string(i - 1) + " (" +
                          numberText(v[i - 1]) + ")");
}

// One parameter of `s`, read through the table's typed accessor.
void checkParameter(const ParamDef& def, const Settings& s) {
    switch (def.kind) {
    case ParamKind::Float:
        return checkNumber(def, def.read<float>(s));
    case ParamKind::Int:
        return checkNumber(def, def.read<int>(s));
    case ParamKind::Bool:
        return;
    case ParamKind::Enum: {
        const int v = def.enumIndex(s);
        if (v < 0 || size_t(v) >= def.enumNames.size())
            fail(def, std::to_string(v) + " is not one of " + def.rangeText());
        return;
    }
    case ParamKind::Color:
    case ParamKind::Direction: {
        const Rgb& v = def.read<Rgb>(s);
        for (float c : v)
            checkNumber(def, c);
        if (def.kind == ParamKind::Direction &&
            std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]) < 1e-6)
            fail(def, "direction must not be zero");
        return;
    }
    case ParamKind::FloatList:
        return checkList(def, def.read<std::vector<float>>(s));
    case ParamKind::IntList:
        return checkList(def, def.read<std::vector<int>>(s));
    }
}

} // namespace

void validateParameters(const Settings& settings) {
    for (const ParamDef& def : parameterTable())
        checkParameter(def, settings);
}

std::unique_ptr<RegionLevels> validateSettings(const Scene& scene, const Settings& settings) {
    validateParameters(settings);
    return std::make_unique<RegionLevels>(scene, settings);
}

} // namespace semshade
