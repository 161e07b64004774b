// Builds OpenCL programs and caches them in memory and as binaries on disk. The key, as in
// pyopencl, covers everything that can change the binary: the fully expanded source (so an
// edited shared header is a new key), build options, and platform, device and driver versions.
#pragma once

#include "cl/Handle.hpp"
#include "cl/KernelSources.hpp"

#include <filesystem>
#include <map>
#include <string>

namespace semshade {
class ProgressSink;
}

namespace semshade::cl {

struct DeviceInfo;

struct ProgramCacheStats {
    int compiledFromSource = 0;
    int loadedFromDisk = 0;
    int reusedInMemory = 0;
};

class ProgramCache {
  public:
    /// `directory` empty → defaultProgramCacheDirectory() (cl/CacheLocation.hpp); "-" disables
    /// the disk cache.
    ProgramCache(cl_context context, const DeviceInfo& device, SourceSet sources,
                 std::filesystem::path directory = {});

    cl_program program(const std::string& clFile, const std::string& options);
    cl_kernel kernel(const std::string& clFile, const std::string& kernelName, const std::string& options);

    const ProgramCacheStats& stats() const { return stats_; }
    /// Where compiles from source (cache misses, seconds each on PoCL) report; null: nowhere.
    void setProgress(ProgressSink* progress) { progress_ = progress; }
    ProgressSink* progress() const { return progress_; }
    const std::filesystem::path& directory() const { return directory_; }
    const SourceSet& sources() const { return sources_; }
    /// Cache key of a program: hex digest of source + options + device identity.
    std::string key(const std::string& expandedSource, const std::string& options) const;

  private:
    cl_program build(const std::string& clFile, const std::string& source, const std::string& options,
                     const std::string& key);
    cl_program tryLoadBinary(const std::string& key, const std::string& options);
    void storeBinary(cl_program program, const std::string& key);

    cl_context context_;
    cl_device_id device_;
    std::string deviceIdentity_;
    SourceSet sources_;
    std::filesystem::path directory_;
    std::map<std::string, ProgramHandle> programs_;
    std::map<std::string, KernelHandle> kernels_;
    ProgramCacheStats stats_;
    ProgressSink* progress_ = nullptr;
};

} // namespace semshade::cl
