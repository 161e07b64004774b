// Scene: open another scene without restarting — a file (scene JSON, cellPACK recipe, PDB or
// mmCIF, as `--scene` takes them) or one of the built-ins. Loading runs in the background;
// a scene that fails to load is reported here and the current one stays.
#include "Panels.hpp"
#include "StudioApp.hpp"

#include <algorithm>
#include <cstdio>
#include <imgui.h>
#include <string>

namespace semshade::studio {

void drawScenePanel(StudioApp& app) {
    const Scene& scene = app.ws().scene();
    ImGui::Text("current: %s", app.ws().sceneSpec().c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("(%s: %zu compartments, %zu instances)", scene.name.c_str(), scene.nodes.size(),
                        scene.instances.size());
    static char path[1024] = "";
    ImGui::SetNextItemWidth(std::max(ImGui::GetContentRegionAvail().x - 170.0f, 120.0f));
    const bool typedEnter =
        ImGui::InputTextWithHint("##scenepath", "scene file (.json, .pdb, .cif[.gz]) or builtin:NAME?k=v",
                                 path, sizeof path, ImGuiInputTextFlags_EnterReturnsTrue);
    // Enter while typing opens it (also a press and release within one UI frame).
    const bool enter = typedEnter || (ImGui::IsItemActive() && app.enterPressed());
    ImGui::SameLine();
    const bool loading = !app.ws().loadingScene().empty();
    ImGui::BeginDisabled(loading);
    if (ImGui::Button("Open") || (enter && !loading)) app.ws().openScene(path);
    ImGui::EndDisabled();
    ImGui::TextDisabled("built-in:");
    static const char* builtins[] = {"builtin:sphere", "builtin:spheres", "builtin:hiv?scale=0.3",
                                     "builtin:hiv?scale=0.5", "builtin:hiv"};
    for (const char* b : builtins) {
        ImGui::SameLine();
        ImGui::BeginDisabled(loading);
        if (ImGui::SmallButton(b)) {
            std::snprintf(path, sizeof path, "%s", b);
            app.ws().openScene(b);
        }
        ImGui::EndDisabled();
    }
    if (loading)
        ImGui::TextColored(ImVec4(0.6f, 0.8f, 1.0f, 1.0f), "loading %s ...", app.ws().loadingScene().c_str());
    if (!app.ws().journal().error().empty() && app.ws().journal().error().rfind("scene", 0) == 0) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", app.ws().journal().error().c_str());
        ImGui::PopTextWrapPos();
    }
}

} // namespace semshade::studio
