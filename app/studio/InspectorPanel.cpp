// The buffer inspector (the paper's Fig. 4): pick any pass output to show in the viewport
// (ids and regions hash-coloured, depth normalised, normals as colour) and probe the raw
// values of the pixel under the cursor; or see every buffer at once as a grid of thumbnails
// and click one to show it in the viewport.
#include "Panels.hpp"
#include "StudioApp.hpp"

#include <algorithm>
#include <imgui.h>
#include <string>

namespace semshade::studio {

void drawThumbnailsPanel(StudioApp& app) {
    app.requestThumbnails(); // the worker renders and shrinks every buffer while this is shown
    const auto& thumbs = app.thumbnails();
    if (thumbs.empty()) {
        ImGui::TextDisabled("rendering every buffer...");
        return;
    }
    // As many columns as fit two rows (8 for the 16 buffers), each cell image + caption.
    const int columns = std::max(1, int((thumbs.size() + 1) / 2));
    const ImGuiStyle& style = ImGui::GetStyle();
    const float cellW =
        (ImGui::GetContentRegionAvail().x - style.ItemSpacing.x * float(columns - 1)) / float(columns);
    const float captionH = ImGui::GetTextLineHeight();
    const float rowH = (ImGui::GetContentRegionAvail().y - style.ItemSpacing.y * 3.0f) / 2.0f - captionH;
    for (size_t i = 0; i < thumbs.size(); ++i) {
        const auto& t = thumbs[i];
        if (i % size_t(columns) != 0) ImGui::SameLine();
        ImGui::BeginGroup();
        ImGui::PushID(int(i));
        const GlTexture* tex = t.texture.get();
        // Fit the image into the cell, aspect kept.
        float w = std::max(cellW, 8.0f), h = std::max(rowH, 8.0f);
        if (tex && tex->valid()) {
            const float aspect = float(tex->width()) / float(std::max(tex->height(), 1));
            if (w / h > aspect)
                w = h * aspect;
            else
                h = w / aspect;
        }
        const bool current = app.ws().view().aov == t.name;
        ImGui::PushStyleColor(ImGuiCol_Button,
                              current ? ImVec4(1.0f, 0.7f, 0.25f, 1.0f) : ImVec4(0, 0, 0, 0));
        bool clicked = false;
        if (tex && tex->valid() && t.note.empty())
            clicked = ImGui::ImageButton(tex->imguiId(), ImVec2(w - 4, h - 4), ImVec2(0, 0), ImVec2(1, 1), 2);
        else
            clicked = ImGui::Button("n/a", ImVec2(w, h));
        ImGui::PopStyleColor();
        if (clicked) app.ws().setViewAov(t.name);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s%s%s\nclick: show in the viewport", t.name.c_str(),
                              t.note.empty() ? "" : ": ", t.note.c_str());
        ImGui::TextUnformatted(t.name.c_str());
        ImGui::PopID();
        ImGui::EndGroup();
    }
}

void drawInspectorPanel(StudioApp& app) {
    const auto& names = Renderer::aovNames();
    ImGui::TextDisabled("show in viewport:");
    ImGui::SameLine();
    int column = 0;
    for (const auto& n : names) {
        if (column > 0) ImGui::SameLine();
        if (ImGui::RadioButton(n.c_str(), app.ws().view().aov == n)) app.ws().setViewAov(n);
        column = (column + 1) % 8;
    }
    ImGui::Separator();
    const auto& f = app.frame();
    if (!f || !f->ok) {
        ImGui::TextDisabled("no frame yet");
        return;
    }
    const int x = app.tools.probeX, y = app.tools.probeY;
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
        const Scene& scene = app.ws().scene();
        const int node = int(scene.instances[*inst].node);
        const auto region =
            f->region.uints.empty() ? 0u : f->region.uints[size_t(y) * size_t(f->region.width) + size_t(x)];
        ImGui::Text("%s   region(k) %u   compartment %s", probeText(f->ids, x, y).c_str(), region,
                    scene.path(node).c_str());
        const ResolvedFlags flags = resolveFlags(scene, app.ws().settings());
        std::string line;
        for (RegionFlag fl : kRegionFlags)
            line += std::string(flagLabel(fl)) + (flags.get(node, fl) ? " on   " : " off   ");
        ImGui::TextDisabled("%s", line.c_str());
    } else {
        ImGui::TextDisabled("background");
    }
}

} // namespace semshade::studio
