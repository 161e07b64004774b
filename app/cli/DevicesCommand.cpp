// semshade devices: every OpenCL platform and device, with the default one marked.
#include "Commands.hpp"
#include "cl/Device.hpp"

#include <cstdio>

namespace semshade::cli {

Action addDevicesCommand(CLI::App& app) {
    CLI::App* cmd =
        app.add_subcommand("devices", "List every OpenCL platform and device; * marks the default");
    return [cmd] {
        (void)cmd;
        const auto devices = cl::listDevices();
        const int def = cl::defaultDeviceIndex(devices);
        for (const auto& d : devices) {
            std::printf("%c %d  %s | %s  [%s, %u compute units, %.1f GiB]\n    %s, OpenCL C: %s, driver %s\n",
                        d.index == def ? '*' : ' ', d.index, d.platformName.c_str(), d.name.c_str(),
                        d.typeName().c_str(), d.computeUnits, double(d.globalMemBytes) / (1 << 30),
                        d.version.c_str(), d.openclCVersion.c_str(), d.driverVersion.c_str());
        }
        return 0;
    };
}

} // namespace semshade::cli
