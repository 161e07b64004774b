/* The view every screen-space pass shares: how a pixel maps to a view-space ray and back.
 * View space: x right, y up, z forward (linear depth). Perspective rays start at the eye
 * with direction (u, v, 1), so a surface at depth z sits at (u z, v z, z); orthographic rays
 * start at (u, v, 0). Host tests include this header too. */
#ifndef SEMSHADE_VIEW_H
#define SEMSHADE_VIEW_H

#include "shared/cl_compat.h"

typedef struct {
    ss_uint width, height;
    ss_uint pitch;        /* padded row length of every frame buffer */
    ss_uint orthographic; /* 0 perspective, 1 orthographic */
    ss_float sx, sy;      /* half extents: tanHalfFovY·aspect, tanHalfFovY (or ortho half size) */
    ss_float nearZ;
    ss_float pad;
} SemshadeView;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeView) == 32, "View layout");

/* Screen coordinate u of pixel-centre x (v of row y), in view units at depth 1 (or Å for ortho). */
static inline ss_float semshade_pixel_u(const SemshadeView* v, ss_float x) {
    return ((x + 0.5f) * (2.0f / (ss_float)v->width) - 1.0f) * v->sx;
}
static inline ss_float semshade_pixel_v(const SemshadeView* v, ss_float y) {
    return (1.0f - (y + 0.5f) * (2.0f / (ss_float)v->height)) * v->sy;
}
/* Continuous pixel coordinates (pixel centres at k + 0.5) of a view-space point; callers
 * floor them to index a pixel. Points at or behind the eye map far outside the image. */
static inline ss_float semshade_project_x(const SemshadeView* v, ss_float x, ss_float z) {
    const ss_float u = v->orthographic ? x : x / (z > 1e-6f ? z : 1e-6f);
    return (u / v->sx + 1.0f) * 0.5f * (ss_float)v->width;
}
static inline ss_float semshade_project_y(const SemshadeView* v, ss_float y, ss_float z) {
    const ss_float w = v->orthographic ? y : y / (z > 1e-6f ? z : 1e-6f);
    return (1.0f - w / v->sy) * 0.5f * (ss_float)v->height;
}

#endif
