/* Lane-generic vector types for the hot kernels (OpenCL C only). One work-item shades
 * SEMSHADE_LANES consecutive pixels of a row: 16 on CPU devices, where explicit float16 is
 * what PoCL turns into AVX-512, and 1 on GPUs, where it is plain per-pixel code. */
#ifndef SEMSHADE_LANES_H
#define SEMSHADE_LANES_H

#ifndef SEMSHADE_LANES
#define SEMSHADE_LANES 1
#endif

#if SEMSHADE_LANES == 16
typedef float16 floatL;
typedef int16 intL;
typedef uint16 uintL;
#define LANE_IOTA ((floatL)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#define LANE_ANY(c) any(c)
#define LANE_ALL(c) all(c)
#define LOAD_L(offset, p) vload16((offset) / 16, (p))
#define STORE_L(v, offset, p) vstore16((v), (offset) / 16, (p))
#define CONVERT_INTL convert_int16
#define AS_UINTL as_uint16
#define AS_INTL as_int16
#define AS_FLOATL as_float16
#elif SEMSHADE_LANES == 1
typedef float floatL;
typedef int intL;
typedef uint uintL;
#define LANE_IOTA 0.0f
#define LANE_ANY(c) (c)
#define LANE_ALL(c) (c)
#define LOAD_L(offset, p) ((p)[offset])
#define STORE_L(v, offset, p) ((p)[offset] = (v))
#define CONVERT_INTL convert_int
#define AS_UINTL as_uint
#define AS_INTL as_int
#define AS_FLOATL as_float
#else
#error "SEMSHADE_LANES must be 1 or 16"
#endif

/* A lane mask from a comparison: -1 (all bits) where true for vectors, 1 for scalars.
 * LANE_SEL(a, b, m) picks b where m is true, in both cases. */
#if SEMSHADE_LANES == 1
#define LANE_SEL(a, b, m) ((m) ? (b) : (a))
#else
#define LANE_SEL(a, b, m) select((a), (b), (m))
#endif

#endif
