/* Depth cueing: the fraction of each surface pixel's colour that the composite replaces by the
 * background colour, from its linear view depth (curves in shared/outline_types.h). The
 * background itself gets none. One work-item per pixel. */
#include "shared/gbuffer_types.h"
#include "shared/outline_types.h"

__kernel void fog(const SemshadeFogParams P, __global const float* depth, __global const uint* instanceId,
                  __global float* fog) {
    const uint i = get_global_id(0);
    const float z = depth[i];
    const float amount = SEMSHADE_FOG_AMOUNT(P.mode, z, P.start, P.invRange, P.strength, exp);
    fog[i] = instanceId[i] == SEMSHADE_BACKGROUND ? 0.0f : amount;
}
