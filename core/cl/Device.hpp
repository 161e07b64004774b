// Platform and device discovery, and the device selection rule shared by every command:
// default = first GPU of any platform, else the first CPU, else the first device at all.
#pragma once

#include "cl/Error.hpp"

#include <string>
#include <vector>

namespace semshade::cl {

struct DeviceInfo {
    cl_platform_id platform = nullptr;
    cl_device_id device = nullptr;
    int index = 0; ///< position in the flat list `semshade devices` prints
    std::string platformName;
    std::string platformVersion;
    std::string name;
    std::string version;       ///< CL_DEVICE_VERSION
    std::string driverVersion; ///< CL_DRIVER_VERSION
    std::string openclCVersion;
    cl_device_type type = 0;
    cl_uint computeUnits = 0;
    cl_ulong globalMemBytes = 0;
    cl_ulong maxAllocBytes = 0;
    size_t maxWorkGroupSize = 0;

    bool isGpu() const { return (type & CL_DEVICE_TYPE_GPU) != 0; }
    bool isCpu() const { return (type & CL_DEVICE_TYPE_CPU) != 0; }
    std::string typeName() const;
};

/// Every device of every platform, in platform order. Throws with install advice when no
/// OpenCL platform exists.
std::vector<DeviceInfo> listDevices();

/// Index into `devices` of the default device (first GPU, else first CPU, else 0).
int defaultDeviceIndex(const std::vector<DeviceInfo>& devices);

/// Picks a device by spec: empty → default; a number → that index; otherwise the first device
/// whose "platform device" name contains the text (case-insensitive). Throws std::invalid_argument
/// naming the spec and the available devices when nothing matches.
DeviceInfo selectDevice(const std::string& spec);

} // namespace semshade::cl
