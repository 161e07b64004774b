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
    /* Subpixel offset of every pixel's sample from the pixel centre, in pixels (x right, y down),
     * in [-0.5, 0.5): progressive refinement's antialiasing moves the whole grid per frame.
     * 0 in a plain frame, where adding it is exact and the images stay bit-identical. */
    ss_float jitterX, jitterY;
    ss_float pad[3];
} SemshadeView;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeView) == 48, "View layout");

/* The one projection, as macros so that the kernels' lane vectors (floatL), host floats and
 * the reference tracer's doubles all expand the same expression; T is the scalar type of the
 * arithmetic. The kernels' images depend on these exact operation orders: change them only
 * with the baseline images re-made.
 *
 * Screen coordinate u of pixel x's sample (v of row y), in view units at depth 1 (Å for ortho):
 * a perspective ray has direction (u, v, 1), an orthographic one starts at (u, v, 0). The
 * sample sits at x + 0.5 + jx (the view's jitterX; y + 0.5 + jy from the top). x is an integer
 * value, so with jx = 0 the sum is exact and the result what it was before jitter existed. */
#define SEMSHADE_PIXEL_U(T, x, width, sx, jx) (((((x) + (jx)) + (T)0.5) * ((T)2 / (T)(width)) - (T)1) * (sx))
#define SEMSHADE_PIXEL_V(T, y, height, sy, jy)                                                               \
    (((T)1 - (((y) + (jy)) + (T)0.5) * ((T)2 / (T)(height))) * (sy))
/* Pixel coordinates of view-space (x, y) at inverse depth iz (1/z perspective, 1 orthographic)
 * on the jittered grid: pixel k's cell is [k, k + 1) with its sample at k + 0.5, so callers
 * floor them to index a pixel. halfW = W/2 and kx = halfW / sx (halfH, ky likewise) are
 * hoisted out of the caller's loop; jx, jy as above (subtracting 0 is exact). */
#define SEMSHADE_SCREEN_X(halfW, kx, x, iz, jx) (((halfW) + (x) * (iz) * (kx)) - (jx))
#define SEMSHADE_SCREEN_Y(halfH, ky, y, iz, jy) (((halfH) - (y) * (iz) * (ky)) - (jy))

/* The same on one float, for host code and tests. Points at or behind the eye map far
 * outside the image. */
static inline ss_float semshade_pixel_u(const SemshadeView* v, ss_float x) {
    return SEMSHADE_PIXEL_U(ss_float, x, v->width, v->sx, v->jitterX);
}
static inline ss_float semshade_pixel_v(const SemshadeView* v, ss_float y) {
    return SEMSHADE_PIXEL_V(ss_float, y, v->height, v->sy, v->jitterY);
}
static inline ss_float semshade_inverse_depth(const SemshadeView* v, ss_float z) {
    return v->orthographic ? 1.0f : 1.0f / (z > 1e-6f ? z : 1e-6f);
}
static inline ss_float semshade_project_x(const SemshadeView* v, ss_float x, ss_float z) {
    const ss_float halfW = 0.5f * (ss_float)v->width;
    return SEMSHADE_SCREEN_X(halfW, halfW / v->sx, x, semshade_inverse_depth(v, z), v->jitterX);
}
static inline ss_float semshade_project_y(const SemshadeView* v, ss_float y, ss_float z) {
    const ss_float halfH = 0.5f * (ss_float)v->height;
    return SEMSHADE_SCREEN_Y(halfH, halfH / v->sy, y, semshade_inverse_depth(v, z), v->jitterY);
}

#endif
