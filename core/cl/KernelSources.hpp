// The OpenCL C sources semshade builds: every kernels/*.cl and kernels/shared/*.h, embedded at
// build time under their repository paths. A SourceSet can be replaced in tests, e.g. to
// prove that editing a shared header invalidates the program cache.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace semshade::cl {

struct SourceFile {
    std::string path; ///< repository path, e.g. "kernels/shared/gbuffer_types.h"
    std::string text;
};

const std::vector<SourceFile>& embeddedKernelSources();

class SourceSet {
  public:
    SourceSet(); ///< the embedded sources
    explicit SourceSet(const std::vector<SourceFile>& files);

    void set(const std::string& path, std::string text) { files_[path] = std::move(text); }
    const std::string& text(const std::string& path) const;
    bool contains(const std::string& path) const { return files_.count(path) != 0; }

    /// The program text of kernels/<name>: `#include "x"` lines are replaced by kernels/x,
    /// each file once, framed by #line directives so compiler messages name the real files.
    std::string expand(const std::string& clFile) const;

  private:
    void expandInto(const std::string& path, std::string& out, std::vector<std::string>& seen) const;
    std::map<std::string, std::string> files_;
};

} // namespace semshade::cl
