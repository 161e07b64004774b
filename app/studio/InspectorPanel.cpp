// The buffer inspector (the paper's Fig. 4): pick any pass output to show in the viewport
// (ids and regions hash-coloured, depth normalised, normals as colour) and probe the raw
// values of the pixel under the cursor.
#include "Panels.hpp"
#include "StudioApp.hpp"

#include <imgui.h>

#include <string>

namespace semshade::studio {

void drawInspectorPanel(StudioApp& app) {
    const auto& names = Renderer::aovNames();
    ImGui::TextDisabled("show in viewport:");
    ImGui::SameLine();
    int column = 0;
    for (const auto& n : names) {
        if (column > 0) ImGui::SameLine();
        if (ImGui::RadioButton(n.c_str(), app.viewAov == n)) app.viewAov = n;
        column = (column + 1) % 8;
    }
    ImGui::Separator();
    const auto& f = app.frame();
    if (!f || !f->ok) {
        ImGui::TextDisabled("no frame yet");
        return;
    }
    const int x = app.probeX, y = app.probeY;
    if (x < 0 || y < 0 || x >= f->view.width || y >= f->view.height) {
        ImGui::TextDisabled("hover the viewport to probe pixel values");
        return;
    }
    ImGui::Text("pixel %d, %d", x, y);
    ImGui::SameLine();
    ImGui::TextDisabled("|");
    ImGui::SameLine();
    ImGui::Text("%s: %s", f->viewAov.c_str(), probeText(f->view, x, y).c_str());
    if (const auto inst = instanceAt(f->ids, x, y)) {
        const Scene& scene = app.scene();
        const int node = int(scene.instances[*inst].node);
        const auto region = f->region.uints.empty() ? 0u : f->region.uints[size_t(y) * size_t(f->region.width) + size_t(x)];
        ImGui::Text("%s   region(k) %u   compartment %s", probeText(f->ids, x, y).c_str(), region,
                    scene.path(node).c_str());
        const ResolvedFlags flags = resolveFlags(scene, app.settings());
        std::string line;
        for (RegionFlag fl : kRegionFlags) line += std::string(flagLabel(fl)) + (flags.get(node, fl) ? " on   " : " off   ");
        ImGui::TextDisabled("%s", line.c_str());
    } else {
        ImGui::TextDisabled("background");
    }
}

} // namespace semshade::studio
