// Kernel source sets and #include expansion with #line directives (KernelSources.hpp).
#include "cl/KernelSources.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace semshade::cl {

SourceSet::SourceSet() : SourceSet(embeddedKernelSources()) {}

SourceSet::SourceSet(const std::vector<SourceFile>& files) {
    for (const auto& f : files)
        files_[f.path] = f.text;
}

const std::string& SourceSet::text(const std::string& path) const {
    const auto it = files_.find(path);
    if (it == files_.end()) throw std::runtime_error("kernel source not found: " + path);
    return it->second;
}

std::string SourceSet::expand(const std::string& clFile) const {
    std::string out;
    std::vector<std::string> seen;
    expandInto("kernels/" + clFile, out, seen);
    return out;
}

void SourceSet::expandInto(const std::string& path, std::string& out, std::vector<std::string>& seen) const {
    if (std::find(seen.begin(), seen.end(), path) != seen.end()) return;
    seen.push_back(path);
    std::istringstream in(text(path));
    std::string line;
    int lineNo = 0;
    out += "#line 1 \"" + path + "\"\n";
    while (std::getline(in, line)) {
        ++lineNo;
        const auto first = line.find_first_not_of(" \t");
        // Quoted includes name kernels/ files; <...> includes only appear in host-only
        // blocks of the shared headers and are left to the preprocessor to skip.
        if (first != std::string::npos && line.compare(first, 8, "#include") == 0 &&
            line.find('<', first) == std::string::npos) {
            const auto open = line.find('"', first);
            const auto close = open == std::string::npos ? open : line.find('"', open + 1);
            if (open == std::string::npos || close == std::string::npos)
                throw std::runtime_error(path + ":" + std::to_string(lineNo) +
                                         ": only #include \"...\" of kernels/ files is supported");
            expandInto("kernels/" + line.substr(open + 1, close - open - 1), out, seen);
            out += "#line " + std::to_string(lineNo + 1) + " \"" + path + "\"\n";
            continue;
        }
        out += line;
        out += '\n';
    }
}

} // namespace semshade::cl
