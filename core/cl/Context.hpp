// One device, its context, an in-order profiling queue, the program cache, and the log of
// every kernel launch (pass name, kernel name, event) so passes report device time and tests
// can count what was actually enqueued.
#pragma once

#include "cl/Device.hpp"
#include "cl/Handle.hpp"
#include "cl/ProgramCache.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace semshade::cl {

struct Buffer {
    MemHandle mem;
    size_t bytes = 0;
    cl_mem get() const { return mem.get(); }
    /// A second owning handle of the same memory object (one more OpenCL reference): structs
    /// that own their buffers (GBuffer, RegionBuffers) can view buffers the frame graph owns.
    Buffer share() const {
        if (mem) SEMSHADE_CL(clRetainMemObject(mem.get()));
        return Buffer{MemHandle(mem.get()), bytes};
    }
};

struct LaunchRecord {
    std::string pass;
    std::string kernel;
    std::array<size_t, 2> global{};
    std::shared_ptr<EventHandle> event;
};

class Context {
  public:
    /// lanesOverride 1 or 16 forces the hot kernels' lane count (tests compare both widths on
    /// one device); 0 picks it from the device type.
    explicit Context(const DeviceInfo& device, SourceSet sources = SourceSet(), int lanesOverride = 0);
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    const DeviceInfo& device() const { return device_; }
    cl_context context() const { return context_.get(); }
    cl_command_queue queue() const { return queue_.get(); }
    ProgramCache& programs() { return *programs_; }
    /// Where this context's long steps report (kernel compiles, and the LOD build of the
    /// G-buffer pass that draws with it); null: nowhere. The sink must outlive the context.
    void setProgress(ProgressSink* progress) { programs_->setProgress(progress); }
    ProgressSink* progress() const { return programs_->progress(); }

    /// Pixels per work-item the hot kernels are compiled for: 16 on CPU devices (explicit
    /// float16 is what PoCL vectorises well), 1 on GPUs, unless overridden at construction.
    int lanes() const { return lanes_; }
    /// Options every program gets: lane count and warnings-as-errors.
    std::string baseBuildOptions() const;
    /// A kernel from kernels/<clFile> built with baseBuildOptions() + extra options.
    cl_kernel kernel(const std::string& clFile, const std::string& kernelName,
                     const std::string& extraOptions = "");

    Buffer createBuffer(size_t bytes, cl_mem_flags flags = CL_MEM_READ_WRITE);
    void write(const Buffer& b, const void* data, size_t bytes, size_t offset = 0);
    void read(const Buffer& b, void* data, size_t bytes, size_t offset = 0);
    template <typename T> void write(const Buffer& b, const std::vector<T>& v) {
        write(b, v.data(), v.size() * sizeof(T));
    }
    template <typename T> std::vector<T> read(const Buffer& b, size_t count) {
        std::vector<T> v(count);
        read(b, v.data(), count * sizeof(T));
        return v;
    }
    void fill(const Buffer& b, uint32_t pattern, size_t bytes);

    /// Enqueues a 1-D or 2-D NDRange; global sizes must already be multiples of local sizes
    /// (PoCL 3.1 has no non-uniform work-groups). Records the launch under `pass`.
    void launch(const std::string& pass, cl_kernel kernel, std::array<size_t, 2> global,
                std::array<size_t, 2> local, int dims);
    void finish();

    const std::vector<LaunchRecord>& launches() const { return launches_; }
    void clearLaunches() { launches_.clear(); }
    /// Device milliseconds of a recorded launch (waits for it).
    static double milliseconds(const LaunchRecord& r);

  private:
    DeviceInfo device_;
    ContextHandle context_;
    QueueHandle queue_;
    std::unique_ptr<ProgramCache> programs_;
    int lanes_ = 1;
    std::vector<LaunchRecord> launches_;
};

template <typename T> void setArg(cl_kernel k, cl_uint index, const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    SEMSHADE_CL(clSetKernelArg(k, index, sizeof(T), &value));
}
inline void setArg(cl_kernel k, cl_uint index, const Buffer& b) {
    cl_mem m = b.get();
    SEMSHADE_CL(clSetKernelArg(k, index, sizeof(cl_mem), &m));
}
/// setArgs(kernel, a, b, c) sets arguments 0, 1, 2.
template <typename... Args> void setArgs(cl_kernel k, const Args&... args) {
    cl_uint i = 0;
    (setArg(k, i++, args), ...);
}

inline size_t roundUp(size_t value, size_t multiple) {
    return (value + multiple - 1) / multiple * multiple;
}

} // namespace semshade::cl
