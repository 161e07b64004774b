// The shared schema and view (kernels/shared/schema.h, view.h): the projection the kernels
// expand on lane vectors agrees with the host's scalar one and with a double-precision
// pinhole model on random points; names, flag bits and the parameter table's typed fields
// are what the presets and kernels expect.
#include "TestDevice.hpp"
#include "preset/ParameterTable.hpp"
#include "preset/Schema.hpp"
#include "shared/view.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <set>
#include <vector>

namespace semshade {
namespace {

// Projects points and maps pixel coordinates to screen coordinates with the shared macros,
// on SEMSHADE_LANES points per work-item as the shading kernels do.
const char* kProjectKernel = R"CL(
#include "shared/lanes.h"
#include "shared/view.h"
__kernel void project_points(const SemshadeView V, const uint n, __global const float* p, __global float* out) {
    const uint o = (uint)get_global_id(0) * SEMSHADE_LANES;
    const floatL x = LOAD_L(o, p), y = LOAD_L(o + n, p), z = LOAD_L(o + 2 * n, p);
    const float W = (float)V.width, H = (float)V.height;
    const float halfW = 0.5f * W, halfH = 0.5f * H, kx = halfW / V.sx, ky = halfH / V.sy;
    const floatL iz = V.orthographic ? (floatL)(1.0f) : 1.0f / fmax(z, 1e-6f);
    STORE_L(SEMSHADE_SCREEN_X(halfW, kx, x, iz, V.jitterX), o, out);
    STORE_L(SEMSHADE_SCREEN_Y(halfH, ky, y, iz, V.jitterY), o + n, out);
    STORE_L(SEMSHADE_PIXEL_U(float, x, V.width, V.sx, V.jitterX), o + 2 * n, out);
    STORE_L(SEMSHADE_PIXEL_V(float, y, V.height, V.sy, V.jitterY), o + 3 * n, out);
}
)CL";

struct Projected {
    std::vector<float> fx, fy, u, v;
};

Projected projectOnDevice(int lanes, const SemshadeView& view, const std::vector<float>& planar, uint32_t n) {
    cl::SourceSet sources;
    sources.set("kernels/project_test.cl", kProjectKernel);
    cl::Context ctx(test::deviceInfo(), sources, lanes);
    cl_kernel k = ctx.kernel("project_test.cl", "project_points");
    cl::Buffer in = ctx.createBuffer(planar.size() * sizeof(float));
    cl::Buffer out = ctx.createBuffer(4 * size_t(n) * sizeof(float));
    ctx.write(in, planar);
    cl::setArgs(k, view, n, in, out);
    ctx.launch("project", k, {n / uint32_t(lanes), 1}, {1, 1}, 1);
    ctx.finish();
    const std::vector<float> r = ctx.read<float>(out, 4 * size_t(n));
    Projected p;
    p.fx.assign(r.begin(), r.begin() + n);
    p.fy.assign(r.begin() + n, r.begin() + 2 * n);
    p.u.assign(r.begin() + 2 * n, r.begin() + 3 * n);
    p.v.assign(r.begin() + 3 * n, r.end());
    return p;
}

SemshadeView makeTestView(bool orthographic) {
    SemshadeView v{};
    v.width = 320;
    v.height = 180;
    v.pitch = 320;
    v.orthographic = orthographic ? 1u : 0u;
    v.sy = orthographic ? 150.0f : float(std::tan(0.5 * 40.0 * M_PI / 180.0));
    v.sx = float(double(v.sy) * 320.0 / 180.0);
    v.nearZ = orthographic ? 0.0f : 0.1f;
    return v;
}

// |a - b| within a few float roundings of the magnitudes involved.
void expectClose(double a, double b, double scale, const char* what, uint32_t i) {
    EXPECT_NEAR(a, b, 8.0 * 1.2e-7 * scale) << what << " of point " << i;
}

void checkProjections(bool orthographic) {
    const SemshadeView view = makeTestView(orthographic);
    const uint32_t n = 4096; // a multiple of both lane widths
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth(0.5f, 500.0f);
    std::vector<float> planar(3 * size_t(n));
    for (uint32_t i = 0; i < n; ++i) {
        const float z = depth(rng);
        // Inside the view and up to half an image beyond it on each side.
        const float reach = orthographic ? 1.5f : 1.5f * z;
        planar[i] = unit(rng) * view.sx * reach;
        planar[n + i] = unit(rng) * view.sy * reach;
        planar[2 * n + i] = z;
    }
    for (const int lanes : {16, 1}) {
        SCOPED_TRACE("lanes " + std::to_string(lanes));
        const Projected dev = projectOnDevice(lanes, view, planar, n);
        for (uint32_t i = 0; i < n; ++i) {
            const float x = planar[i], y = planar[n + i], z = planar[2 * n + i];
            const float hx = semshade_project_x(&view, x, z), hy = semshade_project_y(&view, y, z);
            // The pinhole model in double: ((x / z) / sx + 1) · W / 2, y flipped.
            const double iz = orthographic ? 1.0 : 1.0 / z;
            const double tx = (double(x) * iz / view.sx + 1.0) * 0.5 * view.width;
            const double ty = (1.0 - double(y) * iz / view.sy) * 0.5 * view.height;
            const double scaleX = 1.0 + std::abs(tx) + 0.5 * view.width;
            const double scaleY = 1.0 + std::abs(ty) + 0.5 * view.height;
            expectClose(dev.fx[i], hx, scaleX, "kernel vs host x", i);
            expectClose(dev.fy[i], hy, scaleY, "kernel vs host y", i);
            expectClose(hx, tx, scaleX, "host vs double x", i);
            expectClose(hy, ty, scaleY, "host vs double y", i);
            // Pixel coordinate -> screen coordinate, the rays every pass starts from.
            const double tu = ((double(x) + 0.5) * (2.0 / view.width) - 1.0) * view.sx;
            const double tv = (1.0 - (double(y) + 0.5) * (2.0 / view.height)) * view.sy;
            const double su = std::abs(tu) + view.sx * (1.0 + std::abs(x) * 2.0 / view.width);
            const double sv = std::abs(tv) + view.sy * (1.0 + std::abs(y) * 2.0 / view.height);
            expectClose(dev.u[i], semshade_pixel_u(&view, x), su, "kernel vs host u", i);
            expectClose(dev.v[i], semshade_pixel_v(&view, y), sv, "kernel vs host v", i);
            expectClose(semshade_pixel_u(&view, x), tu, su, "host vs double u", i);
            expectClose(semshade_pixel_v(&view, y), tv, sv, "host vs double v", i);
        }
    }
}

TEST(View, KernelAndHostProjectionsAgreePerspective) {
    checkProjections(false);
}
TEST(View, KernelAndHostProjectionsAgreeOrthographic) {
    checkProjections(true);
}

TEST(View, PixelCentreRayProjectsBackOntoItsPixel) {
    for (const bool ortho : {false, true}) {
        const SemshadeView view = makeTestView(ortho);
        for (int y = 0; y < int(view.height); y += 7)
            for (int x = 0; x < int(view.width); x += 11) {
                const float z = 37.0f;
                const float u = semshade_pixel_u(&view, float(x)), v = semshade_pixel_v(&view, float(y));
                const float px = ortho ? u : u * z, py = ortho ? v : v * z;
                EXPECT_EQ(int(std::floor(semshade_project_x(&view, px, z))), x) << x << "," << y;
                EXPECT_EQ(int(std::floor(semshade_project_y(&view, py, z))), y) << x << "," << y;
            }
    }
}

TEST(Schema, NamesAndKernelConstantsAgree) {
    EXPECT_EQ(enumName(ShadingMode::Ssao), "ssao");
    EXPECT_EQ(enumFromName<ToneMapping>("reinhard"), ToneMapping::Reinhard);
    EXPECT_FALSE(enumFromName<Quality>("extreme").has_value());
    EXPECT_EQ(enumChoiceText<Quality>(), "{low|medium|high|ultra}");
    EXPECT_EQ(uint32_t(SEMSHADE_MODE_FLAT), 3u);
    EXPECT_EQ(uint32_t(SEMSHADE_TONE_LINEAR), 2u);
    // The flags are distinct single bits whose union is the root default.
    uint32_t all = 0;
    std::set<std::string_view> keys;
    for (const RegionFlagInfo& f : kRegionFlagInfo) {
        EXPECT_EQ(f.bit & (f.bit - 1), 0u) << f.key;
        EXPECT_EQ(all & f.bit, 0u) << f.key;
        all |= f.bit;
        keys.insert(f.key);
        EXPECT_EQ(regionFlagFromKey(f.key), f.flag);
    }
    EXPECT_EQ(all, uint32_t(SEMSHADE_ALL_REGION_FLAGS));
    EXPECT_EQ(all, 63u);
    EXPECT_EQ(keys.size(), std::size(kRegionFlagInfo));
    EXPECT_EQ(uint32_t(SEMSHADE_FLAG_CASTS_OCCLUSION), 8u); // label_regions packs regions on this bit
    EXPECT_EQ(regionFlagKeyList(),
              "casts_occlusion, receives_occlusion, casts_shadow, receives_shadow, visible, outline");
}

TEST(Schema, EveryParameterFieldHasItsKindsType) {
    for (const ParamDef& def : parameterTable()) {
        EXPECT_TRUE(def.fieldMatchesKind()) << def.name;
        Settings s;
        // A write through the typed field shows in the text read back (the field is the row's own).
        if (def.kind == ParamKind::Bool) {
            def.ref<bool>(s) = !def.read<bool>(Settings{});
            EXPECT_NE(def.get(s), def.get(Settings{})) << def.name;
        } else if (def.kind == ParamKind::Enum) {
            def.setEnumIndex(s, int(def.enumNames.size()) - 1);
            EXPECT_EQ(def.get(s), def.enumNames.back()) << def.name;
        }
    }
    const ParamDef* mode = findParameter("shading.mode");
    ASSERT_NE(mode, nullptr);
    EXPECT_EQ(mode->description,
              "semantic: hierarchy-aware SSDO; ssdo: same without the region test; "
              "ssao: scalar AO multiplied onto the lighting; flat: no occlusion or shadows");
}

} // namespace
} // namespace semshade
