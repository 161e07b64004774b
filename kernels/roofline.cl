/* Machine roofline micro-kernels, measured in the same run as the benchmarks they scale:
 * streaming copy bandwidth and FP32 FMA throughput with independent float16 chains. */

__kernel void roofline_copy(__global const float16* src, __global float16* dst) {
    const size_t i = get_global_id(0);
    dst[i] = src[i];
}

/* 8 independent chains × 16 lanes × `iterations` FMAs, 2 flops each. */
__kernel void roofline_fma(__global float* out, const int iterations) {
    const float s = (float)get_global_id(0) * 1e-7f;
    float16 a0 = (float16)(s), a1 = a0 + 1.0f, a2 = a0 + 2.0f, a3 = a0 + 3.0f;
    float16 a4 = a0 + 4.0f, a5 = a0 + 5.0f, a6 = a0 + 6.0f, a7 = a0 + 7.0f;
    const float16 m = (float16)(0.999999f), c = (float16)(1e-6f);
    for (int i = 0; i < iterations; ++i) {
        a0 = fma(a0, m, c);
        a1 = fma(a1, m, c);
        a2 = fma(a2, m, c);
        a3 = fma(a3, m, c);
        a4 = fma(a4, m, c);
        a5 = fma(a5, m, c);
        a6 = fma(a6, m, c);
        a7 = fma(a7, m, c);
    }
    const float16 sum = ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7));
    out[get_global_id(0)] = sum.s0 + sum.s7 + sum.sf;
}
