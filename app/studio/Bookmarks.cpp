// Camera bookmark editing (Bookmarks.hpp): take, apply, add, rename, delete; names non-empty and unique.
#include "Bookmarks.hpp"

#include <algorithm>

namespace semshade::studio {
namespace {

bool nameTaken(const Settings& s, const std::string& name, size_t except = size_t(-1)) {
    for (size_t i = 0; i < s.bookmarks.size(); ++i)
        if (i != except && s.bookmarks[i].name == name) return true;
    return false;
}

Vec3f toVec3f(const glm::dvec3& v) {
    return {float(v.x), float(v.y), float(v.z)};
}
glm::dvec3 toDvec3(const Vec3f& v) {
    return {v[0], v[1], v[2]};
}

} // namespace

CameraBookmark bookmarkFromCamera(const CameraController& camera, const std::string& name) {
    CameraBookmark b;
    b.name = name;
    b.distance = camera.orbitDistance();
    b.viewDir = toVec3f(camera.viewDir());
    b.up = toVec3f(camera.up());
    return b;
}

bool applyBookmark(CameraController& camera, const CameraBookmark& b) {
    return camera.setView(toDvec3(b.viewDir), toDvec3(b.up), b.distance);
}

std::string uniqueBookmarkName(const Settings& s, const std::string& base) {
    const std::string stem = base.empty() ? std::string("view") : base;
    if (!nameTaken(s, stem)) return stem;
    for (int n = 2;; ++n) {
        const std::string candidate = stem + " " + std::to_string(n);
        if (!nameTaken(s, candidate)) return candidate;
    }
}

size_t addBookmark(Settings& s, const CameraController& camera, const std::string& base) {
    s.bookmarks.push_back(bookmarkFromCamera(camera, uniqueBookmarkName(s, base)));
    return s.bookmarks.size() - 1;
}

std::string renameBookmark(Settings& s, size_t index, const std::string& name) {
    if (index >= s.bookmarks.size()) return "no such view";
    if (name.empty()) return "a view needs a name";
    if (nameTaken(s, name, index)) return "a view named '" + name + "' exists already";
    s.bookmarks[index].name = name;
    return "";
}

bool deleteBookmark(Settings& s, size_t index) {
    if (index >= s.bookmarks.size()) return false;
    s.bookmarks.erase(s.bookmarks.begin() + std::ptrdiff_t(index));
    return true;
}

} // namespace semshade::studio
