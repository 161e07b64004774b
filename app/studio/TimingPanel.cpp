// Per-pass device time of the last frame from FrameStats; culled passes greyed with the reason
// the graph gave; the semantic levels; the UI's own frame rate.
#include "Panels.hpp"
#include "StudioApp.hpp"

#include <imgui.h>

namespace semshade::studio {

void drawTimingPanel(StudioApp& app) {
    ImGui::Text("UI %.0f frames/s (%.0f while rendering)", app.uiFps(), app.uiFpsWhileRendering());
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("The UI paces itself to ~60 frames/s while busy, ~10 while idle");
    ImGui::SameLine();
    ImGui::TextDisabled("| %s", app.worker().deviceName().empty() ? app.worker().deviceStatus().c_str()
                                                                  : app.worker().deviceName().c_str());
    const auto& f = app.frame();
    if (!f || !f->ok) {
        ImGui::TextDisabled("no frame yet");
        return;
    }
    const FrameStats& s = f->stats;
    const ImGuiTableFlags tf =
        ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp;
    double total = 0.0;
    if (ImGui::BeginTable("##passes", 3, tf)) {
        ImGui::TableSetupColumn("pass", ImGuiTableColumnFlags_WidthStretch, 3.0f);
        ImGui::TableSetupColumn("launches", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableSetupColumn("device ms", ImGuiTableColumnFlags_WidthStretch, 1.2f);
        ImGui::TableHeadersRow();
        for (const auto& p : s.passes) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(p.pass.c_str());
            ImGui::TableNextColumn();
            ImGui::Text("%d", p.launches);
            ImGui::TableNextColumn();
            ImGui::Text("%.2f", p.deviceMs);
            total += p.deviceMs;
        }
        for (const auto& c : s.culled) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextDisabled("%s", c.pass.c_str());
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("culled: %s", c.reason.c_str());
            ImGui::TableNextColumn();
            ImGui::TextDisabled("culled");
            ImGui::TableNextColumn();
            ImGui::TextDisabled("%s", c.reason.c_str());
        }
        ImGui::EndTable();
    }
    ImGui::Text("device %.1f ms   frame %.1f ms   with readback %.1f ms", total, s.wallMs, f->renderMs);
    const RegionLevels& lv = app.ws().levels();
    ImGui::TextDisabled("levels at %.1f Å: %s -> %s, t = %.3f", s.cameraDistance,
                        lv.levelName(s.levels.levelK).c_str(), lv.levelName(s.levels.levelK1).c_str(),
                        double(s.levels.t));
    ImGui::TextDisabled("%zu visible instances, %llu atoms, %.1f MB device", s.gbuffer.visibleInstances,
                        static_cast<unsigned long long>(s.gbuffer.visibleAtoms),
                        double(s.gbuffer.deviceBytes) / 1e6);
}

} // namespace semshade::studio
