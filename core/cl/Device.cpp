// Platform and device discovery and the device selection rule (Device.hpp).
#include "cl/Device.hpp"

#include "cl/CacheLocation.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <stdexcept>

namespace semshade::cl {
namespace {

std::string platformString(cl_platform_id p, cl_platform_info what) {
    size_t size = 0;
    SEMSHADE_CL(clGetPlatformInfo(p, what, 0, nullptr, &size));
    std::string s(size, '\0');
    SEMSHADE_CL(clGetPlatformInfo(p, what, size, s.data(), nullptr));
    while (!s.empty() && s.back() == '\0')
        s.pop_back();
    return s;
}

std::string deviceString(cl_device_id d, cl_device_info what) {
    size_t size = 0;
    SEMSHADE_CL(clGetDeviceInfo(d, what, 0, nullptr, &size));
    std::string s(size, '\0');
    SEMSHADE_CL(clGetDeviceInfo(d, what, size, s.data(), nullptr));
    while (!s.empty() && s.back() == '\0')
        s.pop_back();
    return s;
}

template <typename T> T deviceValue(cl_device_id d, cl_device_info what) {
    T value{};
    SEMSHADE_CL(clGetDeviceInfo(d, what, sizeof(T), &value, nullptr));
    return value;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

} // namespace

std::string DeviceInfo::typeName() const {
    if (isGpu()) return "GPU";
    if (isCpu()) return "CPU";
    if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
    return "other";
}

std::vector<DeviceInfo> listDevices() {
    preparePoclCacheDirectory(); // before the first OpenCL call loads PoCL
    cl_uint platformCount = 0;
    const cl_int status = clGetPlatformIDs(0, nullptr, &platformCount);
    if (status == -1001 /* CL_PLATFORM_NOT_FOUND_KHR */ || (status == CL_SUCCESS && platformCount == 0))
        throw Error("no OpenCL platform found; install one, e.g. on Debian: sudo apt-get install "
                    "pocl-opencl-icd ocl-icd-libopencl1 (then check with clinfo -l)",
                    -1001);
    SEMSHADE_CL(status);
    std::vector<cl_platform_id> platforms(platformCount);
    SEMSHADE_CL(clGetPlatformIDs(platformCount, platforms.data(), nullptr));

    std::vector<DeviceInfo> devices;
    for (cl_platform_id p : platforms) {
        cl_uint count = 0;
        const cl_int err = clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &count);
        if (err == CL_DEVICE_NOT_FOUND || count == 0) continue;
        SEMSHADE_CL(err);
        std::vector<cl_device_id> ids(count);
        SEMSHADE_CL(clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, count, ids.data(), nullptr));
        for (cl_device_id d : ids) {
            DeviceInfo info;
            info.platform = p;
            info.device = d;
            info.index = static_cast<int>(devices.size());
            info.platformName = platformString(p, CL_PLATFORM_NAME);
            info.platformVersion = platformString(p, CL_PLATFORM_VERSION);
            info.name = deviceString(d, CL_DEVICE_NAME);
            info.version = deviceString(d, CL_DEVICE_VERSION);
            info.driverVersion = deviceString(d, CL_DRIVER_VERSION);
            info.openclCVersion = deviceString(d, CL_DEVICE_OPENCL_C_VERSION);
            info.type = deviceValue<cl_device_type>(d, CL_DEVICE_TYPE);
            info.computeUnits = deviceValue<cl_uint>(d, CL_DEVICE_MAX_COMPUTE_UNITS);
            info.globalMemBytes = deviceValue<cl_ulong>(d, CL_DEVICE_GLOBAL_MEM_SIZE);
            info.maxAllocBytes = deviceValue<cl_ulong>(d, CL_DEVICE_MAX_MEM_ALLOC_SIZE);
            info.maxWorkGroupSize = deviceValue<size_t>(d, CL_DEVICE_MAX_WORK_GROUP_SIZE);
            devices.push_back(std::move(info));
        }
    }
    if (devices.empty())
        throw Error("OpenCL platforms exist but none has a device; install pocl-opencl-icd for a CPU device",
                    CL_DEVICE_NOT_FOUND);
    return devices;
}

int defaultDeviceIndex(const std::vector<DeviceInfo>& devices) {
    for (const auto& d : devices)
        if (d.isGpu()) return d.index;
    for (const auto& d : devices)
        if (d.isCpu()) return d.index;
    return 0;
}

DeviceInfo selectDevice(const std::string& spec) {
    const auto devices = listDevices();
    if (spec.empty()) return devices[defaultDeviceIndex(devices)];
    int index = -1;
    const auto [ptr, ec] = std::from_chars(spec.data(), spec.data() + spec.size(), index);
    if (ec == std::errc() && ptr == spec.data() + spec.size()) {
        if (index >= 0 && index < static_cast<int>(devices.size())) return devices[index];
        throw std::invalid_argument("--device " + spec + ": no such device index (valid: 0.." +
                                    std::to_string(devices.size() - 1) + "; see 'semshade devices')");
    }
    const std::string needle = lower(spec);
    for (const auto& d : devices)
        if (lower(d.platformName + " " + d.name).find(needle) != std::string::npos) return d;
    throw std::invalid_argument("--device " + spec + ": no device name contains it (see 'semshade devices')");
}

} // namespace semshade::cl
