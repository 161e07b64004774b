// The hierarchy: every compartment with its instance count and its five region flags (the
// fifth, V, hides the compartment's instances). A flag
// set on the node itself is drawn bright; an inherited one dim (its value comes from the
// parent). Clicking sets it here; right-click resets it to inherit. Selecting a row highlights
// the compartment in the viewport; right-clicking its name edits its region colour.
#include "Panels.hpp"
#include "StudioApp.hpp"
#include "io/Srgb.hpp"

#include <algorithm>
#include <imgui.h>
#include <string>

namespace semshade::studio {
namespace {

const char* shortFlag(RegionFlag f) {
    return regionFlagInfo(f).column.data();
}

void setFlag(StudioApp& app, int node, RegionFlag f, std::optional<bool> value) {
    Settings next = app.ws().settings();
    const std::string path = app.ws().scene().path(node);
    if (!setOwnFlag(next, path, f, value)) return;
    const std::string what = value ? (*value ? "on" : "off") : "inherit";
    app.ws().applyEdit(std::string(flagLabel(f)) + " " + what + ": " + path, next);
}

void flagCell(StudioApp& app, const ResolvedFlags& resolved, int node, RegionFlag f) {
    const std::string path = app.ws().scene().path(node);
    const std::optional<bool> own = ownFlag(app.ws().settings(), path, f);
    bool value = resolved.get(node, f);
    ImGui::PushID(int(f));
    // Set here: full strength with an amber frame; inherited: dim, no frame.
    if (own) {
        ImGui::PushStyleVar(ImGuiStyleVar_FrameBorderSize, 1.5f);
        ImGui::PushStyleColor(ImGuiCol_Border, ImVec4(1.0f, 0.7f, 0.25f, 1.0f));
    } else {
        ImGui::PushStyleVar(ImGuiStyleVar_Alpha, 0.38f);
    }
    const bool clicked = ImGui::Checkbox("##f", &value);
    if (own) ImGui::PopStyleColor();
    ImGui::PopStyleVar();
    if (clicked) setFlag(app, node, f, value);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s: %s, %s\nclick: set here; right-click: options", flagLabel(f),
                          resolved.get(node, f) ? "on" : "off",
                          own ? "set on this compartment" : "inherited from the parent");
    if (ImGui::BeginPopupContextItem("##flagmenu")) {
        if (ImGui::MenuItem("Inherit from parent", nullptr, false, own.has_value()))
            setFlag(app, node, f, std::nullopt);
        if (ImGui::MenuItem("Set on here")) setFlag(app, node, f, true);
        if (ImGui::MenuItem("Set off here")) setFlag(app, node, f, false);
        ImGui::EndPopup();
    }
    ImGui::PopID();
}

// Right-click on a compartment's name: its region colour (presets' "regions" PATH "color"),
// which its descendants inherit; edited in display (sRGB) values, stored linear.
void regionColorMenu(StudioApp& app, int node) {
    const std::string path = app.ws().scene().path(node);
    const auto& colors = app.ws().settings().regionColors;
    const auto it = colors.find(path);
    const Rgb linear = it != colors.end() ? it->second : Settings{}.uniformColor;
    float srgb[3] = {float(io::linearToSrgb(double(linear[0]))), float(io::linearToSrgb(double(linear[1]))),
                     float(io::linearToSrgb(double(linear[2])))};
    ImGui::TextDisabled("colour of %s (inherited by its children)", path.c_str());
    if (ImGui::ColorPicker3("##colour", srgb, ImGuiColorEditFlags_NoSidePreview)) {
        Settings next = app.ws().settings();
        next.regionColors[path] = {float(io::srgbToLinear(double(srgb[0]))),
                                   float(io::srgbToLinear(double(srgb[1]))),
                                   float(io::srgbToLinear(double(srgb[2])))};
        app.ws().applyEdit("colour: " + path, next, "colour " + path);
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) app.ws().endGesture();
    if (ImGui::MenuItem("Inherit the colour", nullptr, false, it != colors.end())) {
        Settings next = app.ws().settings();
        next.regionColors.erase(path);
        app.ws().applyEdit("colour inherit: " + path, next);
    }
}

void nodeRow(StudioApp& app, const ResolvedFlags& resolved, const std::vector<size_t>& counts, int node) {
    const Scene& scene = app.ws().scene();
    const HierarchyNode& n = scene.nodes[size_t(node)];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::PushID(node);
    ImGuiTreeNodeFlags tf =
        ImGuiTreeNodeFlags_DefaultOpen | ImGuiTreeNodeFlags_SpanFullWidth | ImGuiTreeNodeFlags_OpenOnArrow;
    if (n.children.empty()) tf |= ImGuiTreeNodeFlags_Leaf;
    if (app.tools.selectedNode == node) tf |= ImGuiTreeNodeFlags_Selected;
    const bool open = ImGui::TreeNodeEx("##node", tf, "%s", n.name.c_str());
    if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen())
        app.tools.selectedNode = app.tools.selectedNode == node ? -1 : node;
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s (depth %d)\nright-click: region colour", scene.path(node).c_str(), n.depth);
    if (ImGui::BeginPopupContextItem("##colourmenu")) {
        regionColorMenu(app, node);
        ImGui::EndPopup();
    }
    ImGui::TableNextColumn();
    ImGui::Text("%zu", counts[size_t(node)]);
    for (RegionFlag f : kRegionFlags) {
        ImGui::TableNextColumn();
        flagCell(app, resolved, node, f);
    }
    ImGui::TableNextColumn();
    const auto it = app.ws().settings().regionFlags.find(scene.path(node));
    if (it != app.ws().settings().regionFlags.end()) {
        if (ImGui::SmallButton("x")) {
            Settings next = app.ws().settings();
            next.regionFlags.erase(scene.path(node));
            app.ws().applyEdit("reset flags: " + scene.path(node), next);
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("reset every flag of %s to inherit", scene.path(node).c_str());
    }
    if (open) {
        for (int c : n.children)
            nodeRow(app, resolved, counts, c);
        ImGui::TreePop();
    }
    ImGui::PopID();
}

} // namespace

void drawHierarchyPanel(StudioApp& app) {
    const Scene& scene = app.ws().scene();
    ImGui::TextDisabled("%s: %zu compartments, %zu instances", scene.name.c_str(), scene.nodes.size(),
                        scene.instances.size());
    ImGui::TextDisabled("bright: set here, dim: inherited; right-click a box");
    const ResolvedFlags resolved = resolveFlags(scene, app.ws().settings());
    const std::vector<size_t> counts = instancesPerNode(scene, true);
    const ImGuiTableFlags tf = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                               ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
    const float h = ImGui::GetContentRegionAvail().y - (app.ws().unknownRegionPaths().empty() ? 0.0f : 80.0f);
    if (ImGui::BeginTable("##hierarchy", 3 + int(std::size(kRegionFlags)), tf,
                          ImVec2(0, std::max(h, 60.0f)))) {
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("compartment", ImGuiTableColumnFlags_WidthStretch);
        ImGui::TableSetupColumn("n");
        for (RegionFlag f : kRegionFlags)
            ImGui::TableSetupColumn(shortFlag(f));
        ImGui::TableSetupColumn("");
        ImGui::TableHeadersRow();
        for (size_t i = 0; i < scene.nodes.size(); ++i)
            if (scene.nodes[i].parent < 0) nodeRow(app, resolved, counts, int(i));
        ImGui::EndTable();
    }
    if (!app.ws().unknownRegionPaths().empty()) {
        const std::vector<std::string>& unknown = app.ws().unknownRegionPaths();
        ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f),
                           "Flags for %zu path%s not in this scene (kept):", unknown.size(),
                           unknown.size() == 1 ? "" : "s");
        ImGui::SameLine();
        if (ImGui::SmallButton("remove all")) {
            Settings next = app.ws().settings();
            for (const auto& p : unknown)
                next.regionFlags.erase(p);
            app.ws().applyEdit(
                "remove flags of " + std::to_string(unknown.size()) + " paths not in the scene", next);
            return; // the list is gone
        }
        // A preset made for another scene can name tens of thousands of paths: a scrolling
        // child drawing only its visible rows keeps the panel at frame rate.
        const float rows = float(std::min<size_t>(unknown.size(), 6));
        ImGui::BeginChild("##unknown", ImVec2(0, rows * ImGui::GetFrameHeightWithSpacing()));
        std::string removed;
        ImGuiListClipper clipper;
        clipper.Begin(int(unknown.size()));
        while (clipper.Step())
            for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
                const std::string& p = unknown[size_t(i)];
                ImGui::PushID(i);
                ImGui::BulletText("%s", p.c_str());
                ImGui::SameLine();
                if (ImGui::SmallButton("remove")) removed = p;
                ImGui::PopID();
            }
        ImGui::EndChild();
        if (!removed.empty()) { // after the loop: the edit replaces the list being drawn
            Settings next = app.ws().settings();
            next.regionFlags.erase(removed);
            app.ws().applyEdit("remove flags: " + removed, next);
        }
    }
}

} // namespace semshade::studio
