#include "CliUtil.hpp"

#include <sys/resource.h>

#include <charconv>
#include <stdexcept>

namespace semshade::cli {

glm::dvec3 parseVec3(const std::string& flag, const std::string& text) {
    glm::dvec3 v(0.0);
    size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const size_t comma = text.find(',', start);
        if ((i < 2) != (comma != std::string::npos))
            throw std::invalid_argument(flag + " '" + text + "': expected three comma-separated numbers x,y,z");
        const std::string part = text.substr(start, i < 2 ? comma - start : std::string::npos);
        double value = 0.0;
        const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
        if (part.empty() || ec != std::errc() || ptr != part.data() + part.size() || !std::isfinite(value))
            throw std::invalid_argument(flag + " '" + text + "': '" + part + "' is not a finite number");
        v[i] = value;
        start = comma + 1;
    }
    return v;
}

void addDeviceOption(CLI::App& cmd, std::string& spec) {
    cmd.add_option("--device", spec,
                   "OpenCL device: index or name substring from 'semshade devices' (default: first GPU, "
                   "else first CPU)");
}

size_t peakHostBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return size_t(usage.ru_maxrss) * 1024;
}

} // namespace semshade::cli
