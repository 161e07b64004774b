#include "CliUtil.hpp"

#include "scene/SceneSource.hpp"
#include "scene/StructureImport.hpp"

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

void addStructureOptions(CLI::App& cmd, StructureFlags& f) {
    f.modelOpt = cmd.add_option("--model", f.model,
                                "Structure files: the N-th model (1-based; default 1), as SCENE?model=N");
    f.assemblyOpt = cmd.add_option("--assembly", f.assembly,
                                   "Structure files: expand biological assembly N (0: asymmetric unit, the "
                                   "default), as SCENE?assembly=N");
}

std::string withStructureFlags(const std::string& scene, const StructureFlags& f) {
    const bool model = f.modelOpt && f.modelOpt->count(), assembly = f.assemblyOpt && f.assemblyOpt->count();
    if (!model && !assembly) return scene;
    const char* flag = model ? "--model" : "--assembly";
    const SceneSpec spec = parseSceneSpec(scene);
    if (!isStructureFilePath(spec.name))
        throw std::invalid_argument(std::string(flag) + ": only structure files (.pdb, .ent, .cif, .mmcif, optionally "
                                    ".gz) have models and assemblies, not scene " + spec.name);
    std::string out = scene;
    const auto add = [&](const char* name, const std::string& key, int value, int lo) {
        if (value < lo || value > 1'000'000)
            throw std::invalid_argument(std::string(name) + " " + std::to_string(value) + ": outside [" +
                                        std::to_string(lo) + ", 1000000]");
        const auto it = spec.params.find(key);
        if (it != spec.params.end() && it->second != std::to_string(value))
            throw std::invalid_argument(std::string(name) + " " + std::to_string(value) + " disagrees with " + key + "=" +
                                        it->second + " in --scene " + scene);
        if (it == spec.params.end()) out += (out.find('?') == std::string::npos ? "?" : "&") + key + "=" + std::to_string(value);
    };
    if (model) add("--model", "model", f.model, 1);
    if (assembly) add("--assembly", "assembly", f.assembly, 0);
    return out;
}

size_t peakHostBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return size_t(usage.ru_maxrss) * 1024;
}

} // namespace semshade::cli
