// OpenCL context, profiling queue, buffers and the launch log (Context.hpp).
#include "cl/Context.hpp"

#include <stdexcept>

namespace semshade::cl {

Context::Context(const DeviceInfo& device, SourceSet sources, int lanesOverride) : device_(device) {
    cl_int err = CL_SUCCESS;
    const cl_context_properties props[] = {CL_CONTEXT_PLATFORM,
                                           reinterpret_cast<cl_context_properties>(device.platform), 0};
    context_ = ContextHandle(clCreateContext(props, 1, &device.device, nullptr, nullptr, &err));
    SEMSHADE_CL_ERR(err, "clCreateContext");
    const cl_queue_properties qprops[] = {CL_QUEUE_PROPERTIES, CL_QUEUE_PROFILING_ENABLE, 0};
    queue_ = QueueHandle(clCreateCommandQueueWithProperties(context_.get(), device.device, qprops, &err));
    SEMSHADE_CL_ERR(err, "clCreateCommandQueueWithProperties");
    if (lanesOverride != 0 && lanesOverride != 1 && lanesOverride != 16)
        throw std::invalid_argument("Context: lanesOverride must be 0, 1 or 16, got " +
                                    std::to_string(lanesOverride));
    lanes_ = lanesOverride != 0 ? lanesOverride : device.isCpu() ? 16 : 1;
    programs_ = std::make_unique<ProgramCache>(context_.get(), device_, std::move(sources));
}

std::string Context::baseBuildOptions() const {
    return "-cl-std=CL1.2 -Werror -DSEMSHADE_LANES=" + std::to_string(lanes_);
}

cl_kernel Context::kernel(const std::string& clFile, const std::string& kernelName,
                          const std::string& extraOptions) {
    std::string options = baseBuildOptions();
    if (!extraOptions.empty()) options += " " + extraOptions;
    return programs_->kernel(clFile, kernelName, options);
}

Buffer Context::createBuffer(size_t bytes, cl_mem_flags flags) {
    Buffer b;
    b.bytes = bytes;
    cl_int err = CL_SUCCESS;
    // Zero-sized buffers are invalid in OpenCL; keep one word so empty inputs stay legal.
    b.mem = MemHandle(clCreateBuffer(context_.get(), flags, bytes ? bytes : 4, nullptr, &err));
    SEMSHADE_CL_ERR(err, ("clCreateBuffer(" + std::to_string(bytes) + " bytes)").c_str());
    return b;
}

void Context::write(const Buffer& b, const void* data, size_t bytes, size_t offset) {
    if (bytes == 0) return;
    SEMSHADE_CL(
        clEnqueueWriteBuffer(queue_.get(), b.get(), CL_TRUE, offset, bytes, data, 0, nullptr, nullptr));
}

void Context::read(const Buffer& b, void* data, size_t bytes, size_t offset) {
    if (bytes == 0) return;
    SEMSHADE_CL(
        clEnqueueReadBuffer(queue_.get(), b.get(), CL_TRUE, offset, bytes, data, 0, nullptr, nullptr));
}

void Context::fill(const Buffer& b, uint32_t pattern, size_t bytes) {
    if (bytes == 0) return;
    SEMSHADE_CL(
        clEnqueueFillBuffer(queue_.get(), b.get(), &pattern, sizeof pattern, 0, bytes, 0, nullptr, nullptr));
}

void Context::launch(const std::string& pass, cl_kernel kernel, std::array<size_t, 2> global,
                     std::array<size_t, 2> local, int dims) {
    cl_event event = nullptr;
    SEMSHADE_CL(clEnqueueNDRangeKernel(queue_.get(), kernel, static_cast<cl_uint>(dims), nullptr,
                                       global.data(), local.data(), 0, nullptr, &event));
    char name[128] = {};
    clGetKernelInfo(kernel, CL_KERNEL_FUNCTION_NAME, sizeof name - 1, name, nullptr);
    launches_.push_back({pass, name, global, std::make_shared<EventHandle>(event)});
}

void Context::finish() {
    SEMSHADE_CL(clFinish(queue_.get()));
}

double Context::milliseconds(const LaunchRecord& r) {
    cl_event e = r.event->get();
    SEMSHADE_CL(clWaitForEvents(1, &e));
    cl_ulong start = 0, end = 0;
    SEMSHADE_CL(clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_START, sizeof start, &start, nullptr));
    SEMSHADE_CL(clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_END, sizeof end, &end, nullptr));
    return static_cast<double>(end - start) * 1e-6;
}

} // namespace semshade::cl
