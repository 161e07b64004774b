// Program builds cached in memory and on disk, keyed by expanded source, options, device (ProgramCache.hpp).
#include "cl/ProgramCache.hpp"

#include "cl/CacheLocation.hpp"
#include "cl/Device.hpp"
#include "io/AtomicFile.hpp"
#include "io/Progress.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

namespace semshade::cl {
namespace {

// Two independent 64-bit FNV-1a streams: a cache key, not a security boundary.
std::string digest(const std::string& data) {
    uint64_t a = 14695981039346656037ull, b = 0x84222325cbf29ce4ull;
    for (unsigned char c : data) {
        a = (a ^ c) * 1099511628211ull;
        b = (b ^ c) * 0x100000001b3ull ^ (b >> 29);
    }
    char text[33];
    std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(a),
                  static_cast<unsigned long long>(b));
    return text;
}

std::string buildLog(cl_program program, cl_device_id device) {
    size_t size = 0;
    clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size);
    std::string log(size, '\0');
    clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr);
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n'))
        log.pop_back();
    return log;
}

// The -D defines of a build, "[LANES=16 TWO_LEVELS=1]": what tells a program's variants apart
// when one file is built with several options.
std::string variantOf(const std::string& options) {
    std::string out;
    size_t at = 0;
    while ((at = options.find("-D", at)) != std::string::npos) {
        if (at > 0 && options[at - 1] != ' ') {
            at += 2;
            continue;
        }
        const size_t end = std::min(options.find(' ', at), options.size());
        std::string define = options.substr(at + 2, end - at - 2);
        if (define.rfind("SEMSHADE_", 0) == 0) define.erase(0, 9);
        out += (out.empty() ? "" : " ") + define;
        at = end;
    }
    return out.empty() ? "" : " [" + out + "]";
}

} // namespace

ProgramCache::ProgramCache(cl_context context, const DeviceInfo& device, SourceSet sources,
                           std::filesystem::path directory)
    : context_(context), device_(device.device), sources_(std::move(sources)) {
    deviceIdentity_ = device.platformName + "|" + device.platformVersion + "|" + device.name + "|" +
                      device.version + "|" + device.driverVersion;
    if (directory.empty()) directory = defaultProgramCacheDirectory();
    if (directory != "-") directory_ = directory;
}

std::string ProgramCache::key(const std::string& expandedSource, const std::string& options) const {
    return digest(expandedSource + '\x1f' + options + '\x1f' + deviceIdentity_);
}

cl_program ProgramCache::program(const std::string& clFile, const std::string& options) {
    const std::string source = sources_.expand(clFile);
    const std::string k = key(source, options);
    if (auto it = programs_.find(k); it != programs_.end()) {
        ++stats_.reusedInMemory;
        return it->second.get();
    }
    cl_program p = tryLoadBinary(k, options);
    if (p) {
        ++stats_.loadedFromDisk;
    } else {
        ProgressStep step = startStep(progress_, "compiling kernels/" + clFile + variantOf(options));
        p = build(clFile, source, options, k);
        step.done();
        ++stats_.compiledFromSource;
        storeBinary(p, k);
    }
    programs_.emplace(k, ProgramHandle(p));
    return p;
}

cl_kernel ProgramCache::kernel(const std::string& clFile, const std::string& kernelName,
                               const std::string& options) {
    cl_program p = program(clFile, options);
    const std::string k = key(sources_.expand(clFile), options) + ":" + kernelName;
    if (auto it = kernels_.find(k); it != kernels_.end()) return it->second.get();
    cl_int err = CL_SUCCESS;
    cl_kernel kernel = clCreateKernel(p, kernelName.c_str(), &err);
    SEMSHADE_CL_ERR(err, ("clCreateKernel(" + kernelName + ")").c_str());
    kernels_.emplace(k, KernelHandle(kernel));
    return kernel;
}

cl_program ProgramCache::build(const std::string& clFile, const std::string& source,
                               const std::string& options, const std::string&) {
    const char* text = source.c_str();
    const size_t length = source.size();
    cl_int err = CL_SUCCESS;
    cl_program p = clCreateProgramWithSource(context_, 1, &text, &length, &err);
    SEMSHADE_CL_ERR(err, "clCreateProgramWithSource");
    err = clBuildProgram(p, 1, &device_, options.c_str(), nullptr, nullptr);
    if (err != CL_SUCCESS) {
        const std::string log = buildLog(p, device_);
        clReleaseProgram(p);
        throw Error("building kernels/" + clFile + " (options: " + options + ") failed with " +
                        errorName(err) + ":\n" + log,
                    err);
    }
    return p;
}

cl_program ProgramCache::tryLoadBinary(const std::string& k, const std::string& options) {
    if (directory_.empty()) return nullptr;
    std::ifstream in(directory_ / (k + ".bin"), std::ios::binary);
    if (!in) return nullptr;
    const std::vector<unsigned char> binary((std::istreambuf_iterator<char>(in)), {});
    if (binary.empty()) return nullptr;
    const unsigned char* data = binary.data();
    const size_t size = binary.size();
    cl_int status = CL_SUCCESS, err = CL_SUCCESS;
    cl_program p = clCreateProgramWithBinary(context_, 1, &device_, &size, &data, &status, &err);
    if (err != CL_SUCCESS || status != CL_SUCCESS) {
        if (p) clReleaseProgram(p);
        return nullptr; // a binary the driver refuses is simply rebuilt
    }
    if (clBuildProgram(p, 1, &device_, options.c_str(), nullptr, nullptr) != CL_SUCCESS) {
        clReleaseProgram(p);
        return nullptr;
    }
    return p;
}

void ProgramCache::storeBinary(cl_program p, const std::string& k) {
    if (directory_.empty()) return;
    size_t size = 0;
    if (clGetProgramInfo(p, CL_PROGRAM_BINARY_SIZES, sizeof size, &size, nullptr) != CL_SUCCESS || size == 0)
        return;
    std::vector<unsigned char> binary(size);
    unsigned char* ptr = binary.data();
    if (clGetProgramInfo(p, CL_PROGRAM_BINARIES, sizeof ptr, &ptr, nullptr) != CL_SUCCESS) return;
    try {
        std::filesystem::create_directories(directory_);
        io::writeFileAtomically(directory_ / (k + ".bin"), binary.data(), binary.size());
    } catch (const std::exception&) {
        // An unwritable cache directory costs a rebuild next time, nothing else.
    }
}

} // namespace semshade::cl
