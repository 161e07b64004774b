/* Formats of the buffers the shading passes exchange (all padded to pitch × whole tiles,
 * pixel (x, y) at y·pitch + x, multi-channel buffers planar with `plane` elements apart).
 *
 *  depthRegion (uint2 per pixel, written by label_regions.cl):
 *    .x  as_uint(linear depth), SEMSHADE_FAR_DEPTH_BITS on background, so background is never
 *        "closer than" a sample;
 *    .y  16-bit region of level k in the low half, of level k+1 in the high half. Region 0
 *        means "never occludes": background, or a compartment whose casts-occlusion is off.
 *        One 8-byte gather per sample gives depth and both regions (docs/ARCHITECTURE.md,
 *        "Speed on PoCL").
 *  flags (uint per pixel): SEMSHADE_FLAG_* of the pixel's compartment; 0 on background.
 *  regionK, regionK1 (uint per pixel): full region ids for AOVs and the studio's painting.
 *  occlusion (4 planes float): directional environment light R, G, B (SSDO) and scalar
 *    visibility V in [0, 1].
 *  bounce (3 planes float): one-bounce indirect light R, G, B (linear).
 *  shadow (1 plane float): fraction of the key light blocked, in [0, 1].
 *  composite (3 planes float): linear HDR result; display (uint RGBA8 sRGB) for PNG/UI. */
#ifndef SEMSHADE_FRAME_LAYOUT_H
#define SEMSHADE_FRAME_LAYOUT_H

#include "shared/cl_compat.h"
#include "shared/schema.h" /* SEMSHADE_FLAG_* */

/* as_uint(FLT_MAX): background depth inside depthRegion. */
#define SEMSHADE_FAR_DEPTH_BITS 0x7f7fffffu

#define SEMSHADE_REGION_NONE 0u

#endif
