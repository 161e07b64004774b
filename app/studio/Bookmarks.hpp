// Camera bookmarks of the preset (Settings::bookmarks, `semshade render --bookmark NAME`) as
// the studio edits them: taken from the orbit camera, applied to it, added, renamed and
// deleted with names that stay non-empty and unique. No UI here.
#pragma once

#include "CameraController.hpp"
#include "preset/Settings.hpp"

#include <string>

namespace semshade::studio {

/// The current view as a bookmark: view direction, up and orbit distance. A pan offset is
/// not stored (bookmarks look at the scene centre, as the CLI's camera does).
CameraBookmark bookmarkFromCamera(const CameraController& camera, const std::string& name);
/// Moves the camera to the bookmark; false when its vectors are unusable.
bool applyBookmark(CameraController& camera, const CameraBookmark& b);

/// `base` if no bookmark has that name, else "base 2", "base 3", ...
std::string uniqueBookmarkName(const Settings& s, const std::string& base);
/// Appends the camera's view under a unique name derived from `base`; returns the index.
size_t addBookmark(Settings& s, const CameraController& camera, const std::string& base);
/// Renames bookmark `index`; returns the error ("" on success): empty or taken names,
/// an index out of range. Renaming to its own name succeeds and changes nothing.
std::string renameBookmark(Settings& s, size_t index, const std::string& name);
/// Removes bookmark `index`; false when out of range.
bool deleteBookmark(Settings& s, size_t index);

} // namespace semshade::studio
