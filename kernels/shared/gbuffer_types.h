/* G-buffer pass data shared by host and device: layouts are explicit (no float3, which is
 * 16 bytes in OpenCL C) and checked by size on the host. */
#ifndef SEMSHADE_GBUFFER_TYPES_H
#define SEMSHADE_GBUFFER_TYPES_H

#include "shared/cl_compat.h"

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
    ss_float rot[9];   /* row-major 3×3 */
    ss_float trans[3];
    ss_uint atomOffset; /* first atom of its template in the packed template atom array */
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

/* The distinct (tile, slice) bins of one chunk's entries, as counting found them: bins past
 * SEMSHADE_BIN_LIST are counted apart, per entry, in the bins' overflow counters. */
#define SEMSHADE_BIN_LIST 8
typedef struct {
    ss_uint bin[SEMSHADE_BIN_LIST];
    ss_uint offset[SEMSHADE_BIN_LIST]; /* where this chunk's entries start within the bin */
    ss_uint size;
    ss_uint pad[3];
} SemshadeBinList;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeBinList) == 80, "BinList layout");

/* A tile bin entry: a camera-space sphere with its conservative pixel rectangle, inclusive
 * and clamped to the image. The shade loop streams through these, 32 bytes each. */
typedef struct {
    ss_float x, y, z, r;
    ss_uint rectX;   /* x0 | x1 << 16 */
    ss_uint rectY;   /* y0 | y1 << 16 */
    ss_uint visible; /* index into the visible-instance array */
    ss_uint slot;    /* dense sphere index: the tie-break, and atom = slot - firstSlot */
} SemshadeSphere;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeSphere) == 32, "Sphere layout");

typedef struct {
    ss_uint width, height;   /* image size */
    ss_uint pitch;           /* padded row length = tilesX * TILE */
    ss_uint tilesX, tilesY;
    ss_uint slices;          /* depth slices per tile for front-to-back early-out */
    ss_uint sphereSlots;     /* visible atoms: one dense slot each */
    ss_uint orthographic;    /* 0 perspective, 1 orthographic */
    ss_float tanHalfFovY;    /* perspective: ray y = ndcY * tanHalfFovY */
    ss_float orthoHalfHeight;
    ss_float aspect;         /* width / height */
    ss_float nearZ;          /* hits with view z below this are clipped */
    ss_float sliceZ0;        /* near depth of slice 0 */
    ss_float sliceDepth;     /* depth extent of one slice */
    ss_float invSliceDepth;
    ss_uint chunks;          /* work-items of the transform and fill kernels */
} SemshadeGBufferParams;
SEMSHADE_STATIC_ASSERT(sizeof(SemshadeGBufferParams) == 64, "GBufferParams layout");

#endif
