// The paper's four zoom stages of the HIV scene as shipped: presets hiv-zoom-1..4, each with
// its camera bookmark stage1..4. The benches that compare stages read them from here.
#pragma once

#include "preset/PresetLibrary.hpp"
#include "preset/Settings.hpp"
#include "render/Camera.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace semshade::cli {

struct ZoomStage {
    std::string name;   ///< "stage1" .. "stage4", the bookmark's name
    std::string preset; ///< "hiv-zoom-1" .. "hiv-zoom-4"
    Settings settings;  ///< the preset
    CameraSpec camera;  ///< the bookmark
};

/// Stage `number` (1..4); throws std::invalid_argument when the preset lacks its bookmark.
ZoomStage loadZoomStage(int number);

} // namespace semshade::cli
