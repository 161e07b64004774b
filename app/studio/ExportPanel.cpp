// Export the current view: the display image as PNG and/or the linear composite as EXR, plus
// any chosen buffers as BASE.NAME.exr, rendered by the worker at the chosen size and written all
// or none (RenderWorker::runExport, io/OutputSet.hpp).
#include "Panels.hpp"
#include "StudioApp.hpp"

#include <algorithm>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <map>
#include <string>

namespace semshade::studio {
namespace {

struct ExportState {
    std::string base = "semshade-export";
    bool png = true, exr = false;
    std::map<std::string, bool> aovs;
    bool viewportSize = true;
    int width = 1920, height = 1080;
};
ExportState state;

} // namespace

void drawExportPanel(StudioApp& app) {
    ImGui::SetNextItemWidth(360);
    ImGui::InputText("file base", &state.base);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("BASE.png (display), BASE.exr (linear composite), BASE.NAME.exr per buffer");
    ImGui::SameLine();
    ImGui::Checkbox("PNG", &state.png);
    ImGui::SameLine();
    ImGui::Checkbox("EXR", &state.exr);
    ImGui::SameLine();
    ImGui::Checkbox("viewport size", &state.viewportSize);
    if (!state.viewportSize) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(160);
        int wh[2] = {state.width, state.height};
        if (ImGui::InputInt2("size", wh)) {
            state.width = std::clamp(wh[0], 1, 8192);
            state.height = std::clamp(wh[1], 1, 8192);
        }
    }
    int column = 0;
    for (const auto& n : Renderer::aovNames()) {
        if (n == "final" || n == "composite") continue;
        if (column > 0) ImGui::SameLine();
        ImGui::Checkbox(n.c_str(), &state.aovs[n]);
        column = (column + 1) % 7;
    }
    const bool any = state.png || state.exr ||
                     std::any_of(state.aovs.begin(), state.aovs.end(), [](auto& p) { return p.second; });
    ImGui::BeginDisabled(!any || state.base.empty() || app.viewportWidth() <= 0);
    if (ImGui::Button("Export")) {
        ExportRequest e;
        e.view.settings = app.ws().settings();
        e.view.width = state.viewportSize
                           ? std::max(1, int(app.viewportWidth() * app.ws().view().renderScale))
                           : state.width;
        e.view.height = state.viewportSize
                            ? std::max(1, int(app.viewportHeight() * app.ws().view().renderScale))
                            : state.height;
        e.view.device = app.ws().view().device;
        try {
            e.view.camera = app.camera().camera(e.view.width, e.view.height);
            e.base = state.base;
            e.png = state.png;
            e.exr = state.exr;
            for (const auto& [n, on] : state.aovs)
                if (on) e.aovs.push_back(n);
            app.worker().submitExport(std::move(e));
            app.ws().journal().note("exporting " + state.base + " ...");
        } catch (const std::exception& ex) {
            app.ws().journal().fail(ex.what());
        }
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (!app.ws().journal().notes().empty())
        ImGui::TextDisabled("%s", app.ws().journal().notes().back().c_str());
}

} // namespace semshade::studio
