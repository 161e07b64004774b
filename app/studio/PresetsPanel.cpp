// Presets: the shipped presets/ folder listed, load (confirming before unsaved changes are
// discarded), save (Ctrl+S, atomic through savePreset), save as, revert, the dirty marker,
// the undo history's next steps, and the error line.
#include "Panels.hpp"
#include "StudioApp.hpp"
#include "preset/PresetLibrary.hpp"

#include <algorithm>
#include <filesystem>
#include <imgui.h>
#include <string>
#include <vector>

namespace semshade::studio {
namespace {} // namespace

void drawPresetsPanel(StudioApp& app) {
    const bool dirty = app.ws().dirty();
    const std::string current =
        app.ws().presetPath().empty() ? "untitled" : app.ws().presetPath().filename().string();
    ImGui::Text("%s%s", current.c_str(), dirty ? " *" : "");
    if (dirty) {
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "(unsaved)");
    }
    if (!app.ws().presetPath().empty() && ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", app.ws().presetPath().c_str());
    if (ImGui::Button("Save (Ctrl+S)")) app.save();
    ImGui::SameLine();
    if (ImGui::Button("Save as...")) app.openSaveAs();
    ImGui::SameLine();
    ImGui::BeginDisabled(!dirty);
    if (ImGui::Button("Revert")) app.confirmDiscard("Revert", [&app] { app.ws().revert(); });
    ImGui::EndDisabled();

    ImGui::BeginDisabled(!app.ws().history().canUndo());
    if (ImGui::SmallButton("undo")) app.ws().undo();
    ImGui::EndDisabled();
    if (app.ws().history().canUndo() && ImGui::IsItemHovered())
        ImGui::SetTooltip("Ctrl+Z: %s", app.ws().history().undoLabel().c_str());
    ImGui::SameLine();
    ImGui::BeginDisabled(!app.ws().history().canRedo());
    if (ImGui::SmallButton("redo")) app.ws().redo();
    ImGui::EndDisabled();
    if (app.ws().history().canRedo() && ImGui::IsItemHovered())
        ImGui::SetTooltip("Ctrl+Shift+Z: %s", app.ws().history().redoLabel().c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("%zu/%zu %s", app.ws().history().position(), app.ws().history().size(),
                        app.ws().history().canUndo() ? app.ws().history().undoLabel().c_str() : "");

    ImGui::Separator();
    ImGui::TextDisabled("user and shipped presets (double-click to load)");
    const float errorH =
        app.ws().journal().error().empty() ? 0.0f : ImGui::GetTextLineHeightWithSpacing() * 3.0f;
    if (ImGui::BeginChild("##presetlist",
                          ImVec2(0, std::max(ImGui::GetContentRegionAvail().y - errorH, 40.0f)), true)) {
        std::error_code ec;
        for (const PresetEntry& e : listPresets()) {
            const std::filesystem::path& p = e.path;
            const bool selected = std::filesystem::equivalent(p, app.ws().presetPath(), ec);
            const std::string label =
                e.name + (e.origin == PresetOrigin::User ? "  [user]" : "") + "##" + p.string();
            if (e.shadowed)
                ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
            if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick) &&
                ImGui::IsMouseDoubleClicked(0)) {
                const std::filesystem::path path = p;
                app.confirmDiscard("Load " + p.filename().string(),
                                   [&app, path] { app.ws().loadPresetFile(path); });
            }
            if (e.shadowed) ImGui::PopStyleColor();
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("%s%s", p.c_str(),
                                  e.shadowed ? "\n(shipped; a user preset of the same name comes first)"
                                  : e.origin == PresetOrigin::Shipped
                                      ? "\n(shipped, read-only: saving makes a user copy)"
                                      : "");
        }
    }
    ImGui::EndChild();
    if (!app.ws().journal().error().empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", app.ws().journal().error().c_str());
        ImGui::PopTextWrapPos();
        if (ImGui::SmallButton("dismiss")) app.ws().journal().clearError();
    }
}

} // namespace semshade::studio
