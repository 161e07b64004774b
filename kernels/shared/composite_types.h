/* Composite pass parameters, shared by host and device (explicit padding, sizes checked). */
#ifndef SEMSHADE_COMPOSITE_TYPES_H
#define SEMSHADE_COMPOSITE_TYPES_H

#include "shared/cl_compat.h"
#include "shared/schema.h" /* SEMSHADE_MODE_*, SEMSHADE_TONE_* */

/* Inputs present this frame (the pass graph culls the others). */
#define SEMSHADE_HAS_OCCLUSION 1u
#define SEMSHADE_HAS_BOUNCE 2u
#define SEMSHADE_HAS_SHADOW 4u
#define SEMSHADE_HAS_FOG 8u
#define SEMSHADE_HAS_OUTLINE 16u

typedef struct {
    ss_float direction[4]; /* view space, toward the light, normalised; w unused */
    ss_float radiance[4];  /* colour × intensity, linear; w unused */
} SemshadeLight;

typedef struct {
    SemshadeLight key, fill, back;
    ss_float sky[4], ground[4]; /* environment × intensity, linear */
    ss_float background[4];     /* linear */
    ss_float exposureScale;     /* 2^exposure */
    ss_float shadowStrength;
    ss_uint mode, toneMapping;
    ss_uint inputs; /* SEMSHADE_HAS_* */
    ss_uint plane;
    ss_uint pad[2];
} SemshadeCompositeParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeLight) == 32, "Light layout");
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeCompositeParams) == 176, "CompositeParams layout");

/* Narkowicz's fit of the ACES filmic curve: maps [0, inf) to [0, 1). */
static inline ss_float semshade_tone_aces(ss_float x) {
    const ss_float y = (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
    return y < 0.0f ? 0.0f : (y > 1.0f ? 1.0f : y);
}

#endif
