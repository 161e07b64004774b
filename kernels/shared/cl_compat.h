/* Lets the kernels/shared headers compile as OpenCL C and as host C++ alike: fixed-width
 * types under one spelling, and a static-assert that vanishes in OpenCL C. */
#ifndef SEMSHADE_CL_COMPAT_H
#define SEMSHADE_CL_COMPAT_H

#ifdef __OPENCL_VERSION__
typedef uint ss_uint;
typedef int ss_int;
typedef float ss_float;
#define SEMSHADE_STATIC_ASSERT(cond, msg)
#else
#include <cstdint>
typedef uint32_t ss_uint;
typedef int32_t ss_int;
typedef float ss_float;
#define SEMSHADE_STATIC_ASSERT(cond, msg) static_assert(cond, msg)
#endif

#endif
