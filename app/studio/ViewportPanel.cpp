// The viewport: the Renderer's frame in a GL texture filling the panel, orbit / pan / zoom,
// paint mode (hover highlights the compartment under the cursor at the active level, click or
// drag sets the chosen flag on it), the level readout and the threshold bar.
#include "Panels.hpp"
#include "StudioApp.hpp"

#include <GLFW/glfw3.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <imgui.h>

namespace semshade::studio {
namespace {

const char* paintValueName(PaintValue v) {
    switch (v) {
    case PaintValue::Off:
        return "off";
    case PaintValue::On:
        return "on";
    case PaintValue::Inherit:
        return "inherit";
    }
    return "";
}

void drawToolbar(StudioApp& app) {
    int m = app.tools.mode == ViewportMode::Paint ? 1 : 0;
    ImGui::RadioButton("Navigate", &m, 0);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Left drag: orbit; middle or Shift+left drag: pan; wheel or +/-: zoom; arrows: orbit; R: reset");
    ImGui::SameLine();
    ImGui::RadioButton("Paint (P)", &m, 1);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Left click/drag: set the flag on the compartment under the brush at the active level;\n"
            "right drag: orbit; middle drag: pan; Ctrl+Z / Ctrl+Shift+Z: undo / redo");
    app.tools.mode = m == 1 ? ViewportMode::Paint : ViewportMode::Navigate;
    if (app.tools.mode == ViewportMode::Paint) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(150);
        if (ImGui::BeginCombo("##flag", flagLabel(app.tools.paintFlag))) {
            for (RegionFlag f : kRegionFlags)
                if (ImGui::Selectable(flagLabel(f), f == app.tools.paintFlag)) app.tools.paintFlag = f;
            ImGui::EndCombo();
        }
        ImGui::SameLine();
        int v = int(app.tools.paintValue);
        ImGui::RadioButton("off", &v, int(PaintValue::Off));
        ImGui::SameLine();
        ImGui::RadioButton("on", &v, int(PaintValue::On));
        ImGui::SameLine();
        ImGui::RadioButton("inherit", &v, int(PaintValue::Inherit));
        app.tools.paintValue = PaintValue(v);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(90);
        ImGui::SliderInt("brush px", &app.tools.brushRadius, 0, 60);
    }
    ImGui::SameLine();
    const float progressW = 250.0f;
    ImGui::SetCursorPosX(std::max(ImGui::GetCursorPosX(), ImGui::GetWindowContentRegionMax().x - progressW));
    RenderWorker& w = app.worker();
    const std::optional<RenderResult>& f = app.frame();
    const Progress* p = f ? &f->stats.progress : nullptr;
    char label[96];
    if (w.busy() && p && f->id == app.lastSubmitted() && !p->converged) {
        // Refining the shown view: frames accumulated of at most maxFrames, and the error estimate.
        if (p->blurredError >= 0.0)
            std::snprintf(label, sizeof label, "refining %d/%d  err %.4f", p->frames, p->maxFrames,
                          p->blurredError);
        else
            std::snprintf(label, sizeof label, "refining %d/%d", p->frames, p->maxFrames);
        ImGui::ProgressBar(float(p->frames) / float(std::max(p->maxFrames, 1)), ImVec2(progressW, 0), label);
    } else if (w.busy()) {
        // Renderer::render is one blocking call: progress is elapsed time against the last frame's.
        const double expected = f ? std::max(f->renderMs, 1.0) : 1000.0;
        const float fr = float(std::min(w.busySeconds() * 1000.0 / expected, 0.99));
        std::snprintf(label, sizeof label, "rendering... %.1f s", w.busySeconds());
        ImGui::ProgressBar(fr, ImVec2(progressW, 0), label);
    } else if (f) {
        if (p->maxFrames > 1)
            ImGui::TextDisabled("%dx%d %.0f ms  %s %d", f->display.width, f->display.height, f->renderMs,
                                p->converged ? "converged at" : "stopped at", p->frames);
        else
            ImGui::TextDisabled("%dx%d  %.0f ms", f->display.width, f->display.height, f->renderMs);
    } else {
        ImGui::TextDisabled("starting..."); // the line must end in an item, or the image starts beside it
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "Progressive refinement: while the camera rests, frames with new sample rotations are\n"
            "averaged until the estimated error of visibility and shadow is below %.4f or %d\n"
            "frames are in; any change restarts. The Parameters panel sets both.",
            app.ws().view().progressive.tolerance, app.ws().view().progressive.maxFrames);
}

// Window pixel → frame pixel (nullopt outside the image).
bool toFramePixel(const RenderResult& f, ImVec2 areaMin, ImVec2 areaSize, ImVec2 mouse, int& x, int& y) {
    if (areaSize.x <= 0 || areaSize.y <= 0) return false;
    const float u = (mouse.x - areaMin.x) / areaSize.x, v = (mouse.y - areaMin.y) / areaSize.y;
    if (u < 0 || v < 0 || u >= 1 || v >= 1) return false;
    x = std::clamp(int(u * f.display.width), 0, f.display.width - 1);
    y = std::clamp(int(v * f.display.height), 0, f.display.height - 1);
    return true;
}

void paintAt(StudioApp& app, const RenderResult& f, int x, int y, float framePerWindowPixel) {
    const Scene& scene = app.ws().scene();
    const int radius = int(std::lround(app.tools.brushRadius * framePerWindowPixel));
    const auto nodes = nodesUnderBrush(scene, f.ids, app.paintLevel(), x, y, radius);
    if (nodes.empty()) return;
    Settings next = app.ws().settings();
    const std::optional<bool> value = app.tools.paintValue == PaintValue::Inherit
                                          ? std::nullopt
                                          : std::optional<bool>(app.tools.paintValue == PaintValue::On);
    bool changed = false;
    for (int n : nodes)
        changed |= setOwnFlag(next, scene.path(n), app.tools.paintFlag, value);
    if (!changed) return;
    std::string label = std::string("paint ") + flagLabel(app.tools.paintFlag) + " " +
                        paintValueName(app.tools.paintValue) + ": ";
    for (size_t i = 0; i < nodes.size(); ++i)
        label += (i ? ", " : "") + scene.path(nodes[i]);
    app.ws().applyEdit(label, next, "paint");
}

void drawStatus(StudioApp& app, ImVec2 areaMin, ImVec2 areaSize) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(areaMin, ImVec2(areaMin.x + areaSize.x, areaMin.y + areaSize.y),
                      IM_COL32(12, 12, 14, 255));
    RenderWorker& w = app.worker();
    const ImVec2 after = ImGui::GetCursorScreenPos();
    ImGui::SetCursorScreenPos(ImVec2(areaMin.x + 20, areaMin.y + 20));
    // A child keeps wrapped lines inside the image area.
    if (ImGui::BeginChild("##status",
                          ImVec2(std::max(areaSize.x - 40, 1.0f), std::max(areaSize.y - 40, 1.0f)), false,
                          ImGuiWindowFlags_NoInputs | ImGuiWindowFlags_NoBackground)) {
        if (w.deviceFailed()) {
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "No OpenCL device");
            ImGui::Spacing();
            ImGui::TextWrapped("%s", w.deviceStatus().c_str());
            ImGui::Spacing();
            ImGui::TextWrapped(
                "semshade renders through OpenCL. On Debian/Ubuntu install the portable CPU driver:");
            ImGui::TextUnformatted("    sudo apt-get install pocl-opencl-icd ocl-icd-libopencl1 clinfo");
            ImGui::TextWrapped("then check with `clinfo -l` (or `semshade devices`) and restart the studio.");
        } else {
            ImGui::TextUnformatted(w.deviceStatus() == "ready"
                                       ? "rendering the first frame..."
                                       : (w.deviceStatus() + " (building kernels)...").c_str());
        }
    }
    ImGui::EndChild();
    ImGui::SetCursorScreenPos(after);
}

void drawReadout(StudioApp& app) {
    CameraController& cam = app.camera();
    const double d = cam.sceneDistance();
    const RegionLevels& lv = app.ws().levels();
    const LevelSelection s = lv.select(d);
    ImGui::Text("distance %.1f Å", d);
    ImGui::SameLine();
    ImGui::TextDisabled("|");
    ImGui::SameLine();
    ImGui::Text("k: %s", lv.levelName(s.levelK).c_str());
    ImGui::SameLine();
    ImGui::Text("k+1: %s", lv.levelName(s.levelK1).c_str());
    ImGui::SameLine();
    ImGui::Text("t = %.3f", double(s.t));
    if (app.tools.mode == ViewportMode::Paint) {
        ImGui::SameLine();
        ImGui::TextDisabled("|");
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "painting at %s",
                           lv.levelName(StudioApp::dominantLevel(s)).c_str());
    }
}

} // namespace

void drawViewportPanel(StudioApp& app) {
    ImGuiIO& io = ImGui::GetIO();
    drawToolbar(app);
    const float readoutH = ImGui::GetFrameHeightWithSpacing() * 1.0f + 52.0f;
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const ImVec2 areaSize(std::max(avail.x, 0.0f), std::max(avail.y - readoutH, 0.0f));
    const ImVec2 areaMin = ImGui::GetCursorScreenPos();
    app.setViewportSize(int(areaSize.x), int(areaSize.y));
    if (areaSize.x < 8 || areaSize.y < 8) { // window too small: no viewport, no crash
        app.setViewportSize(0, 0);
        ImGui::TextDisabled("(window too small)");
        return;
    }

    ImGui::InvisibleButton("##viewport", areaSize,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
    const ImVec2 areaMax(areaMin.x + areaSize.x, areaMin.y + areaSize.y);
    const auto& frame = app.frame();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    if (frame && app.viewTexture().valid()) {
        dl->AddImage(app.viewTexture().imguiId(), areaMin, areaMax);
    } else {
        drawStatus(app, areaMin, areaSize);
    }

    // Camera.
    CameraController& cam = app.camera();
    if (hovered && io.MouseWheel != 0.0f) cam.zoom(io.MouseWheel);
    const ImVec2 md = io.MouseDelta;
    const bool paint = app.tools.mode == ViewportMode::Paint;
    if (active && (md.x != 0.0f || md.y != 0.0f)) {
        const bool left = ImGui::IsMouseDown(ImGuiMouseButton_Left),
                   right = ImGui::IsMouseDown(ImGuiMouseButton_Right),
                   middle = ImGui::IsMouseDown(ImGuiMouseButton_Middle);
        const bool pan = middle || (!paint && left && io.KeyShift) || (!paint && right);
        const bool orbit = !pan && ((!paint && left) || (paint && right));
        if (pan)
            cam.panPixels(md.x, md.y, areaSize.y);
        else if (orbit)
            cam.orbitPixels(md.x, md.y);
    }

    // Hover and paint.
    int px = -1, py = -1;
    const bool onImage = frame && frame->ok && toFramePixel(*frame, areaMin, areaSize, io.MousePos, px, py);
    int hoverNode = -1;
    if (onImage && hovered) {
        app.tools.probeX = px;
        app.tools.probeY = py;
        if (const auto inst = instanceAt(frame->ids, px, py))
            hoverNode = paintNode(app.ws().scene(), *inst, app.paintLevel());
    }
    if (paint) {
        if (hovered)
            app.setHighlight(hoverNode, false);
        else
            app.setHighlight(app.tools.selectedNode, true);
        if (onImage && active && ImGui::IsMouseDown(ImGuiMouseButton_Left) && !io.KeyShift)
            paintAt(app, *frame, px, py, float(frame->display.width) / areaSize.x);
        if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) app.ws().endGesture();
        if (hovered && app.tools.brushRadius > 0)
            dl->AddCircle(io.MousePos, float(app.tools.brushRadius), IM_COL32(255, 210, 60, 220), 48, 1.5f);
        if (hovered && hoverNode >= 0) {
            const std::string path = app.ws().scene().path(hoverNode);
            const auto own = ownFlag(app.ws().settings(), path, app.tools.paintFlag);
            const bool eff =
                resolveFlags(app.ws().scene(), app.ws().settings()).get(hoverNode, app.tools.paintFlag);
            ImGui::SetTooltip("%s\n%s: %s (%s)\nclick: %s", path.c_str(), flagLabel(app.tools.paintFlag),
                              eff ? "on" : "off", own ? "set here" : "inherited",
                              paintValueName(app.tools.paintValue));
        }
    } else {
        app.setHighlight(app.tools.selectedNode, true);
    }

    // Readout and threshold bar under the image.
    ImGui::SetCursorScreenPos(ImVec2(areaMin.x, areaMax.y + 4));
    drawReadout(app);
    drawThresholdBar(app);
}

} // namespace semshade::studio
