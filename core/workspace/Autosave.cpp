// Autosave of the settings document to a recovery file (Autosave.hpp).
#include "workspace/Autosave.hpp"

#include "io/AtomicFile.hpp"
#include "preset/Preset.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

namespace semshade {

bool Autosave::pending(const SettingsDocument& doc) const {
    return doc.dirty() ? presetToJson(doc.settings()) != writtenJson_ : !writtenJson_.empty();
}

double Autosave::nextDue(const SettingsDocument& doc) const {
    return pending(doc) ? last_ + interval_ : std::numeric_limits<double>::infinity();
}

void Autosave::tick(const SettingsDocument& doc, double now) {
    if (now - last_ < interval_) return;
    last_ = now;
    if (!doc.dirty()) {
        if (!writtenJson_.empty()) discard();
        return;
    }
    const std::string json = presetToJson(doc.settings());
    if (json == writtenJson_) return;
    if (file_.has_parent_path()) std::filesystem::create_directories(file_.parent_path());
    io::writeFileAtomically(file_, json);
    writtenJson_ = json;
}

void Autosave::discard() {
    std::error_code ec;
    std::filesystem::remove(file_, ec);
    writtenJson_.clear();
}

std::optional<std::string> Autosave::leftover() const {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file_, ec)) return std::nullopt;
    std::ifstream in(file_, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace semshade
