/* Label regions (the paper's ⊗4, ⊗5): each pixel's region at semantic levels k and k+1,
 * from per-instance tables the host builds for the current camera distance, packed beside
 * the depth so the occlusion and bounce kernels get depth and both regions in one gather (the
 * shadow march reads the depth plane and the full regionK/regionK1 ids instead). At the
 * residue level (structure files) the region is the atom's residue: residueOfAtom holds every
 * template's per-atom residue index, at residueBase[instance] for the instance's template. */
#include "shared/frame_layout.h"
#include "shared/gbuffer_types.h"
#include "shared/regions.h"
#include "shared/schema.h"

__kernel void label_regions(__global const float* depth, __global const uint* instanceId,
                            __global const uint* atomId, __global const uint* instanceRegionK,
                            __global const uint* instanceRegionK1, __global const uint* instanceFlags,
                            __global uint2* depthRegion, __global uint* flags, __global uint* regionK,
                            __global uint* regionK1, __global const uint* residueBase,
                            __global const uint* residueOfAtom) {
    const size_t i = get_global_id(0);
    const uint inst = instanceId[i];
    if (inst == SEMSHADE_BACKGROUND) {
        depthRegion[i] = (uint2)(SEMSHADE_FAR_DEPTH_BITS, SEMSHADE_REGION_NONE);
        flags[i] = 0u;
        regionK[i] = SEMSHADE_REGION_NONE;
        regionK1[i] = SEMSHADE_REGION_NONE;
        return;
    }
    uint rk = instanceRegionK[inst], rk1 = instanceRegionK1[inst];
    if (rk == SEMSHADE_ATOM_LEVEL) rk = semshade_atom_region(inst, atomId[i]);
    if (rk1 == SEMSHADE_ATOM_LEVEL) rk1 = semshade_atom_region(inst, atomId[i]);
    if (rk == SEMSHADE_RESIDUE_LEVEL || rk1 == SEMSHADE_RESIDUE_LEVEL) {
        const uint residue = semshade_residue_region(inst, residueOfAtom[residueBase[inst] + atomId[i]]);
        if (rk == SEMSHADE_RESIDUE_LEVEL) rk = residue;
        if (rk1 == SEMSHADE_RESIDUE_LEVEL) rk1 = residue;
    }
    const uint f = instanceFlags[inst];
    const uint packed = (f & SEMSHADE_FLAG_CASTS_OCCLUSION)
                            ? semshade_pack_region(rk) | (semshade_pack_region(rk1) << 16)
                            : SEMSHADE_REGION_NONE;
    depthRegion[i] = (uint2)(as_uint(depth[i]), packed);
    flags[i] = f;
    regionK[i] = rk;
    regionK1[i] = rk1;
}
