/* The one list of every name and constant that host and kernels share: shading modes, tone
 * maps, quality levels, region flags and the atom level. Each list is an X-macro; C++
 * (core/preset/Schema.hpp) expands it into scoped enums, name tables and static_asserts, and
 * this header expands it into the kernels' SEMSHADE_* constants, so a new entry is one line
 * here. Included by OpenCL C and C++ alike. */
#ifndef SEMSHADE_SCHEMA_H
#define SEMSHADE_SCHEMA_H

#include "shared/cl_compat.h"

/* Unsigned on the host (as the kernels' uint parameters they are compared with); OpenCL C's
 * enumeration constants are int, which converts to the same bits wherever it meets a uint. */
#ifdef __OPENCL_VERSION__
#define SEMSHADE_CONSTANTS enum
#else
#define SEMSHADE_CONSTANTS enum : ss_uint
#endif

/* Shading modes, in enum order: X(Enumerator, KERNEL_SUFFIX, "preset name", "help"). */
#define SEMSHADE_SHADING_MODES(X)                                                                            \
    X(Semantic, SEMANTIC, "semantic", "hierarchy-aware SSDO")                                                \
    X(Ssdo, SSDO, "ssdo", "same without the region test")                                                    \
    X(Ssao, SSAO, "ssao", "scalar AO multiplied onto the lighting")                                          \
    X(Flat, FLAT, "flat", "no occlusion or shadows")

/* Tone curves, in enum order: X(Enumerator, KERNEL_SUFFIX, "preset name"). */
#define SEMSHADE_TONE_MAPS(X)                                                                                \
    X(Aces, ACES, "aces")                                                                                    \
    X(Reinhard, REINHARD, "reinhard")                                                                        \
    X(Linear, LINEAR, "linear")

/* Colour schemes (host only: core/scene/ColorSchemes.cpp), in enum order:
 * X(Enumerator, "preset name", "help"). `scene` keeps the colours the scene carries. */
#define SEMSHADE_COLOR_SCHEMES(X)                                                                            \
    X(Scene, "scene", "the scene's own colours (structure files: by chain)")                                 \
    X(Hierarchy, "hierarchy", "a Goodsell-like pastel per compartment")                                      \
    X(Chain, "chain", "a colour-blind-safe colour per molecule template (a structure file's chain)")         \
    X(Entity, "entity", "a colour-blind-safe colour per depth-1 compartment (a structure file's entity)")    \
    X(Element, "element", "CPK/Jmol colours by element")                                                     \
    X(Residue, "residue", "by residue class (hydrophobic, polar, acidic, basic, purine, pyrimidine, water)") \
    X(Uniform, "uniform", "every atom color.uniform (--color)")                                              \
    X(Multiscale, "multiscale",                                                                              \
      "Chameleon: hue from the coarse level, lightness and chroma split among the children as you zoom")

/* Quality levels (host only), in enum order, with what applyQuality sets:
 * X(Enumerator, "name", samples, bounceSamples, shadowSteps, occlusionBlur, bounceBlur, shadowBlur).
 * Chosen from `semshade bench accuracy` at 640x360 on the idle machine (README "Accuracy"):
 * each level is a point of the measured image-error-vs-time front of the HIV views. At 8
 * samples per radius the occlusion blur is the cheapest knob (low: blur 2); past medium,
 * shadow march steps lower the image error more per millisecond than samples do (high: 128
 * steps); 64 samples cost 1.4x 32 for 0.3 % less error, so ultra stops at 32. */
#define SEMSHADE_QUALITY_LEVELS(X)                                                                           \
    X(Low, "low", 8, 4, 32, 2, 4, 2)                                                                         \
    X(Medium, "medium", 8, 4, 32, 4, 4, 2)                                                                   \
    X(High, "high", 16, 8, 128, 4, 4, 2)                                                                     \
    X(Ultra, "ultra", 32, 16, 128, 4, 4, 2)

/* Per-compartment flags, in preset and UI order: X(Enumerator, KERNEL_SUFFIX, field of
 * RegionFlagOverrides, "preset key", "UI label", "column label", bit). VISIBLE is host only:
 * GBufferPass draws no instance of a compartment without it, so it is never in a pixel's flags.
 * OUTLINE: the outline pass draws this region's silhouette and creases (kernels/outline.cl). */
#define SEMSHADE_REGION_FLAGS(X)                                                                             \
    X(CastsOcclusion, CASTS_OCCLUSION, castsOcclusion, "casts_occlusion", "casts occlusion", "CO", 8u)       \
    X(ReceivesOcclusion, RECEIVES_OCCLUSION, receivesOcclusion, "receives_occlusion", "receives occlusion",  \
      "RO", 1u)                                                                                              \
    X(CastsShadow, CASTS_SHADOW, castsShadow, "casts_shadow", "casts shadow", "CS", 4u)                      \
    X(ReceivesShadow, RECEIVES_SHADOW, receivesShadow, "receives_shadow", "receives shadow", "RS", 2u)       \
    X(Visible, VISIBLE, visible, "visible", "visible", "V", 16u)                                             \
    X(Outline, OUTLINE, outline, "outline", "outline", "OL", 32u)

#define SEMSHADE_X_MODE_CONSTANT(e, K, name, help) SEMSHADE_MODE_##K,
SEMSHADE_CONSTANTS{SEMSHADE_SHADING_MODES(SEMSHADE_X_MODE_CONSTANT)};
#undef SEMSHADE_X_MODE_CONSTANT

#define SEMSHADE_X_TONE_CONSTANT(e, K, name) SEMSHADE_TONE_##K,
SEMSHADE_CONSTANTS{SEMSHADE_TONE_MAPS(SEMSHADE_X_TONE_CONSTANT)};
#undef SEMSHADE_X_TONE_CONSTANT

#define SEMSHADE_X_FLAG_CONSTANT(e, K, field, key, label, column, bit) SEMSHADE_FLAG_##K = bit,
SEMSHADE_CONSTANTS{SEMSHADE_REGION_FLAGS(SEMSHADE_X_FLAG_CONSTANT)};
#undef SEMSHADE_X_FLAG_CONSTANT

/* Every flag set: what a root compartment inherits. */
#define SEMSHADE_X_FLAG_OR(e, K, field, key, label, column, bit) | bit
SEMSHADE_CONSTANTS{SEMSHADE_ALL_REGION_FLAGS = 0u SEMSHADE_REGION_FLAGS(SEMSHADE_X_FLAG_OR)};
#undef SEMSHADE_X_FLAG_OR

/* Depth cueing (fog) curves, in enum order: X(Enumerator, KERNEL_SUFFIX, "preset name"). */
#define SEMSHADE_FOG_MODES(X)                                                                                \
    X(Off, OFF, "off")                                                                                       \
    X(Linear, LINEAR, "linear")                                                                              \
    X(Exponential, EXPONENTIAL, "exponential")

/* What fog.start and fog.end measure (host only): X(Enumerator, "preset name"). */
#define SEMSHADE_FOG_UNITS(X)                                                                                \
    X(Scene, "scene")                                                                                        \
    X(Angstrom, "angstrom")

#define SEMSHADE_X_FOG_CONSTANT(e, K, name) SEMSHADE_FOG_##K,
SEMSHADE_CONSTANTS{SEMSHADE_FOG_MODES(SEMSHADE_X_FOG_CONSTANT)};
#undef SEMSHADE_X_FOG_CONSTANT

/* Scene-spec parameters (host only: core/scene/BuiltinScenes.cpp), per kind of scene, in the
 * order `--scene` help lists them: X(SceneRequest kind, "key", "value name", min, max, "help"); the value
 * name is what help shows after key= ("F", "N"). The kinds' order is the help's: built-in scenes, scene
 * files, structure files. */
#define SEMSHADE_SCENE_PARAMS(X)                                                                             \
    X(Hiv, "scale", "F", 0.2, 2.0, "size relative to the paper's virion")                                    \
    X(Hiv, "seed", "N", 0, 4294967295.0, "packing seed")                                                     \
    X(Hiv, "cut", "0|1", 0, 1, "cut-away front half (default 1)")                                            \
    X(Hiv, "plasma_atom_volume", "V", 10, 5000,                                                              \
      "Å³ per plasma sphere (default 300; 20 gives heavy-atom plasma)")                                      \
    X(Sphere, "radius", "R", 1e-3, 1e6, "radius in Å")                                                       \
    X(Spheres, "atoms", "N", 1, 50000000, "atom count")                                                      \
    X(Spheres, "seed", "N", 0, 4294967295.0, "placement seed")                                               \
    X(SceneFile, "partial", "1", 0, 1, "a cellPACK recipe keeps the molecules that fit")                     \
    X(Structure, "model", "N", 1, 1000000, "the N-th model (1-based; default 1)")                            \
    X(Structure, "assembly", "N", 0, 1000000,                                                                \
      "expand biological assembly N (0: asymmetric unit, the default)")

/* The region "level" the host passes for the atom level: the kernel then hashes instance and
 * atom into a region of its own per atom (shared/regions.h). */
#define SEMSHADE_ATOM_LEVEL 0xffffffffu
/* The region "level" the host passes for the residue level of structure files: the kernel
 * hashes instance and the atom's residue (a per-atom table beside the atoms) instead. */
#define SEMSHADE_RESIDUE_LEVEL 0xfffffffeu

#endif
