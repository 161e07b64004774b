// The one parameter table (ParameterTable.hpp): parsing, validation, quality levels, preview settings.
#include "preset/ParameterTable.hpp"

#include "io/DidYouMean.hpp"
#include "io/InputFile.hpp"
#include "io/Srgb.hpp"
#include "preset/ParameterRows.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace semshade {
namespace {

// Shortest text that reads back as the same float: values are stored as float, so "0.85"
// rather than "0.850000024".
std::string formatNumber(double v) {
    char buf[64];
    for (int digits = 6; digits <= 9; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (float(std::strtod(buf, nullptr)) == float(v)) break;
    }
    return buf;
}

double parseDouble(const ParamDef& p, const std::string& text) {
    double v = 0.0;
    const char* begin = text.data();
    const char* end = begin + text.size();
    const auto [ptr, ec] = std::from_chars(begin, end, v);
    if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
        throw std::invalid_argument(std::string(p.name) + ": '" + io::quoteForMessage(text) +
                                    "' is not a number");
    if (v < p.min || v > p.max)
        throw std::invalid_argument(std::string(p.name) + ": " + io::quoteForMessage(text) + " is outside " +
                                    p.rangeText());
    return v;
}

// "#rrggbb" as scene files write colours: sRGB codes, decoded to the linear values the table stores.
std::array<float, 3> parseHexColor(const ParamDef& p, const std::string& text) {
    const bool shapeOk = text.size() == 7 && std::all_of(text.begin() + 1, text.end(), [](char c) {
                             return std::isxdigit(static_cast<unsigned char>(c)) != 0;
                         });
    if (!shapeOk)
        throw std::invalid_argument(std::string(p.name) + ": '" + io::quoteForMessage(text) +
                                    "' is not #rrggbb or r,g,b (linear)");
    std::array<float, 3> v{};
    for (int i = 0; i < 3; ++i)
        v[size_t(i)] =
            float(io::srgbToLinear(std::stoi(text.substr(size_t(1 + 2 * i), 2), nullptr, 16) / 255.0));
    return v;
}

std::vector<std::string> splitCommas(const std::string& text) {
    std::vector<std::string> parts;
    if (text.empty()) return parts;
    std::stringstream ss(text);
    for (std::string part; std::getline(ss, part, ',');)
        parts.push_back(part);
    if (text.back() == ',') parts.push_back("");
    return parts;
}

} // namespace

namespace {
std::string derivedFlag(std::string_view name) {
    std::string f = "--" + std::string(name);
    std::replace(f.begin(), f.end(), '.', '-');
    std::replace(f.begin(), f.end(), '_', '-');
    return f;
}
} // namespace

std::string formatParameterNumber(double v) {
    return formatNumber(v);
}

std::string ParamDef::flag() const {
    return shortFlag.empty() ? derivedFlag(name) : std::string(shortFlag);
}

std::vector<std::string> ParamDef::flagNames() const {
    if (shortFlag.empty()) return {derivedFlag(name)};
    return {std::string(shortFlag), derivedFlag(name)};
}

std::string ParamDef::typeName() const {
    const std::string range = "[" + formatNumber(min) + ", " + formatNumber(max) + "]";
    switch (kind) {
    case ParamKind::Float:
        return "FLOAT " + range;
    case ParamKind::Int:
        return "INT " + range;
    case ParamKind::Bool:
        return "BOOL";
    case ParamKind::Enum:
        return rangeText();
    case ParamKind::Color:
        return "r,g,b|#rrggbb";
    case ParamKind::Direction:
        return "x,y,z";
    case ParamKind::FloatList:
        return "FLOAT,... " + range;
    case ParamKind::IntList:
        return "INT,... " + range;
    }
    return "TEXT";
}

std::string ParamDef::rangeText() const {
    if (kind == ParamKind::Enum) {
        std::string names;
        for (auto n : enumNames)
            names += (names.empty() ? "" : "|") + std::string(n);
        return "{" + names + "}";
    }
    if (kind == ParamKind::Bool) return "{true|false}";
    std::string r = "[" + formatNumber(min) + ", " + formatNumber(max) + "]";
    if (!unit.empty()) r += " " + std::string(unit);
    return r;
}

int ParamDef::enumIndex(const Settings& s) const {
    return std::visit(
        [&](const auto& access) -> int {
            using T = std::remove_cvref_t<decltype(access.read(s))>;
            if constexpr (std::is_enum_v<T>)
                return int(access.read(s));
            else
                throw std::logic_error(std::string(name) + " is not an enum parameter");
        },
        field);
}

void ParamDef::setEnumIndex(Settings& s, int index) const {
    std::visit(
        [&](const auto& access) {
            using T = std::remove_cvref_t<decltype(access.read(s))>;
            if constexpr (std::is_enum_v<T>)
                access.ref(s) = T(index);
            else
                throw std::logic_error(std::string(name) + " is not an enum parameter");
        },
        field);
}

bool ParamDef::fieldMatchesKind() const {
    switch (kind) {
    case ParamKind::Float:
        return std::holds_alternative<FieldAccess<float>>(field);
    case ParamKind::Int:
        return std::holds_alternative<FieldAccess<int>>(field);
    case ParamKind::Bool:
        return std::holds_alternative<FieldAccess<bool>>(field);
    case ParamKind::Enum:
        return std::holds_alternative<FieldAccess<ShadingMode>>(field) ||
               std::holds_alternative<FieldAccess<ToneMapping>>(field) ||
               std::holds_alternative<FieldAccess<ColorScheme>>(field) ||
               std::holds_alternative<FieldAccess<FogMode>>(field) ||
               std::holds_alternative<FieldAccess<FogUnits>>(field);
    case ParamKind::Color:
    case ParamKind::Direction:
        return std::holds_alternative<FieldAccess<Rgb>>(field);
    case ParamKind::FloatList:
        return std::holds_alternative<FieldAccess<std::vector<float>>>(field);
    case ParamKind::IntList:
        return std::holds_alternative<FieldAccess<std::vector<int>>>(field);
    }
    return false;
}

void ParamDef::set(Settings& s, const std::string& text) const {
    switch (kind) {
    case ParamKind::Float:
        ref<float>(s) = float(parseDouble(*this, text));
        return;
    case ParamKind::Int: {
        const double v = parseDouble(*this, text);
        if (v != std::floor(v))
            throw std::invalid_argument(std::string(name) + ": " + io::quoteForMessage(text) +
                                        " is not an integer");
        ref<int>(s) = int(v);
        return;
    }
    case ParamKind::Bool:
        if (text == "true" || text == "1" || text == "on")
            ref<bool>(s) = true;
        else if (text == "false" || text == "0" || text == "off")
            ref<bool>(s) = false;
        else
            throw std::invalid_argument(std::string(name) + ": '" + io::quoteForMessage(text) +
                                        "' is not one of " + rangeText());
        return;
    case ParamKind::Enum: {
        const auto it = std::find(enumNames.begin(), enumNames.end(), text);
        if (it == enumNames.end())
            throw std::invalid_argument(std::string(name) + ": '" + io::quoteForMessage(text) +
                                        "' is not one of " + rangeText());
        setEnumIndex(s, int(it - enumNames.begin()));
        return;
    }
    case ParamKind::Color:
        if (!text.empty() && text[0] == '#') {
            ref<Rgb>(s) = parseHexColor(*this, text);
            return;
        }
        [[fallthrough]];
    case ParamKind::Direction: {
        const auto parts = splitCommas(text);
        if (parts.size() != 3)
            throw std::invalid_argument(std::string(name) + ": '" + io::quoteForMessage(text) +
                                        "' needs three comma-separated numbers");
        std::array<float, 3> v{};
        for (int i = 0; i < 3; ++i)
            v[i] = float(parseDouble(*this, parts[i]));
        // Directions are stored as given (so presets round-trip) and normalised where used.
        if (kind == ParamKind::Direction &&
            std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]) < 1e-6)
            throw std::invalid_argument(std::string(name) + ": direction must not be zero");
        ref<Rgb>(s) = v;
        return;
    }
    case ParamKind::FloatList: {
        std::vector<float> v;
        const std::vector<std::string> parts = splitCommas(text);
        for (const auto& part : parts)
            v.push_back(float(parseDouble(*this, part)));
        // Checked here, not where the list is used, so that `preset check` refuses what `render`
        // would (and names the file and the element).
        for (size_t i = 1; strictlyDescending && i < v.size(); ++i)
            if (!(v[i] < v[i - 1]))
                throw std::invalid_argument(
                    std::string(name) + ": must be strictly descending, but element " + std::to_string(i) +
                    " (" + io::quoteForMessage(parts[i]) + ") is not below element " + std::to_string(i - 1) +
                    " (" + io::quoteForMessage(parts[i - 1]) + ")");
        ref<std::vector<float>>(s) = v;
        return;
    }
    case ParamKind::IntList: {
        std::vector<int> v;
        for (const auto& part : splitCommas(text)) {
            const double d = parseDouble(*this, part);
            if (d != std::floor(d))
                throw std::invalid_argument(std::string(name) + ": " + io::quoteForMessage(part) +
                                            " is not an integer");
            v.push_back(int(d));
        }
        ref<std::vector<int>>(s) = v;
        return;
    }
    }
}

std::string ParamDef::get(const Settings& s) const {
    switch (kind) {
    case ParamKind::Float:
        return formatNumber(read<float>(s));
    case ParamKind::Int:
        return std::to_string(read<int>(s));
    case ParamKind::Bool:
        return read<bool>(s) ? "true" : "false";
    case ParamKind::Enum:
        return std::string(enumNames.at(size_t(enumIndex(s))));
    case ParamKind::Color:
    case ParamKind::Direction: {
        const Rgb& v = read<Rgb>(s);
        return formatNumber(v[0]) + "," + formatNumber(v[1]) + "," + formatNumber(v[2]);
    }
    case ParamKind::FloatList: {
        std::string out;
        for (float x : read<std::vector<float>>(s))
            out += (out.empty() ? "" : ",") + formatNumber(x);
        return out;
    }
    case ParamKind::IntList: {
        std::string out;
        for (int x : read<std::vector<int>>(s))
            out += (out.empty() ? "" : ",") + std::to_string(x);
        return out;
    }
    }
    return {};
}

const std::vector<ParamDef>& parameterTable() {
    static const std::vector<ParamDef> table = parameterRows();
    return table;
}

const ParamDef* findParameter(std::string_view name) {
    for (const auto& p : parameterTable())
        if (p.name == name) return &p;
    return nullptr;
}

std::string closestParameterName(std::string_view name) {
    std::vector<std::string> names;
    for (const auto& p : parameterTable())
        names.emplace_back(p.name);
    return io::closestName(name, names, 3);
}

void applyQuality(Settings& s, Quality q) {
    // The levels and why they are what they are: SEMSHADE_QUALITY_LEVELS in shared/schema.h.
    const QualityLevel& l = kQualityLevels[int(q)];
    s.samples = l.samples;
    s.bounceSamples = l.bounceSamples;
    s.shadowSteps = l.shadowSteps;
    s.occlusionBlurRadius = s.occlusionBlurRadius > 0 ? l.occlusionBlur : 0;
    s.bounceBlurRadius = s.bounceBlurRadius > 0 ? l.bounceBlur : 0;
    s.shadowBlurRadius = s.shadowBlurRadius > 0 ? l.shadowBlur : 0;
}

Settings movingCameraSettings(const Settings& s) {
    Settings p = s;
    p.samples = s.samples > 0 ? std::max(1, s.samples / 4) : 0;
    p.bounceSamples = std::max(1, s.bounceSamples / 2);
    p.shadowSteps = std::max(1, s.shadowSteps / 2);
    // Radii in pixels of the smaller image: the same view-space reach (never 0 from >0).
    const auto scaled = [&](int r) { return r > 0 ? std::max(1, int(std::lround(r * s.previewScale))) : 0; };
    p.occlusionBlurRadius = scaled(s.occlusionBlurRadius);
    p.bounceBlurRadius = scaled(s.bounceBlurRadius);
    p.shadowBlurRadius = scaled(s.shadowBlurRadius);
    return p;
}

Settings pixelScaledSettings(const Settings& s, float pixelScale) {
    Settings p = s;
    const auto scaled = [&](int r) { return r > 0 ? std::max(1, int(std::lround(r * pixelScale))) : 0; };
    p.occlusionBlurRadius = scaled(s.occlusionBlurRadius);
    p.bounceBlurRadius = scaled(s.bounceBlurRadius);
    p.shadowBlurRadius = scaled(s.shadowBlurRadius);
    p.lodPixels = s.lodPixels * pixelScale;
    return p;
}

int previewExtent(const Settings& s, int full) {
    return std::max(1, int(std::lround(double(full) * std::clamp(double(s.previewScale), 0.1, 1.0))));
}

Quality parseQuality(const std::string& name) {
    if (const auto q = enumFromName<Quality>(name)) return *q;
    throw std::invalid_argument("--quality '" + name + "' is not one of " + enumChoiceText<Quality>());
}

const char* toString(ShadingMode m) {
    return enumName(m).data();
} // names are string literals

} // namespace semshade
