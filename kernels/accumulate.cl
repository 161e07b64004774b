/* Progressive refinement (the paper's future work): running means of the raw effect buffers
 * over frames 0..n-1, each frame rendered with its own sample rotation (frameIndex n), so the
 * blurs and the composite read an estimate that converges while the camera rests.
 *
 * `weight` is 1 / (n + 1) for frame n: mean_{n+1} = mean_n + (x − mean_n) · weight (frame 0
 * copies, whatever the buffer held). accumulate_welford also keeps Welford's sum of squared
 * deviations M2 of one plane, from which the host estimates the standard error of the mean
 * (s² / n with s² = M2 / (n − 1)) as its convergence criterion. One work-item per float;
 * `offset` selects a plane of a multi-plane buffer. */

__kernel void accumulate_mean(__global float* mean, __global const float* frame, const uint offset,
                              const float weight, const uint first) {
    const size_t i = offset + get_global_id(0);
    const float x = frame[i];
    mean[i] = first ? x : mean[i] + (x - mean[i]) * weight;
}

__kernel void accumulate_welford(__global float* mean, __global float* m2, __global const float* frame,
                                 const uint offset, const float weight, const uint first) {
    const size_t j = get_global_id(0);
    const size_t i = offset + j;
    const float x = frame[i];
    if (first) {
        mean[i] = x;
        m2[j] = 0.0f;
        return;
    }
    const float old = mean[i];
    const float m = old + (x - old) * weight;
    mean[i] = m;
    m2[j] += (x - old) * (x - m);
}
