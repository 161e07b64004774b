// The workspace (Workspace.hpp): scene, settings document, autosave, view options, journal.
#include "workspace/Workspace.hpp"

#include "io/InputFile.hpp"
#include "preset/Preset.hpp"
#include "preset/PresetLibrary.hpp"
#include "scene/SceneSource.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace semshade {
namespace {

// The scene to start with: `spec`, or a single sphere (reported) when it fails to load.
std::shared_ptr<const Scene> initialScene(const std::string& spec, Journal& journal,
                                          std::string& openedSpec) {
    try {
        OpenedScene o = openSceneSpec(spec);
        openedSpec = o.spec;
        for (const auto& w : o.scene->warnings)
            journal.note("warning: " + w);
        return o.scene;
    } catch (const std::exception& e) {
        journal.fail(std::string("scene: ") + e.what());
        openedSpec = "builtin:sphere";
        return std::make_shared<const Scene>(makeSphereScene());
    }
}

} // namespace

void Journal::log(const std::string& text) const {
    std::printf("%s: %s\n", prefix_.c_str(), text.c_str());
    std::fflush(stdout);
}

void Journal::note(const std::string& text) {
    log(text);
    notes_.push_back(text);
    if (notes_.size() > 50) notes_.erase(notes_.begin());
}

OpenedScene openSceneSpec(const std::string& spec) {
    Scene s = loadScene(spec);
    s.validate();
    return {std::make_shared<const Scene>(std::move(s)), spec};
}

Workspace::Workspace(const std::string& sceneSpec, std::string journalPrefix)
    : journal_(std::move(journalPrefix)), scene_(initialScene(sceneSpec, journal_, sceneSpec_)),
      document_(scene_) {}

Workspace::~Workspace() {
    if (sceneLoad_.valid()) sceneLoad_.wait(); // the loader thread must not outlive us
}

// ---- scene ------------------------------------------------------------------------------

void Workspace::openScene(const std::string& spec) {
    if (spec.empty()) {
        journal_.fail("scene: give a file path or a builtin: name");
        return;
    }
    if (!loadingSpec_.empty()) {
        journal_.fail("scene: still loading " + loadingSpec_);
        return;
    }
    loadingSpec_ = spec;
    journal_.note("loading scene " + spec);
    sceneLoad_ = std::async(std::launch::async, [spec] { return openSceneSpec(spec); });
}

bool Workspace::pollSceneLoad() {
    if (loadingSpec_.empty() || !sceneLoad_.valid() ||
        sceneLoad_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        return false;
    const std::string spec = std::exchange(loadingSpec_, {});
    try {
        return adoptScene(sceneLoad_.get());
    } catch (const std::exception& e) {
        journal_.fail("scene " + spec + ": " + e.what() + " (kept " + sceneSpec_ + ")");
        journal_.note("scene " + spec + " not opened: " + e.what());
        return false;
    }
}

bool Workspace::adoptScene(OpenedScene opened) {
    try {
        document_.setScene(opened.scene);
    } catch (const std::exception& e) {
        journal_.fail("scene " + opened.spec + ": " + e.what() + " (kept " + sceneSpec_ + ")");
        journal_.note("scene " + opened.spec + " not opened: " + e.what());
        return false;
    }
    scene_ = std::move(opened.scene);
    sceneSpec_ = opened.spec;
    journal_.note("opened scene " + sceneSpec_ + " (" + std::to_string(scene_->instances.size()) +
                  " instances, " + std::to_string(scene_->nodes.size()) + " compartments)");
    for (const auto& w : scene_->warnings)
        journal_.note("warning: " + w);
    reportUnknownRegionPaths();
    return true;
}

// ---- the document -----------------------------------------------------------------------

bool Workspace::applyEdit(const std::string& label, const Settings& next, const std::string& mergeKey) {
    try {
        // Each new undo step is logged (scripted tests read which region a click painted).
        if (document_.apply(label, next, mergeKey)) journal_.log("edit " + label);
        return true;
    } catch (const std::invalid_argument& e) {
        journal_.fail(e.what());
        return false;
    }
}

void Workspace::undo() {
    try {
        document_.undo();
    } catch (const std::invalid_argument& e) {
        journal_.fail(e.what());
    }
}

void Workspace::redo() {
    try {
        document_.redo();
    } catch (const std::invalid_argument& e) {
        journal_.fail(e.what());
    }
}

bool Workspace::loadPresetFile(const std::filesystem::path& path) {
    try {
        document_.load(path);
        journal_.note("loaded " + path.string());
        reportUnknownRegionPaths();
        return true;
    } catch (const std::exception& e) {
        journal_.fail(e.what());
        return false;
    }
}

bool Workspace::loadPresetArgument(const std::string& nameOrPath) {
    std::filesystem::path path;
    try {
        path = resolvePreset(nameOrPath);
    } catch (const std::invalid_argument& e) {
        journal_.fail("--preset " + nameOrPath + ": " + e.what());
        return false;
    }
    return loadPresetFile(path);
}

bool Workspace::savePresetTo(const std::filesystem::path& path) {
    try {
        document_.saveTo(path);
        if (autosave_) autosave_->discard();
        journal_.note("saved " + path.string());
        return true;
    } catch (const std::exception& e) {
        journal_.fail(e.what());
        return false;
    }
}

void Workspace::revert() {
    if (presetPath().empty()) {
        document_.revert();
        return;
    }
    loadPresetFile(presetPath());
}

void Workspace::reportUnknownRegionPaths() {
    // One note for all: a preset made for another scene can name tens of thousands of paths.
    const auto& unknown = document_.unknownRegionPaths();
    if (unknown.empty()) return;
    std::string names;
    const size_t shown = std::min<size_t>(unknown.size(), 3);
    for (size_t i = 0; i < shown; ++i)
        names += (i ? ", '" : "'") + io::quoteForMessage(unknown[i], 60) + "'";
    if (unknown.size() > shown) names += " and " + std::to_string(unknown.size() - shown) + " more";
    journal_.note("region flags for " + std::to_string(unknown.size()) + " path" +
                  (unknown.size() == 1 ? "" : "s") + " name no node of " + scene_->name +
                  " (kept, written back): " + names);
}

// ---- autosave ---------------------------------------------------------------------------

void Workspace::enableAutosave(const std::filesystem::path& file) {
    autosave_.emplace(file);
    recoveryText_ = autosave_->leftover();
}

void Workspace::recover() {
    if (!recoveryText_ || !autosave_) return;
    try {
        const Settings s = parsePreset(*recoveryText_, autosave_->file().string());
        if (applyEdit("recover autosave", s)) journal_.note("recovered unsaved changes");
    } catch (const std::exception& e) {
        journal_.fail(e.what());
    }
    recoveryText_.reset();
}

void Workspace::discardRecovery() {
    if (autosave_) autosave_->discard();
    recoveryText_.reset();
}

void Workspace::tick(double now) {
    if (!autosave_) return;
    try {
        autosave_->tick(document_, now);
    } catch (const std::exception& e) {
        journal_.fail(std::string("autosave: ") + e.what());
    }
}

double Workspace::nextTick() const {
    return autosave_ ? autosave_->nextDue(document_) : std::numeric_limits<double>::infinity();
}

// ---- view -------------------------------------------------------------------------------

void Workspace::setRenderScale(double scale) {
    view_.renderScale = std::clamp(scale, 0.1, 2.0);
}

void Workspace::setProgressive(const ProgressiveOptions& p) {
    view_.progressive = p;
    view_.progressive.maxFrames = std::max(p.maxFrames, 1);
}

} // namespace semshade
