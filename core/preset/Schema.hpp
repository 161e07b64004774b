// The host's expansion of kernels/shared/schema.h: the scoped enums of shading modes, tone maps,
// quality levels and region flags, their names in enum order, name <-> enum conversion, and
// static_asserts that every enum agrees with the kernel constant of the same entry.
#pragma once

#include "shared/schema.h"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace semshade {

#define SEMSHADE_X_ENUMERATOR(e, ...) e,
enum class ShadingMode { SEMSHADE_SHADING_MODES(SEMSHADE_X_ENUMERATOR) };
enum class ToneMapping { SEMSHADE_TONE_MAPS(SEMSHADE_X_ENUMERATOR) };
enum class Quality { SEMSHADE_QUALITY_LEVELS(SEMSHADE_X_ENUMERATOR) };
enum class RegionFlag { SEMSHADE_REGION_FLAGS(SEMSHADE_X_ENUMERATOR) };
enum class ColorScheme { SEMSHADE_COLOR_SCHEMES(SEMSHADE_X_ENUMERATOR) };
enum class FogMode { SEMSHADE_FOG_MODES(SEMSHADE_X_ENUMERATOR) };
enum class FogUnits { SEMSHADE_FOG_UNITS(SEMSHADE_X_ENUMERATOR) };
#undef SEMSHADE_X_ENUMERATOR

#define SEMSHADE_X_AGREES(E, PREFIX, e, K)                                                                   \
    static_assert(ss_uint(E::e) == PREFIX##K, #E "::" #e " must equal the kernels' " #PREFIX #K);
#define SEMSHADE_X_MODE_AGREES(e, K, name, help) SEMSHADE_X_AGREES(ShadingMode, SEMSHADE_MODE_, e, K)
#define SEMSHADE_X_TONE_AGREES(e, K, name) SEMSHADE_X_AGREES(ToneMapping, SEMSHADE_TONE_, e, K)
#define SEMSHADE_X_FOG_AGREES(e, K, name) SEMSHADE_X_AGREES(FogMode, SEMSHADE_FOG_, e, K)
SEMSHADE_SHADING_MODES(SEMSHADE_X_MODE_AGREES)
SEMSHADE_TONE_MAPS(SEMSHADE_X_TONE_AGREES)
SEMSHADE_FOG_MODES(SEMSHADE_X_FOG_AGREES)
#undef SEMSHADE_X_FOG_AGREES
#undef SEMSHADE_X_MODE_AGREES
#undef SEMSHADE_X_TONE_AGREES
#undef SEMSHADE_X_AGREES

#define SEMSHADE_X_NAME_3(e, K, name, ...) std::string_view(name),
#define SEMSHADE_X_NAME_2(e, name, ...) std::string_view(name),
inline constexpr std::string_view kShadingModeNames[] = {SEMSHADE_SHADING_MODES(SEMSHADE_X_NAME_3)};
inline constexpr std::string_view kToneMappingNames[] = {SEMSHADE_TONE_MAPS(SEMSHADE_X_NAME_3)};
inline constexpr std::string_view kQualityNames[] = {SEMSHADE_QUALITY_LEVELS(SEMSHADE_X_NAME_2)};
inline constexpr std::string_view kColorSchemeNames[] = {SEMSHADE_COLOR_SCHEMES(SEMSHADE_X_NAME_2)};
inline constexpr std::string_view kFogModeNames[] = {SEMSHADE_FOG_MODES(SEMSHADE_X_NAME_3)};
inline constexpr std::string_view kFogUnitNames[] = {SEMSHADE_FOG_UNITS(SEMSHADE_X_NAME_2)};
#undef SEMSHADE_X_NAME_3
#undef SEMSHADE_X_NAME_2

/// Names of an enum's values, in enum order (the preset and command-line spelling).
template <class E> constexpr std::span<const std::string_view> enumNames();
template <> constexpr std::span<const std::string_view> enumNames<ShadingMode>() {
    return kShadingModeNames;
}
template <> constexpr std::span<const std::string_view> enumNames<ToneMapping>() {
    return kToneMappingNames;
}
template <> constexpr std::span<const std::string_view> enumNames<Quality>() {
    return kQualityNames;
}
template <> constexpr std::span<const std::string_view> enumNames<ColorScheme>() {
    return kColorSchemeNames;
}
template <> constexpr std::span<const std::string_view> enumNames<FogMode>() {
    return kFogModeNames;
}
template <> constexpr std::span<const std::string_view> enumNames<FogUnits>() {
    return kFogUnitNames;
}

template <class E> constexpr std::string_view enumName(E e) {
    return enumNames<E>()[size_t(e)];
}
/// The value named `name`, or nullopt.
template <class E> constexpr std::optional<E> enumFromName(std::string_view name) {
    const auto names = enumNames<E>();
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return E(i);
    return std::nullopt;
}
/// "{a|b|c}", as help texts and error messages list the names.
template <class E> std::string enumChoiceText() {
    std::string out;
    for (const auto n : enumNames<E>())
        out += (out.empty() ? "" : "|") + std::string(n);
    return "{" + out + "}";
}
/// The names as strings (CLI11's IsMember takes a container of them).
template <class E> std::vector<std::string> enumNameStrings() {
    const auto names = enumNames<E>();
    return {names.begin(), names.end()};
}

/// "semantic: hierarchy-aware SSDO; ssdo: ...", the shading.mode parameter's description.
inline std::string shadingModeHelp() {
    std::string out;
#define SEMSHADE_X_MODE_HELP(e, K, name, help)                                                               \
    out += (out.empty() ? "" : "; ") + std::string(name) + ": " + help;
    SEMSHADE_SHADING_MODES(SEMSHADE_X_MODE_HELP)
#undef SEMSHADE_X_MODE_HELP
    return out;
}

/// "scene: ...; hierarchy: ...", the color.scheme parameter's description.
inline std::string colorSchemeHelp() {
    std::string out;
#define SEMSHADE_X_SCHEME_HELP(e, name, help)                                                                \
    out += (out.empty() ? "" : "; ") + std::string(name) + ": " + help;
    SEMSHADE_COLOR_SCHEMES(SEMSHADE_X_SCHEME_HELP)
#undef SEMSHADE_X_SCHEME_HELP
    return out;
}

/// What a quality level sets (applyQuality).
struct QualityLevel {
    int samples, bounceSamples, shadowSteps, occlusionBlur, bounceBlur, shadowBlur;
};
#define SEMSHADE_X_QUALITY_LEVEL(e, name, ...) QualityLevel{__VA_ARGS__},
inline constexpr QualityLevel kQualityLevels[] = {SEMSHADE_QUALITY_LEVELS(SEMSHADE_X_QUALITY_LEVEL)};
#undef SEMSHADE_X_QUALITY_LEVEL

/// Per-region flags; unset values inherit from the parent compartment (root default: true).
struct RegionFlagOverrides {
#define SEMSHADE_X_FLAG_FIELD(e, K, field, ...) std::optional<bool> field;
    SEMSHADE_REGION_FLAGS(SEMSHADE_X_FLAG_FIELD)
#undef SEMSHADE_X_FLAG_FIELD
    bool empty() const {
#define SEMSHADE_X_FLAG_UNSET(e, K, field, ...) &&!field
        return true SEMSHADE_REGION_FLAGS(SEMSHADE_X_FLAG_UNSET);
#undef SEMSHADE_X_FLAG_UNSET
    }
    bool operator==(const RegionFlagOverrides&) const = default;
};

/// One region flag: its preset key, UI label, SEMSHADE_FLAG_* bit and override field.
struct RegionFlagInfo {
    RegionFlag flag;
    std::string_view key;    ///< "casts_occlusion"
    std::string_view label;  ///< "casts occlusion"
    std::string_view column; ///< "CO", the studio hierarchy's column header
    uint32_t bit;
    std::optional<bool> RegionFlagOverrides::*field;
};
#define SEMSHADE_X_FLAG_INFO(e, K, field, key, label, column, bit)                                           \
    RegionFlagInfo{RegionFlag::e, key, label, column, SEMSHADE_FLAG_##K, &RegionFlagOverrides::field},
inline constexpr RegionFlagInfo kRegionFlagInfo[] = {SEMSHADE_REGION_FLAGS(SEMSHADE_X_FLAG_INFO)};
#undef SEMSHADE_X_FLAG_INFO

constexpr const RegionFlagInfo& regionFlagInfo(RegionFlag f) {
    return kRegionFlagInfo[size_t(f)];
}
/// Every flag, in schema order (for loops over the enum).
#define SEMSHADE_X_FLAG_ENUMERATOR(e, ...) RegionFlag::e,
inline constexpr RegionFlag kRegionFlags[] = {SEMSHADE_REGION_FLAGS(SEMSHADE_X_FLAG_ENUMERATOR)};
#undef SEMSHADE_X_FLAG_ENUMERATOR
/// The flag whose preset key is `key`, or nullopt.
constexpr std::optional<RegionFlag> regionFlagFromKey(std::string_view key) {
    for (const auto& info : kRegionFlagInfo)
        if (info.key == key) return info.flag;
    return std::nullopt;
}
/// "casts_occlusion, receives_occlusion, ...", for error messages.
inline std::string regionFlagKeyList() {
    std::string out;
    for (const auto& info : kRegionFlagInfo)
        out += (out.empty() ? "" : ", ") + std::string(info.key);
    return out;
}

} // namespace semshade
