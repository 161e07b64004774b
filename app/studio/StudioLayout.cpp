// The studio's layout (StudioApp.hpp): fixed panel columns and the modal dialogs (discard
// unsaved changes, recover an autosave, save as).
#include "Panels.hpp"
#include "StudioApp.hpp"
#include "preset/PresetLibrary.hpp"

#include <cstdio>
#include <imgui.h>

namespace semshade::studio {

void StudioApp::drawConfirmModal() {
    if (confirmOpen_) {
        ImGui::OpenPopup("Discard unsaved changes?");
        confirmOpen_ = false;
    }
    if (!ImGui::BeginPopupModal("Discard unsaved changes?", nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return;
    ImGui::Text("The preset has unsaved changes. %s anyway?", confirmWhat_.c_str());
    if (ImGui::Button("Save first")) {
        save();
        if (!ws_.dirty() && confirmAction_) confirmAction_();
        confirmAction_ = nullptr;
        quitRequested_ = false;
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard changes")) {
        if (confirmAction_) confirmAction_();
        confirmAction_ = nullptr;
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) {
        confirmAction_ = nullptr;
        quitRequested_ = false;
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

void StudioApp::drawRecoveryModal() {
    if (ws_.recoveryText() && !recoveryOffered_) {
        ImGui::OpenPopup("Recover unsaved changes?");
        recoveryOffered_ = true;
    }
    if (!ImGui::BeginPopupModal("Recover unsaved changes?", nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return;
    ImGui::TextUnformatted("A previous session ended with unsaved preset changes.");
    if (ws_.autosave()) ImGui::TextDisabled("%s", ws_.autosave()->file().string().c_str());
    if (ImGui::Button("Recover")) {
        ws_.recover();
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
        ws_.discardRecovery();
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

void StudioApp::drawSaveAsModal() {
    if (saveAsOpen_) {
        ImGui::OpenPopup("Save preset as");
        saveAsOpen_ = false;
    }
    if (!ImGui::BeginPopupModal("Save preset as", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
    ImGui::Text("File (a bare name goes into %s):", userPresetDir().c_str());
    ImGui::SetNextItemWidth(480);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    char buf[1024];
    std::snprintf(buf, sizeof buf, "%s", saveAsPath_.c_str());
    const bool enter = ImGui::InputText("##saveas", buf, sizeof buf, ImGuiInputTextFlags_EnterReturnsTrue);
    saveAsPath_ = buf;
    if (ImGui::Button("Save") || enter || enterPressed_) {
        std::filesystem::path p = saveAsPath_;
        if (!p.has_parent_path()) p = userPresetDir() / p;
        if (p.extension().empty()) p += ".json";
        if (ws_.savePresetTo(p)) ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
}

void StudioApp::layoutAndDraw() {
    const ImVec2 ds = ImGui::GetIO().DisplaySize;
    const float W = std::max(ds.x, 1.0f), H = std::max(ds.y, 1.0f);
    // Fixed columns (deterministic for scripted tests): hierarchy + presets | viewport +
    // inspector | parameters + timing. Side columns shrink on small windows.
    thumbnailsWanted_ = false; // the grid sets it while it is shown
    const float left = std::min(340.0f, W * 0.22f), right = std::min(420.0f, W * 0.26f);
    const float centre = std::max(W - left - right, 1.0f);
    const float strip = std::min(210.0f, H * 0.25f);
    const ImGuiWindowFlags fixed =
        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
    const auto place = [](float x, float y, float w, float h) {
        ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
        ImGui::SetNextWindowSize(ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)), ImGuiCond_Always);
    };
    place(0, 0, left, H * 0.58f);
    if (ImGui::Begin("Hierarchy", nullptr, fixed)) drawHierarchyPanel(*this);
    ImGui::End();
    place(0, H * 0.58f, left, H * 0.42f);
    if (ImGui::Begin("Presets", nullptr, fixed)) drawPresetsPanel(*this);
    ImGui::End();
    place(left, 0, centre, H - strip);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4, 4));
    if (ImGui::Begin("Viewport", nullptr,
                     fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse))
        drawViewportPanel(*this);
    else
        setViewportSize(0, 0);
    ImGui::End();
    ImGui::PopStyleVar();
    place(left, H - strip, centre, strip);
    if (ImGui::Begin("Inspector", nullptr, fixed)) {
        if (ImGui::BeginTabBar("##strip")) {
            if (ImGui::BeginTabItem("Buffers")) {
                drawInspectorPanel(*this);
                ImGui::EndTabItem();
            }
            if (ImGui::BeginTabItem("Thumbnails")) {
                drawThumbnailsPanel(*this);
                ImGui::EndTabItem();
            }
            if (ImGui::BeginTabItem("Views")) {
                drawViewsPanel(*this);
                ImGui::EndTabItem();
            }
            if (ImGui::BeginTabItem("Scene")) {
                drawScenePanel(*this);
                ImGui::EndTabItem();
            }
            if (ImGui::BeginTabItem("Export")) {
                drawExportPanel(*this);
                ImGui::EndTabItem();
            }
            ImGui::EndTabBar();
        }
    }
    ImGui::End();
    place(W - right, 0, right, H * 0.62f);
    if (ImGui::Begin("Parameters", nullptr, fixed)) drawParametersPanel(*this);
    ImGui::End();
    place(W - right, H * 0.62f, right, H * 0.38f);
    if (ImGui::Begin("Timing", nullptr, fixed)) drawTimingPanel(*this);
    ImGui::End();
    drawConfirmModal();
    drawRecoveryModal();
    drawSaveAsModal();
}

} // namespace semshade::studio
