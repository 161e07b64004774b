/* Region ids: full 32-bit ids for AOVs, and the 16-bit form packed beside depth for the
 * per-sample semantic test. Ids below 0x10000 pack exactly (compartment levels, and the
 * molecule level of scenes with < 65535 instances); larger ids are hashed to 16 bits, so two
 * different neighbouring regions compare equal with probability ~1/65535. 0 is reserved:
 * "never occludes" (background, or casts-occlusion off). */
#ifndef SEMSHADE_REGIONS_H
#define SEMSHADE_REGIONS_H

#include "shared/cl_compat.h"

/* Full id of atom `atom` of instance `instance` at the atom level (plain SSDO): a hash,
 * never 0. */
static inline ss_uint semshade_atom_region(ss_uint instance, ss_uint atom) {
    ss_uint h = instance * 0x9e3779b1u ^ (atom + 0x7f4a7c15u) * 0x85ebca77u;
    h ^= h >> 15;
    h *= 0x2c1b3c6du;
    h ^= h >> 12;
    return h | 1u;
}

/* Full id of residue `residue` (its index within the instance's template) of instance
 * `instance` at the residue level: the atom hash of a salted index, so a residue's id never
 * equals an atom's of the same number. */
static inline ss_uint semshade_residue_region(ss_uint instance, ss_uint residue) {
    return semshade_atom_region(instance, residue ^ 0x5bd1e995u);
}

static inline ss_uint semshade_pack_region(ss_uint full) {
    if (full < 0x10000u) return full;
    ss_uint h = full * 0x45d9f3bu;
    h ^= h >> 16;
    h &= 0xffffu;
    return h != 0u ? h : 1u;
}

#endif
