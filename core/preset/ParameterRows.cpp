// The rows of the one parameter table, grouped as presets and the studio group them: key,
// kind, range, unit, help, enum names, the Settings field it reads and writes, CLI flag.
#include "preset/ParameterRows.hpp"

#include <iterator>
#include <type_traits>
#include <utility>

namespace semshade {
namespace {

template <class T> ParamField access(T& (*ref)(Settings&), const T& (*read)(const Settings&)) {
    return FieldAccess<T>{ref, read};
}
// A row's field: writer and reader of Settings::member, typed by the member's own type.
#define FIELD(member)                                                                                        \
    access<std::remove_cvref_t<decltype(std::declval<Settings&>().member)>>(                                 \
        [](Settings & s) -> auto& { return s.member; },                                                      \
        [](const Settings& s) -> const auto& { return s.member; })

template <class E> std::vector<std::string_view> namesOf() {
    const auto names = enumNames<E>();
    return {names.begin(), names.end()};
}

// The view: shading mode, semantic levels, level of detail, previews.
std::vector<ParamDef> viewRows() {
    using K = ParamKind;
    static const std::string modeHelp = shadingModeHelp(); // the table holds views of it
    return {
        {"shading.mode", K::Enum, 0, 0, "", modeHelp, namesOf<ShadingMode>(), FIELD(mode), "--shading"},
        {"levels.thresholds",
         K::FloatList,
         0,
         1e9,
         "Å",
         "Camera-to-scene-centre distances, descending, one per "
         "level; between two, both region sets are blended; empty: derived from the scene radius",
         {},
         FIELD(thresholds),
         {},
         /*strictlyDescending=*/true},
        {"levels.list",
         K::IntList,
         0,
         64,
         "",
         "Explicit level numbers (0..D compartment depth, D+1 molecules, "
         "D+2 atoms); empty: every level in order",
         {},
         FIELD(levels)},
        {"lod.enabled",
         K::Bool,
         0,
         1,
         "",
         "Level of detail: far instances are drawn with coarser k-means sphere "
         "sets of their template (never while the atom level is active)",
         {},
         FIELD(lodEnabled)},
        {"lod.pixels",
         K::Float,
         0.01,
         64,
         "px",
         "Largest projected sphere radius a coarse level may have; larger "
         "values draw coarser spheres sooner (faster, visible switches)",
         {},
         FIELD(lodPixels)},
        {"preview.enabled",
         K::Bool,
         0,
         1,
         "",
         "While the camera moves, render previews (lower resolution, fewer "
         "samples); full quality and refinement once it rests",
         {},
         FIELD(previewEnabled)},
        {"preview.scale",
         K::Float,
         0.1,
         1,
         "",
         "Resolution of previews per axis, relative to the full frame",
         {},
         FIELD(previewScale)},
    };
}

// Occlusion and the environment light.
std::vector<ParamDef> occlusionRows() {
    using K = ParamKind;
    return {
        {"occlusion.samples",
         K::Int,
         0,
         256,
         "",
         "Hemisphere samples per radius and pixel",
         {},
         FIELD(samples)},
        {"occlusion.near_radius",
         K::Float,
         0.01,
         1e5,
         "Å",
         "Sampling radius for atom-scale occlusion",
         {},
         FIELD(nearRadius)},
        {"occlusion.far_radius",
         K::Float,
         0.01,
         1e6,
         "Å",
         "Sampling radius for molecule- and compartment-scale "
         "occlusion; total visibility is the product of both radii",
         {},
         FIELD(farRadius)},
        {"occlusion.bias",
         K::Float,
         0,
         1e3,
         "Å",
         "Depth bias: a surface must be this much in front of a sample "
         "to occlude it",
         {},
         FIELD(occlusionBias)},
        {"occlusion.strength", K::Float, 0, 1, "", "0 disables occlusion", {}, FIELD(occlusionStrength)},
        {"occlusion.halton",
         K::Bool,
         0,
         1,
         "",
         "Halton sample points (off: hashed random points)",
         {},
         FIELD(halton)},
        {"occlusion.pixel_rotation",
         K::Bool,
         0,
         1,
         "",
         "Per-pixel Cranley-Patterson rotation of the samples "
         "(off: every pixel uses the same points, giving banding)",
         {},
         FIELD(pixelRotation)},
        {"environment.sky",
         K::Color,
         0,
         16,
         "linear RGB",
         "Environment light from above (view-space up)",
         {},
         FIELD(skyColor)},
        {"environment.ground",
         K::Color,
         0,
         16,
         "linear RGB",
         "Environment light from below",
         {},
         FIELD(groundColor)},
        {"environment.intensity",
         K::Float,
         0,
         16,
         "",
         "Scale of the environment (ambient) light",
         {},
         FIELD(ambientIntensity)},
    };
}

// The light bounce and the bilateral blurs.
std::vector<ParamDef> bounceAndBlurRows() {
    using K = ParamKind;
    return {
        {"bounce.strength",
         K::Float,
         0,
         8,
         "",
         "One-bounce indirect light; 0 disables the bounce pass",
         {},
         FIELD(bounceStrength)},
        {"bounce.samples",
         K::Int,
         1,
         64,
         "",
         "Directions searched for senders per pixel",
         {},
         FIELD(bounceSamples)},
        {"bounce.steps", K::Int, 1, 64, "", "Fixed steps along each direction", {}, FIELD(bounceSteps)},
        {"bounce.radius", K::Float, 0.01, 1e5, "Å", "How far senders are searched", {}, FIELD(bounceRadius)},
        {"blur.occlusion_radius",
         K::Int,
         0,
         32,
         "px",
         "Bilateral blur of the occlusion; 0 disables",
         {},
         FIELD(occlusionBlurRadius)},
        {"blur.bounce_radius",
         K::Int,
         0,
         32,
         "px",
         "Bilateral blur of the bounce; 0 disables",
         {},
         FIELD(bounceBlurRadius)},
        {"blur.shadow_radius",
         K::Int,
         0,
         32,
         "px",
         "Bilateral blur of the shadow (soft shadows); 0 disables",
         {},
         FIELD(shadowBlurRadius)},
        {"blur.depth_sigma",
         K::Float,
         1e-4,
         1,
         "",
         "Relative depth difference at which blur weights fall to 1/e",
         {},
         FIELD(blurDepthSigma)},
        {"blur.normal_power",
         K::Float,
         0,
         128,
         "",
         "Exponent of the normal-similarity weight",
         {},
         FIELD(blurNormalPower)},
    };
}

// The shadow march, the three-point lights and the image.
std::vector<ParamDef> shadowAndLightRows() {
    using K = ParamKind;
    return {
        {"shadow.steps",
         K::Int,
         1,
         256,
         "",
         "Depth-buffer march steps toward the key light",
         {},
         FIELD(shadowSteps)},
        {"shadow.max_distance",
         K::Float,
         0.01,
         1e6,
         "Å",
         "Length of the shadow march",
         {},
         FIELD(shadowMaxDistance)},
        {"shadow.thickness",
         K::Float,
         0.01,
         1e6,
         "Å",
         "Assumed thickness of depth-buffer surfaces",
         {},
         FIELD(shadowThickness)},
        {"shadow.strength",
         K::Float,
         0,
         1,
         "",
         "How much a blocked key light darkens; 0 disables shadows",
         {},
         FIELD(shadowStrength)},
        {"light.key.direction",
         K::Direction,
         -1,
         1,
         "view space",
         "Toward the key light (the only shadowed one)",
         {},
         FIELD(key.direction)},
        {"light.key.color", K::Color, 0, 16, "linear RGB", "Key light colour", {}, FIELD(key.color)},
        {"light.key.intensity",
         K::Float,
         0,
         64,
         "",
         "Key light intensity; 0 also disables shadows",
         {},
         FIELD(key.intensity)},
        {"light.fill.direction",
         K::Direction,
         -1,
         1,
         "view space",
         "Toward the fill light",
         {},
         FIELD(fill.direction)},
        {"light.fill.color", K::Color, 0, 16, "linear RGB", "Fill light colour", {}, FIELD(fill.color)},
        {"light.fill.intensity", K::Float, 0, 64, "", "Fill light intensity", {}, FIELD(fill.intensity)},
        {"light.back.direction",
         K::Direction,
         -1,
         1,
         "view space",
         "Toward the back (rim) light",
         {},
         FIELD(back.direction)},
        {"light.back.color", K::Color, 0, 16, "linear RGB", "Back light colour", {}, FIELD(back.color)},
        {"light.back.intensity", K::Float, 0, 64, "", "Back light intensity", {}, FIELD(back.intensity)},
        {"image.exposure", K::Float, -16, 16, "stops", "Exposure before tone mapping", {}, FIELD(exposure)},
        {"image.tone_mapping", K::Enum, 0, 0, "", "Tone curve", namesOf<ToneMapping>(), FIELD(toneMapping)},
        {"image.background", K::Color, 0, 16, "linear RGB", "Background colour", {}, FIELD(backgroundColor)},
        {"image.antialias",
         K::Bool,
         0,
         1,
         "",
         "Progressive refinement (a resting view, render --refine) also moves the pixel grid by "
         "subpixel offsets and filters the accumulated image: smooth edges, no moire",
         {},
         FIELD(antialias)},
        {"image.transparent",
         K::Bool,
         0,
         1,
         "",
         "Written images get an alpha channel from each pixel's coverage (straight colour; "
         "antialiased edges partly transparent) instead of the background colour",
         {},
         FIELD(transparent)},
    };
}

} // namespace

std::vector<ParamDef> parameterRows() {
    std::vector<ParamDef> rows;
    for (auto group : {viewRows, occlusionRows, bounceAndBlurRows, shadowAndLightRows}) {
        std::vector<ParamDef> g = group();
        rows.insert(rows.end(), std::make_move_iterator(g.begin()), std::make_move_iterator(g.end()));
    }
    return rows;
}
#undef FIELD

} // namespace semshade
