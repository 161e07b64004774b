// Every shading parameter as a plain struct (XeGTAO's GTAOSettings, Filament's *Options).
// Values, ranges, units and descriptions live in ParameterTable.cpp, the one table presets,
// CLI flags and studio widgets are generated from; defaults here must match that table
// (a test checks it).
#pragma once

#include "preset/Schema.hpp" // ShadingMode, ToneMapping, Quality, ColorScheme, RegionFlagOverrides
#include "scene/StructureSelections.hpp"

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace semshade {

using Rgb = std::array<float, 3>;
using Vec3f = std::array<float, 3>;

struct LightSettings {
    Vec3f direction{0.0f, 0.0f, -1.0f}; ///< view space, pointing from the surface toward the light
    Rgb color{1.0f, 1.0f, 1.0f};
    float intensity = 1.0f;

    bool operator==(const LightSettings&) const = default;

    /// `direction` normalised in double; a zero or non-finite direction is no light: (0, 0, 0).
    /// Presets store directions as given, every pass takes them through here.
    Vec3f unitDirection() const {
        const double len =
            std::sqrt(double(direction[0]) * direction[0] + double(direction[1]) * direction[1] +
                      double(direction[2]) * direction[2]);
        if (!(len > 1e-12) || !std::isfinite(len)) return {0.0f, 0.0f, 0.0f};
        return {float(direction[0] / len), float(direction[1] / len), float(direction[2] / len)};
    }
};

/// One kind of outline line (kernels/outline.cl): width in pixels (times FrameSetup::pixelScale),
/// colour (linear RGB), opacity, and depth fade: the opacity at the scene's far depth is
/// (1 − depthFade) of that at its near depth, linear in between.
struct OutlineLineSettings {
    float width = 1.0f;
    Rgb color{0.0f, 0.0f, 0.0f};
    float opacity = 1.0f;
    float depthFade = 0.0f;
    bool operator==(const OutlineLineSettings&) const = default;
};

/// A saved view: the camera looks at the scene centre from `distance` Å along `viewDir`.
/// A camera needs an up direction off its view direction: |view × up| / (|view| |up|) at least
/// this (makeCamera and the preset reader use the same test).
constexpr double kMinUpViewSine = 1e-6;
inline double upViewSine(const Vec3f& view, const Vec3f& up) {
    const double cx = double(view[1]) * up[2] - double(view[2]) * up[1];
    const double cy = double(view[2]) * up[0] - double(view[0]) * up[2];
    const double cz = double(view[0]) * up[1] - double(view[1]) * up[0];
    const double lv =
        std::sqrt(double(view[0]) * view[0] + double(view[1]) * view[1] + double(view[2]) * view[2]);
    const double lu = std::sqrt(double(up[0]) * up[0] + double(up[1]) * up[1] + double(up[2]) * up[2]);
    return std::sqrt(cx * cx + cy * cy + cz * cz) / (lv * lu);
}

struct CameraBookmark {
    std::string name;
    double distance = 0.0;
    Vec3f viewDir{0.0f, 0.0f, -1.0f};
    Vec3f up{0.0f, 1.0f, 0.0f};
    bool operator==(const CameraBookmark&) const = default;
};

struct Settings {
    // What the preset calls itself; not shading parameters, but kept across load and save.
    std::string presetName, presetDescription;

    ShadingMode mode = ShadingMode::Semantic;

    // Semantic levels. thresholds: camera→scene-centre distances in Å, descending, one per
    // level; empty → derived from the scene radius. levels: explicit list of level numbers
    // (0..D compartment depths, D+1 molecules, D+2 atoms); empty → all of them in order.
    std::vector<float> thresholds;
    std::vector<int> levels;

    // Level of detail of the G-buffer: an instance is drawn with its template's coarsest
    // k-means sphere set whose spheres project to at most lodPixels pixels (radius). Never at
    // the atom level, where each atom is its own region.
    bool lodEnabled = true;
    float lodPixels = 1.0f;

    // Frames while the camera moves (the studio, `semshade bench motion`): previewScale of the
    // resolution per axis and movingCameraSettings() below; a resting camera gets full
    // quality and progressive refinement.
    bool previewEnabled = true;
    float previewScale = 0.5f;

    // Occlusion (semantic SSDO).
    int samples = 16;           ///< per radius
    float nearRadius = 6.0f;    ///< Å, atom-scale occlusion
    float farRadius = 60.0f;    ///< Å, molecule/compartment-scale occlusion
    float occlusionBias = 0.5f; ///< Å, depth bias against self-occlusion
    float occlusionStrength = 1.0f;
    bool halton = true;        ///< Halton points (false: plain hashed random)
    bool pixelRotation = true; ///< per-pixel Cranley–Patterson rotation
    Rgb skyColor{0.85f, 0.9f, 1.0f};
    Rgb groundColor{0.35f, 0.3f, 0.28f};
    float ambientIntensity = 1.0f;

    // Bounce.
    float bounceStrength = 0.5f;
    int bounceSamples = 8;
    int bounceSteps = 4;
    float bounceRadius = 20.0f; ///< Å

    // Bilateral blur (radius in pixels; 0 disables that blur).
    int occlusionBlurRadius = 4;
    int bounceBlurRadius = 4;
    int shadowBlurRadius = 3;
    float blurDepthSigma = 0.02f; ///< relative depth difference at which weights fall to e^-1
    float blurNormalPower = 8.0f;

    // Shadow march toward the key light.
    int shadowSteps = 32;
    float shadowMaxDistance = 150.0f; ///< Å
    float shadowThickness = 20.0f;    ///< Å, how deep a depth-buffer surface is assumed to be
    float shadowStrength = 0.85f;

    // Three-point lighting, view space.
    LightSettings key{{-0.45f, 0.55f, -0.7f}, {1.0f, 0.97f, 0.92f}, 1.0f};
    LightSettings fill{{0.6f, 0.1f, -0.8f}, {0.85f, 0.9f, 1.0f}, 0.3f};
    LightSettings back{{0.1f, 0.45f, 0.9f}, {1.0f, 1.0f, 1.0f}, 0.4f};

    // Semantic outlines, drawn on the far side of each edge (kernels/outline.cl): where the region
    // of the active level changes (boundary, blended by the level t), where the molecule instance
    // changes, and where depth jumps by more than outlineCreaseJump within the frame (crease).
    bool outlineEnabled = false;
    OutlineLineSettings outlineBoundary{2.0f, {0.0f, 0.0f, 0.0f}, 1.0f, 0.0f};
    OutlineLineSettings outlineMolecule{1.0f, {0.0f, 0.0f, 0.0f}, 0.85f, 0.0f};
    OutlineLineSettings outlineCrease{1.0f, {0.0f, 0.0f, 0.0f}, 0.6f, 0.0f};
    float outlineCreaseJump = 10.0f; ///< Å
    float outlineMinSize = 8.0f;     ///< px: smaller molecules draw no molecule lines or creases

    // Depth cueing: surfaces fade toward the background colour with depth (kernels/fog.cl).
    FogMode fogMode = FogMode::Off;
    FogUnits fogUnits = FogUnits::Scene; ///< start/end: fractions of the scene's depth, or Å
    float fogStart = 0.25f;
    float fogEnd = 1.0f;
    float fogStrength = 0.8f; ///< fog amount at (linear) or approaching (exponential) the end

    // Image.
    float exposure = 0.0f; ///< stops
    ToneMapping toneMapping = ToneMapping::Aces;
    Rgb backgroundColor{0.02f, 0.02f, 0.025f};
    /// Progressive refinement also jitters the pixel grid and accumulates the final image
    /// through a reconstruction filter (antialiasing); off: only the effects' samples refine.
    bool antialias = true;
    /// Outputs get straight alpha from each pixel's coverage instead of the background colour.
    bool transparent = false;

    // Colours (core/scene/ColorSchemes.hpp): the scheme, the uniform scheme's colour (linear
    // RGB), and per-region colours keyed by hierarchy path, inherited by children like the
    // flags (linear RGB; presets write them "#rrggbb" under "regions").
    ColorScheme colorScheme = ColorScheme::Scene;
    Rgb uniformColor{0.70f, 0.62f, 0.50f};
    std::map<std::string, Rgb> regionColors;

    // Per-region flags keyed by hierarchy path ("virion/capsid").
    std::map<std::string, RegionFlagOverrides> regionFlags;

    // Structure files: shown atoms by gemmi selection, in the preset's order ("selections").
    std::vector<StructureSelection> selections;

    // Named camera views (`semshade render --bookmark NAME`, the studio's view list).
    std::vector<CameraBookmark> bookmarks;

    /// Every field equal (the renderer restarts progressive refinement on any difference).
    bool operator==(const Settings&) const = default;
};

/// Progressive refinement's default bound on the estimated error of blurred visibility and
/// shadow at which a resting view counts as converged: half an 8-bit step.
constexpr double kRefineTolerance = 0.002;

/// Sample counts, march steps and blur radii of a quality level.
void applyQuality(Settings& s, Quality q);
/// What a moving camera renders (previewEnabled): a quarter of the occlusion samples per
/// radius, half the bounce directions and shadow steps, blur radii scaled with the pixels
/// (previewScale), so a preview blurs over the same area of the view as the full frame.
Settings movingCameraSettings(const Settings& s);
/// What a frame rendered at `pixelScale` image pixels per output pixel and axis renders
/// (--supersample): blur radii and lod.pixels, given in output pixels, scaled by it, so the
/// downsampled image has the look of the plain one.
Settings pixelScaledSettings(const Settings& s, float pixelScale);
/// Image extent of a preview of a `full`-pixel side: previewScale of it, at least 1.
int previewExtent(const Settings& s, int full);
Quality parseQuality(const std::string& name); ///< throws std::invalid_argument listing the names
const char* toString(ShadingMode m);

} // namespace semshade
