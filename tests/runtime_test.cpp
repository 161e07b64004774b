// The OpenCL runtime layer: error names and checked calls, kernel build logs that name real
// files, the on-disk program cache (and that it never serves a stale binary), device
// selection errors, the scene's memory model, and camera validation.
#include "TestDevice.hpp"
#include "cl/Context.hpp"
#include "render/Camera.hpp"
#include "scene/SceneSource.hpp"

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <gtest/gtest.h>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace semshade {
namespace {

namespace fs = std::filesystem;

/// A fresh directory under the system temp dir, removed again at the end of the test.
class TempDir {
  public:
    TempDir() {
        static std::atomic<int> counter{0};
        path_ = fs::temp_directory_path() /
                ("semshade-runtime-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

/// Runs kernel `k` of `program` (one work-item writing one int) and returns the int.
int runWriteOne(cl::Context& ctx, cl_program program, const char* name) {
    cl_int err = CL_SUCCESS;
    cl::KernelHandle kernel(clCreateKernel(program, name, &err));
    SEMSHADE_CL_ERR(err, "clCreateKernel");
    cl::Buffer out = ctx.createBuffer(sizeof(int));
    cl::setArgs(kernel.get(), out);
    ctx.launch("test", kernel.get(), {1, 1}, {1, 1}, 1);
    ctx.finish();
    ctx.clearLaunches();
    return ctx.read<int>(out, 1)[0];
}

cl::SourceSet valueKernel(const std::string& headerText) {
    return cl::SourceSet(
        {{"kernels/value.cl", "#include \"shared/value.h\"\n"
                              "__kernel void write_value(__global int* out) { out[0] = VALUE; }\n"},
         {"kernels/shared/value.h", headerText}});
}

TEST(RuntimeErrors, ErrorNameOfKnownAndUnknownCodes) {
    EXPECT_EQ(cl::errorName(CL_OUT_OF_RESOURCES), "CL_OUT_OF_RESOURCES");
    EXPECT_EQ(cl::errorName(CL_INVALID_KERNEL_ARGS), "CL_INVALID_KERNEL_ARGS");
    EXPECT_EQ(cl::errorName(-9999), "CL error -9999");
}

TEST(RuntimeErrors, FailingCheckedCallNamesCallCodeAndLine) {
    cl::Context& ctx = test::device();
    int line = 0;
    try {
        cl_uint value = 0;
        // 0xdead is no cl_device_info: CL_INVALID_VALUE.
        line = __LINE__ + 1;
        SEMSHADE_CL(clGetDeviceInfo(ctx.device().device, 0xdead, sizeof value, &value, nullptr));
        FAIL() << "expected cl::Error";
    } catch (const cl::Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.code(), CL_INVALID_VALUE);
        EXPECT_NE(what.find("clGetDeviceInfo"), std::string::npos) << what;
        EXPECT_NE(what.find("CL_INVALID_VALUE"), std::string::npos) << what;
        EXPECT_NE(what.find("runtime_test.cpp:" + std::to_string(line)), std::string::npos) << what;
    }
}

TEST(RuntimeErrors, BuildFailureLogNamesRealFileAndLine) {
    cl::Context& ctx = test::device();
    TempDir dir;
    // The error sits on line 4 of broken.cl, after an include: #line must resync.
    cl::SourceSet sources({{"kernels/broken.cl", "#include \"shared/x.h\"\n"
                                                 "__kernel void broken(__global int* out) {\n"
                                                 "    out[0] = X_VALUE;\n"
                                                 "    out[1] = undeclared_name;\n"
                                                 "}\n"},
                           {"kernels/shared/x.h", "/* header */\n#define X_VALUE 1\n"}});
    cl::ProgramCache cache(ctx.context(), ctx.device(), sources, dir.path());
    try {
        cache.program("broken.cl", ctx.baseBuildOptions());
        FAIL() << "expected a build failure";
    } catch (const cl::Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.code(), CL_BUILD_PROGRAM_FAILURE);
        EXPECT_NE(what.find("kernels/broken.cl"), std::string::npos) << what;
        EXPECT_NE(what.find("kernels/broken.cl:4:"), std::string::npos) << what;
        EXPECT_NE(what.find("undeclared_name"), std::string::npos) << what;
    }
    EXPECT_EQ(cache.stats().compiledFromSource, 0);
    EXPECT_TRUE(fs::is_empty(dir.path())) << "a failed build must not leave a cached binary";
}

TEST(RuntimeErrors, BuildFailureInHeaderNamesTheHeader) {
    cl::Context& ctx = test::device();
    cl::SourceSet sources(
        {{"kernels/broken.cl", "#include \"shared/x.h\"\n"
                               "__kernel void k(__global int* out) { out[0] = x_value(); }\n"},
         {"kernels/shared/x.h", "/* header */\n"
                                "int x_value(void) { return missing_in_header; }\n"}});
    cl::ProgramCache cache(ctx.context(), ctx.device(), sources, "-");
    try {
        cache.program("broken.cl", ctx.baseBuildOptions());
        FAIL() << "expected a build failure";
    } catch (const cl::Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("kernels/shared/x.h:2:"), std::string::npos) << what;
    }
}

TEST(RuntimeProgramCache, SecondCacheLoadsFromDiskAndEditedHeaderRecompiles) {
    cl::Context& ctx = test::device();
    TempDir dir;
    const std::string options = ctx.baseBuildOptions();

    {
        cl::ProgramCache first(ctx.context(), ctx.device(), valueKernel("#define VALUE 1\n"), dir.path());
        cl_program p = first.program("value.cl", options);
        EXPECT_EQ(first.stats().compiledFromSource, 1);
        EXPECT_EQ(first.stats().loadedFromDisk, 0);
        EXPECT_EQ(runWriteOne(ctx, p, "write_value"), 1);
        // Same cache, same key: the in-memory program.
        EXPECT_EQ(first.program("value.cl", options), p);
        EXPECT_EQ(first.stats().reusedInMemory, 1);
    }
    {
        cl::ProgramCache second(ctx.context(), ctx.device(), valueKernel("#define VALUE 1\n"), dir.path());
        cl_program p = second.program("value.cl", options);
        EXPECT_EQ(second.stats().compiledFromSource, 0);
        EXPECT_EQ(second.stats().loadedFromDisk, 1);
        EXPECT_EQ(runWriteOne(ctx, p, "write_value"), 1);
    }
    {
        // Only the included header changes: a new key, a fresh compile, the new value.
        const cl::SourceSet edited = valueKernel("#define VALUE 2\n");
        cl::ProgramCache third(ctx.context(), ctx.device(), edited, dir.path());
        const cl::SourceSet original = valueKernel("#define VALUE 1\n");
        EXPECT_NE(third.key(edited.expand("value.cl"), options),
                  third.key(original.expand("value.cl"), options));
        cl_program p = third.program("value.cl", options);
        EXPECT_EQ(third.stats().compiledFromSource, 1);
        EXPECT_EQ(third.stats().loadedFromDisk, 0);
        EXPECT_EQ(runWriteOne(ctx, p, "write_value"), 2) << "a stale binary was used";
    }
    {
        // Build options are part of the key too.
        cl::ProgramCache fourth(ctx.context(), ctx.device(), valueKernel("#define VALUE 1\n"), dir.path());
        fourth.program("value.cl", options + " -DUNUSED=1");
        EXPECT_EQ(fourth.stats().compiledFromSource, 1);
        EXPECT_EQ(fourth.stats().loadedFromDisk, 0);
    }
}

TEST(RuntimeProgramCache, CorruptBinaryOnDiskIsRebuilt) {
    cl::Context& ctx = test::device();
    TempDir dir;
    const std::string options = ctx.baseBuildOptions();
    const cl::SourceSet sources = valueKernel("#define VALUE 3\n");
    {
        cl::ProgramCache first(ctx.context(), ctx.device(), sources, dir.path());
        first.program("value.cl", options);
    }
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir.path())) {
        ++files;
        FILE* f = std::fopen(entry.path().c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::fputs("not a binary", f);
        std::fclose(f);
    }
    ASSERT_EQ(files, 1);
    cl::ProgramCache second(ctx.context(), ctx.device(), sources, dir.path());
    cl_program p = second.program("value.cl", options);
    EXPECT_EQ(second.stats().loadedFromDisk, 0);
    EXPECT_EQ(second.stats().compiledFromSource, 1);
    EXPECT_EQ(runWriteOne(ctx, p, "write_value"), 3);
}

TEST(RuntimeDevices, UnknownDeviceSpecsThrowInvalidArgument) {
    EXPECT_THROW(cl::selectDevice("no-such-device"), std::invalid_argument);
    EXPECT_THROW(cl::selectDevice("99"), std::invalid_argument);
    EXPECT_THROW(cl::selectDevice("-1"), std::invalid_argument);
    try {
        cl::selectDevice("no-such-device");
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("no-such-device"), std::string::npos) << e.what();
    }
}

TEST(RuntimeDevices, DefaultAndIndexSelectionAgreeWithTheList) {
    const auto devices = cl::listDevices();
    ASSERT_FALSE(devices.empty());
    const auto def = cl::selectDevice("");
    EXPECT_EQ(def.index, cl::defaultDeviceIndex(devices));
    EXPECT_EQ(cl::selectDevice("0").device, devices[0].device);
}

TEST(RuntimeMemory, InstancedSceneStoresAtomsOncePerTemplate) {
    Scene scene;
    scene.name = "instanced";
    const int node = scene.addNode("cell");
    MoleculeTemplate t;
    t.name = "protein";
    for (int i = 0; i < 5000; ++i) {
        t.atoms.push_back(glm::vec4(float(i % 17), float(i % 13), float(i % 11), 1.5f));
        t.colors.push_back(packColor(200, 200, 200));
    }
    scene.templates.push_back(std::move(t));
    scene.instances.reserve(100'000);
    for (int i = 0; i < 100'000; ++i) {
        Instance inst;
        inst.node = static_cast<uint32_t>(node);
        inst.position = glm::dvec3(i % 100, (i / 100) % 100, i / 10000) * 40.0;
        scene.instances.push_back(inst);
    }
    scene.finalize();
    scene.validate();
    EXPECT_EQ(scene.atomCount(), 500'000'000ull);
    EXPECT_LT(scene.hostBytes(), 100'000'000u);
    // About one Instance per molecule plus one template: ~10 MB, not 5e8 atoms' worth.
    EXPECT_LT(scene.hostBytes(), 100'000 * (sizeof(Instance) + 64) + 5000 * 64);
}

TEST(RuntimeCamera, UpParallelToViewDirectionThrows) {
    const Scene scene = makeSphereScene();
    CameraSpec spec;
    spec.viewDir = {0.0, 0.0, -1.0};
    spec.up = {0.0, 0.0, 2.0};
    EXPECT_THROW(makeCamera(scene, spec, 64, 64), std::invalid_argument);
    spec.up = {0.0, 0.0, -1.0};
    EXPECT_THROW(makeCamera(scene, spec, 64, 64), std::invalid_argument);
    spec.up = {0.0, 1.0, 0.0};
    EXPECT_NO_THROW(makeCamera(scene, spec, 64, 64));
    spec.viewDir = {0.0, 0.0, 0.0};
    EXPECT_THROW(makeCamera(scene, spec, 64, 64), std::invalid_argument);
}

} // namespace
} // namespace semshade
