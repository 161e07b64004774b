// The threshold bar: the semantic levels' camera-distance thresholds on a log axis (far on
// the left, near on the right, so zooming in moves right), the camera's distance as a red
// marker, and draggable threshold markers that edit levels.thresholds (kept descending).
#include "Panels.hpp"
#include "StudioApp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <imgui.h>

namespace semshade::studio {
namespace {

struct DragState {
    int marker = -1;       ///< threshold being dragged
    double lo = 0, hi = 0; ///< axis range frozen for the drag
};
DragState drag;

std::string shortName(const RegionLevels& lv, int level) {
    if (level == lv.moleculeLevel() || level == lv.residueLevel() || level == lv.atomLevel())
        return lv.levelName(level);
    const std::string name = lv.levelName(level); // a structure file's own ("entity"), else the depth
    return name.rfind("compartment ", 0) == 0 ? "depth " + std::to_string(level) : name;
}

} // namespace

void drawThresholdBar(StudioApp& app) {
    const RegionLevels& lv = app.ws().levels();
    const std::vector<float>& th = lv.thresholds();
    if (th.empty()) return;
    const double d = app.camera().sceneDistance();
    double lo = std::max(std::min(double(th.back()), d) / 3.0, 0.05);
    double hi = std::max(double(th.front()), d) * 2.0;
    if (drag.marker >= 0) lo = drag.lo, hi = drag.hi;

    const float width = ImGui::GetContentRegionAvail().x;
    const float barH = 16.0f, labelH = ImGui::GetTextLineHeight() + 2.0f;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 size(std::max(width, 10.0f), barH + labelH);
    ImGui::InvisibleButton("##thresholds", size);
    const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
    const double llo = std::log(lo), lhi = std::log(hi);
    const auto xOf = [&](double v) {
        return p0.x + float((lhi - std::log(std::max(v, 1e-9))) / (lhi - llo)) * size.x;
    };
    const auto valueOf = [&](float x) { return std::exp(lhi - double((x - p0.x) / size.x) * (lhi - llo)); };

    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + barH), IM_COL32(40, 42, 48, 255));
    // Segments: level i alone left of threshold i (for i = 0) and right of the last; blends between.
    for (size_t i = 0; i + 1 < th.size(); ++i)
        dl->AddRectFilledMultiColor(ImVec2(xOf(th[i]), p0.y + 2), ImVec2(xOf(th[i + 1]), p0.y + barH - 2),
                                    IM_COL32(70, 110, 160, 255), IM_COL32(140, 90, 160, 255),
                                    IM_COL32(140, 90, 160, 255), IM_COL32(70, 110, 160, 255));
    const ImGuiIO& io = ImGui::GetIO();
    int hoverMarker = -1;
    for (size_t i = 0; i < th.size(); ++i) {
        const float x = xOf(th[i]);
        if (hovered && std::fabs(io.MousePos.x - x) < 6.0f) hoverMarker = int(i);
    }
    for (size_t i = 0; i < th.size(); ++i) {
        const float x = xOf(th[i]);
        const bool hot = int(i) == hoverMarker || int(i) == drag.marker;
        dl->AddLine(ImVec2(x, p0.y), ImVec2(x, p0.y + barH),
                    hot ? IM_COL32(255, 255, 255, 255) : IM_COL32(200, 200, 210, 255), hot ? 3.0f : 2.0f);
        const std::string name = shortName(lv, lv.levels()[i]);
        dl->AddText(ImVec2(x + 2, p0.y + barH), IM_COL32(180, 180, 190, 255), name.c_str());
    }
    const float xd = xOf(d);
    dl->AddTriangleFilled(ImVec2(xd - 5, p0.y - 1), ImVec2(xd + 5, p0.y - 1), ImVec2(xd, p0.y + 6),
                          IM_COL32(255, 70, 60, 255));
    dl->AddLine(ImVec2(xd, p0.y), ImVec2(xd, p0.y + barH), IM_COL32(255, 70, 60, 255), 2.0f);

    if (hoverMarker >= 0 && drag.marker < 0)
        ImGui::SetTooltip("threshold %d: %.1f Å (level %s)\ndrag to move; right-click: derive from the scene",
                          hoverMarker, double(th[size_t(hoverMarker)]),
                          lv.levelName(lv.levels()[size_t(hoverMarker)]).c_str());
    else if (hovered && drag.marker < 0)
        ImGui::SetTooltip("camera distance %.1f Å (red); level thresholds on a log axis, far to near", d);

    if (ImGui::IsItemActivated() && hoverMarker >= 0) drag = {hoverMarker, lo, hi};
    if (active && drag.marker >= 0 && io.MouseDelta.x != 0.0f) {
        Settings next = app.ws().settings();
        next.thresholds = th; // derived ones become explicit once edited
        const size_t i = size_t(drag.marker);
        double v = valueOf(io.MousePos.x);
        // Strictly descending: stay between the neighbours.
        if (i > 0) v = std::min(v, double(th[i - 1]) * 0.995);
        if (i + 1 < th.size()) v = std::max(v, double(th[i + 1]) * 1.005);
        v = std::clamp(v, 0.01, 1e9);
        next.thresholds[i] = float(v);
        app.ws().applyEdit("threshold " + std::to_string(i), next, "threshold " + std::to_string(i));
    }
    if (!active && drag.marker >= 0) {
        drag.marker = -1;
        app.ws().endGesture();
    }
    if (ImGui::BeginPopupContextItem("##thresholdsMenu")) {
        if (ImGui::MenuItem("Derive thresholds from the scene radius", nullptr, false,
                            !app.ws().settings().thresholds.empty())) {
            Settings next = app.ws().settings();
            next.thresholds.clear();
            app.ws().applyEdit("derive thresholds", next);
        }
        ImGui::EndPopup();
    }
}

} // namespace semshade::studio
