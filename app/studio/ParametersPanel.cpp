// Parameter widgets generated from the one parameter table: sliders or drags with the table's
// range and unit, combos for enums, colour editors, text for lists; the description as the
// tooltip; right-click resets to the default. Plus quality presets, render scale, progressive
// refinement and device.
#include "Panels.hpp"
#include "StudioApp.hpp"
#include "preset/ParameterTable.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <map>
#include <string>

namespace semshade::studio {
namespace {

// Text being typed into list parameters (applied on Enter), by parameter name.
struct ListEdit {
    std::string text;
    bool editing = false;
};
std::map<std::string, ListEdit> listText;

std::string fmtWithUnit(const char* number, std::string_view unit) {
    std::string f = number;
    if (!unit.empty()) {
        std::string u(unit);
        // Escape '%' for ImGui's printf-style formats.
        for (size_t p = 0; (p = u.find('%', p)) != std::string::npos; p += 2)
            u.insert(p, "%");
        f += " " + u;
    }
    return f;
}

// One widget; edits `next` and returns whether the value changed this frame.
bool widget(const ParamDef& def, Settings& next, const std::string& label, StudioApp& app) {
    const float fmin = float(def.min), fmax = float(def.max);
    const ImGuiSliderFlags clamp = ImGuiSliderFlags_AlwaysClamp;
    switch (def.kind) {
    case ParamKind::Float: {
        float* v = &def.ref<float>(next);
        const std::string fmt = fmtWithUnit("%.4g", def.unit);
        if (def.max - def.min <= 64.0)
            return ImGui::SliderFloat(label.c_str(), v, fmin, fmax, fmt.c_str(), clamp);
        const float speed = std::max(std::fabs(*v) * 0.005f, 0.001f);
        return ImGui::DragFloat(label.c_str(), v, speed, fmin, fmax, fmt.c_str(), clamp);
    }
    case ParamKind::Int: {
        int* v = &def.ref<int>(next);
        const std::string fmt = fmtWithUnit("%d", def.unit);
        if (def.max - def.min <= 256.0)
            return ImGui::SliderInt(label.c_str(), v, int(def.min), int(def.max), fmt.c_str(), clamp);
        return ImGui::DragInt(label.c_str(), v, 1.0f, int(def.min), int(def.max), fmt.c_str(), clamp);
    }
    case ParamKind::Bool:
        return ImGui::Checkbox(label.c_str(), &def.ref<bool>(next));
    case ParamKind::Enum: {
        const int v = def.enumIndex(next);
        bool changed = false;
        const std::string current(def.enumNames[size_t(std::clamp(v, 0, int(def.enumNames.size()) - 1))]);
        if (ImGui::BeginCombo(label.c_str(), current.c_str())) {
            for (size_t i = 0; i < def.enumNames.size(); ++i) {
                const std::string name(def.enumNames[i]);
                if (ImGui::Selectable(name.c_str(), int(i) == v)) {
                    changed = v != int(i);
                    def.setEnumIndex(next, int(i));
                }
            }
            ImGui::EndCombo();
        }
        return changed;
    }
    case ParamKind::Color: {
        Rgb* c = &def.ref<Rgb>(next);
        const bool changed =
            ImGui::ColorEdit3(label.c_str(), c->data(), ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR);
        for (float& x : *c)
            x = std::clamp(x, fmin, fmax);
        return changed;
    }
    case ParamKind::Direction: {
        Rgb* d = &def.ref<Rgb>(next);
        return ImGui::DragFloat3(label.c_str(), d->data(), 0.01f, fmin, fmax, "%.2f", clamp);
    }
    case ParamKind::FloatList:
    case ParamKind::IntList: {
        const std::string key(def.name);
        ListEdit& e = listText[key];
        if (!e.editing) e.text = def.get(next); // follow undo, loads and the threshold bar
        const bool enter = ImGui::InputTextWithHint(label.c_str(), "empty: derived", &e.text,
                                                    ImGuiInputTextFlags_EnterReturnsTrue);
        e.editing = ImGui::IsItemActive();
        if (!enter) return false;
        try {
            def.set(next, e.text);
            return true;
        } catch (const std::invalid_argument& e) {
            app.ws().journal().fail(e.what());
            return false;
        }
    }
    }
    return false;
}

void tooltip(const ParamDef& def) {
    if (!ImGui::IsItemHovered()) return;
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(std::string(def.name).c_str());
    ImGui::TextUnformatted(std::string(def.description).c_str());
    ImGui::TextDisabled("range %s   default %s", def.rangeText().c_str(), def.get(Settings{}).c_str());
    ImGui::TextDisabled("right-click: reset to default");
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
}

void parameterRow(const ParamDef& def, StudioApp& app, size_t prefixLen) {
    Settings next = app.ws().settings();
    const std::string name(def.name);
    const std::string label = name.substr(prefixLen) + "##" + name;
    const bool changed = widget(def, next, label, app);
    tooltip(def);
    if (changed) app.ws().applyEdit(name + " = " + def.get(next), next, name);
    if (ImGui::IsItemDeactivatedAfterEdit()) app.ws().endGesture();
    if (ImGui::BeginPopupContextItem(("##reset" + name).c_str())) {
        if (ImGui::MenuItem("Reset to default")) {
            Settings reset = app.ws().settings();
            def.set(reset, def.get(Settings{}));
            app.ws().applyEdit(name + " = default", reset);
        }
        ImGui::EndPopup();
    }
}

void qualityAndDevice(StudioApp& app) {
    ImGui::TextUnformatted("quality");
    for (size_t i = 0; i < std::size(kQualityNames); ++i) {
        const char* name = kQualityNames[i].data(); // string literals of shared/schema.h
        const Quality q = Quality(i);
        ImGui::SameLine();
        if (ImGui::SmallButton(name)) {
            Settings next = app.ws().settings();
            applyQuality(next, q);
            app.ws().applyEdit(std::string("quality ") + name, next);
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("Sample counts, march steps and blur radii of the %s level", name);
    }
    float scale = float(app.ws().view().renderScale);
    if (ImGui::SliderFloat("render scale", &scale, 0.25f, 1.5f, "%.2f x viewport"))
        app.ws().setRenderScale(double(scale));
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Frame size relative to the viewport (not part of the preset)");
    ProgressiveOptions progressive = app.ws().view().progressive;
    if (ImGui::SliderInt("refine frames", &progressive.maxFrames, 1, 256))
        app.ws().setProgressive(progressive);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Progressive refinement: at most this many frames (each with new sample rotations)\n"
            "are averaged while the camera rests; 1 turns it off (not part of the preset)");
    float tol = float(progressive.tolerance);
    if (ImGui::SliderFloat("refine error", &tol, 0.0005f, 0.02f, "%.4f", ImGuiSliderFlags_Logarithmic)) {
        progressive.tolerance = double(tol);
        app.ws().setProgressive(progressive);
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Stop refining once the estimated RMS standard error of visibility and shadow\n"
                          "(over covered pixels) is at most this (%g: half an 8-bit step)",
                          kRefineTolerance);
    const auto devices = app.worker().devices();
    const std::string current = app.worker().deviceName().empty() ? "(default)" : app.worker().deviceName();
    if (ImGui::BeginCombo("device", current.c_str())) {
        if (ImGui::Selectable("(default: first GPU, else CPU)", app.ws().view().device.empty()))
            app.ws().setDevice({});
        for (const auto& d : devices) {
            const std::string index = d.substr(0, d.find(':'));
            if (ImGui::Selectable(d.c_str(), app.ws().view().device == index)) app.ws().setDevice(index);
        }
        ImGui::EndCombo();
    }
}

} // namespace

void drawParametersPanel(StudioApp& app) {
    ImGui::PushItemWidth(-150.0f);
    qualityAndDevice(app);
    ImGui::Separator();
    const auto& table = parameterTable();
    std::string group;
    bool open = false;
    for (const ParamDef& def : table) {
        const std::string name(def.name);
        const std::string g = name.substr(0, name.find('.'));
        if (g != group) {
            group = g;
            const bool defaultOpen = g == "shading" || g == "levels" || g == "occlusion" || g == "shadow";
            open = ImGui::CollapsingHeader(g.c_str(), defaultOpen ? ImGuiTreeNodeFlags_DefaultOpen : 0);
        }
        if (open) parameterRow(def, app, g.size() + 1);
    }
    ImGui::PopItemWidth();
}

} // namespace semshade::studio
