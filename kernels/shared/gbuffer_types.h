/* G-buffer pass data shared by host and device: layouts are explicit (no float3, which is
 * 16 bytes in OpenCL C) and checked by size on the host. */
#ifndef SEMSHADE_GBUFFER_TYPES_H
#define SEMSHADE_GBUFFER_TYPES_H

#include "shared/cl_compat.h"
#include "shared/view.h"

/* Screen tiles are TILE×TILE pixels; buffers are padded to whole tiles, so every row of a
 * tile is a full LANES-wide vector store. */
#define SEMSHADE_TILE 16
/* One work-item transforms and bins a chunk of up to this many atoms of one instance: one
 * float16 vector on CPUs. Chunks feed dense sphere slots, so no slot is left idle. */
#define SEMSHADE_CHUNK 16
/* Background pixels carry this id (instance and atom); depth 0, normal and position 0. */
#define SEMSHADE_BACKGROUND 0xffffffffu

/* A visible instance, transformed on the host in double precision into camera space:
 * view = rot * local + trans. */
typedef struct {
    ss_float rot[9]; /* row-major 3×3 */
    ss_float trans[3];
    ss_uint atomOffset; /* first sphere of its level of detail in the packed sphere array */
    ss_uint instanceId; /* index into Scene::instances */
    ss_uint color;      /* 0xAABBGGRR; alpha 0 → per-atom colours */
    ss_uint firstSlot;  /* sphere slot of its atom 0; its atoms' slots follow densely */
} SemshadeVisibleInstance;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeVisibleInstance) == 64, "VisibleInstance layout");

/* Up to SEMSHADE_CHUNK consecutive atoms of one visible instance. */
typedef struct {
    ss_uint visible;   /* index into the visible-instance array */
    ss_uint firstAtom; /* first atom within the template */
    ss_uint count;     /* atoms in this chunk, 1..SEMSHADE_CHUNK */
    ss_uint firstSlot; /* sphere slot of its first atom; slots are dense across chunks */
} SemshadeChunk;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeChunk) == 16, "Chunk layout");

/* Where one chunk went: the tiles its spheres' rectangles span (a box, in raster order) in
 * the depth slice of its nearest sphere. Counting takes a place in each tile's bin and keeps
 * the first SEMSHADE_BIN_LIST of them here; tiles past those are counted apart, in the bins'
 * overflow counters. */
#define SEMSHADE_BIN_LIST 8
typedef struct {
    ss_uint offset[SEMSHADE_BIN_LIST]; /* place within the bin of the k-th tile */
    ss_uint tilesX;                    /* tx0 | tx1 << 16 */
    ss_uint tilesY;                    /* ty0 | ty1 << 16 */
    ss_uint slice;
    ss_uint size; /* tiles in the box; 0: nothing on screen */
} SemshadeBinList;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeBinList) == 48, "BinList layout");

typedef struct {
    SemshadeView view; /* image size, pitch = tilesX * TILE, projection; view.nearZ clips hits */
    ss_uint tilesX, tilesY;
    ss_uint slices;      /* depth slices per tile for front-to-back early-out */
    ss_uint sphereSlots; /* visible atoms: one dense slot each */
    ss_float sliceZ0;    /* near depth of slice 0 */
    ss_float sliceDepth; /* depth extent of one slice */
    ss_float invSliceDepth;
    ss_uint chunks; /* work-items of the transform and fill kernels */
    /* Multiscale colours at the atom level: weight w of each atom's Oklab scale s on its
     * instance's colour (factor 1 + w (s - 1)); 0 leaves every colour as it is. */
    ss_float atomShadeWeight;
    ss_uint pad[3];
} SemshadeGBufferParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeGBufferParams) == 96, "GBufferParams layout");

#endif
