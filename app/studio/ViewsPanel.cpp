// Views: the preset's camera bookmarks (camera.bookmarks, the same views `semshade render
// --bookmark NAME` renders). Go to one, add the current camera, rename or delete; every edit
// is an undoable document edit and is saved with the preset.
#include "Bookmarks.hpp"
#include "Panels.hpp"
#include "StudioApp.hpp"

#include <cstdio>
#include <imgui.h>
#include <string>

namespace semshade::studio {

void drawViewsPanel(StudioApp& app) {
    static char newName[128] = "view";
    ImGui::SetNextItemWidth(160);
    ImGui::InputText("##newview", newName, sizeof newName);
    ImGui::SameLine();
    if (ImGui::Button("Add current view")) {
        Settings next = app.ws().settings();
        const size_t i = addBookmark(next, app.camera(), newName);
        app.ws().applyEdit("add view: " + next.bookmarks[i].name, next);
    }
    if (glm::length(app.camera().pan()) > 0.0) {
        ImGui::SameLine();
        ImGui::TextDisabled("(the pan is not stored: views look at the scene centre)");
    }
    const std::vector<CameraBookmark>& marks = app.ws().settings().bookmarks;
    if (marks.empty()) {
        ImGui::TextDisabled("no views in this preset yet");
        return;
    }
    const ImGuiTableFlags tf =
        ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
    if (!ImGui::BeginTable("##views", 4, tf, ImVec2(0, std::max(ImGui::GetContentRegionAvail().y, 40.0f))))
        return;
    ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthFixed, 200.0f);
    ImGui::TableSetupColumn("go");
    ImGui::TableSetupColumn("view", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("del");
    // Rename is committed when the field loses focus, so typing is one undo step.
    static int editing = -1;
    static char editBuf[128];
    int remove = -1;
    for (size_t i = 0; i < marks.size(); ++i) {
        const CameraBookmark& b = marks[i];
        ImGui::PushID(int(i));
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        if (editing != int(i)) std::snprintf(editBuf, sizeof editBuf, "%s", b.name.c_str());
        char buf[128];
        std::snprintf(buf, sizeof buf, "%s", editing == int(i) ? editBuf : b.name.c_str());
        ImGui::SetNextItemWidth(-1);
        if (ImGui::InputText("##name", buf, sizeof buf)) {
            editing = int(i);
            std::snprintf(editBuf, sizeof editBuf, "%s", buf);
        }
        if (ImGui::IsItemDeactivatedAfterEdit() && editing == int(i)) {
            Settings next = app.ws().settings();
            const std::string err = renameBookmark(next, i, editBuf);
            if (err.empty())
                app.ws().applyEdit("rename view: " + b.name + " -> " + editBuf, next);
            else
                app.ws().journal().fail(err);
            editing = -1;
        }
        ImGui::TableNextColumn();
        if (ImGui::SmallButton("go")) {
            if (applyBookmark(app.camera(), b))
                app.ws().journal().note("view " + b.name);
            else
                app.ws().journal().fail("view '" + b.name + "' has unusable directions");
        }
        ImGui::TableNextColumn();
        ImGui::TextDisabled("%.0f Å  dir %.2f %.2f %.2f  up %.2f %.2f %.2f", b.distance, double(b.viewDir[0]),
                            double(b.viewDir[1]), double(b.viewDir[2]), double(b.up[0]), double(b.up[1]),
                            double(b.up[2]));
        ImGui::TableNextColumn();
        if (ImGui::SmallButton("x")) remove = int(i);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("delete this view");
        ImGui::PopID();
    }
    ImGui::EndTable();
    if (remove >= 0) {
        Settings next = app.ws().settings();
        const std::string name = next.bookmarks[size_t(remove)].name;
        deleteBookmark(next, size_t(remove));
        app.ws().applyEdit("delete view: " + name, next);
    }
}

} // namespace semshade::studio
