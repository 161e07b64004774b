// The studio's window (StudioApp.hpp): GLFW and ImGui set-up and tear-down, input callbacks,
// keyboard shortcuts and the screenshot of scripted runs.
#include "StudioApp.hpp"
#include "io/Image.hpp"

#include <GLFW/glfw3.h>
#include <cstdio>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <stdexcept>
#include <utility>

namespace semshade::studio {
namespace {

void glfwErrorCallback(int code, const char* text) {
    std::fprintf(stderr, "semshade-studio: GLFW error %d: %s\n", code, text);
}

} // namespace

void StudioApp::noteInput() {
    settleUntil_ = glfwGetTime() + kSettleSeconds;
}

// Every kind of input and window event marks the UI as settling (ImGui's own callbacks chain
// to the ones installed before it: key, char, mouse button, scroll, focus, cursor enter).
void StudioApp::installInputCallbacks(GLFWwindow* w) {
    static const auto note = [](GLFWwindow* win) {
        if (auto* app = static_cast<StudioApp*>(glfwGetWindowUserPointer(win))) app->noteInput();
    };
    glfwSetCharCallback(w, [](GLFWwindow* win, unsigned int) { note(win); });
    glfwSetMouseButtonCallback(w, [](GLFWwindow* win, int, int, int) { note(win); });
    glfwSetScrollCallback(w, [](GLFWwindow* win, double, double) { note(win); });
    glfwSetCursorPosCallback(w, [](GLFWwindow* win, double, double) { note(win); });
    glfwSetCursorEnterCallback(w, [](GLFWwindow* win, int) { note(win); });
    glfwSetWindowFocusCallback(w, [](GLFWwindow* win, int) { note(win); });
    glfwSetWindowSizeCallback(w, [](GLFWwindow* win, int, int) { note(win); });
    glfwSetFramebufferSizeCallback(w, [](GLFWwindow* win, int, int) { note(win); });
    glfwSetWindowRefreshCallback(w, [](GLFWwindow* win) { note(win); });
    glfwSetWindowIconifyCallback(w, [](GLFWwindow* win, int) { note(win); });
    glfwSetWindowCloseCallback(w, [](GLFWwindow* win) { note(win); });
    glfwSetDropCallback(w, [](GLFWwindow* win, int, const char**) { note(win); });
}

void StudioApp::initWindow() {
    glfwSetErrorCallback(glfwErrorCallback);
    if (!glfwInit())
        throw std::runtime_error("cannot initialise GLFW (is DISPLAY set? run under xvfb-run for tests)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(options_.width, options_.height, "semshade studio", nullptr, nullptr);
    if (!window_) {
        glfwTerminate();
        throw std::runtime_error("cannot open a window with OpenGL 3.3 core");
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(0); // the loop paces itself (Xvfb has no vsync)

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    if (options_.noIni) {
        io.IniFilename = nullptr;
    } else {
        // Layout lives in the user's config dir, never in the working directory.
        std::error_code ec;
        std::filesystem::create_directories(configDir_, ec);
        iniPath_ = (configDir_ / "studio-imgui.ini").string();
        io.IniFilename = ec ? nullptr : iniPath_.c_str();
    }
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 0.0f;
    // Ours first: ImGui's backend chains to callbacks installed before it.
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, &StudioApp::keyCallback);
    installInputCallbacks(window_);
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    updateTitle();
}

void StudioApp::shutdownWindow() {
    if (!window_) return;
    worker_.reset(); // joins before the GL context goes
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    viewTexture_.release();
    for (auto& t : thumbnails_)
        if (t.texture) t.texture->release();
    glfwDestroyWindow(window_);
    glfwTerminate();
    window_ = nullptr;
}

void StudioApp::keyCallback(GLFWwindow* w, int key, int /*scancode*/, int action, int mods) {
    auto* app = static_cast<StudioApp*>(glfwGetWindowUserPointer(w));
    if (!app) return;
    app->noteInput();
    if (action == GLFW_PRESS || action == GLFW_REPEAT) app->keyPresses_.push_back({key, mods});
}

void StudioApp::handleShortcuts() {
    const std::vector<KeyPress> presses = std::exchange(keyPresses_, {});
    enterPressed_ = false;
    for (const KeyPress& k : presses)
        enterPressed_ |= k.key == GLFW_KEY_ENTER || k.key == GLFW_KEY_KP_ENTER;
    if (ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) return; // a dialog has the keys
    // Ctrl+Q quits from a text field too: no text field uses it, and WantTextInput is a frame
    // old, so the first key after a dialog closed would otherwise be lost (quitting still
    // asks before unsaved changes are discarded).
    for (const KeyPress& k : presses)
        if (k.key == GLFW_KEY_Q && (k.mods & GLFW_MOD_CONTROL) != 0)
            glfwSetWindowShouldClose(window_, GLFW_TRUE);
    if (ImGui::GetIO().WantTextInput) return;
    for (const KeyPress& k : presses)
        handleKey(k.key, k.mods);
}

void StudioApp::handleKey(int key, int mods) {
    const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0, shift = (mods & GLFW_MOD_SHIFT) != 0;
    if (ctrl) {
        if (key == GLFW_KEY_Z) shift ? ws_.redo() : ws_.undo();
        if (key == GLFW_KEY_Y) ws_.redo();
        if (key == GLFW_KEY_S) shift ? openSaveAs() : save();
        return;
    }
    // Arrows orbit 5 degrees, as a drag in the arrow's direction would.
    const double step = glm::radians(5.0);
    switch (key) {
    case GLFW_KEY_P:
        tools.mode = tools.mode == ViewportMode::Paint ? ViewportMode::Navigate : ViewportMode::Paint;
        break;
    case GLFW_KEY_R:
        camera_->reset(double(std::max(viewportWidth_, 1)) / std::max(viewportHeight_, 1));
        break;
    case GLFW_KEY_LEFT:
        camera_->orbitPixels(-1.0, 0.0, step);
        break;
    case GLFW_KEY_RIGHT:
        camera_->orbitPixels(1.0, 0.0, step);
        break;
    case GLFW_KEY_UP:
        camera_->orbitPixels(0.0, -1.0, step);
        break;
    case GLFW_KEY_DOWN:
        camera_->orbitPixels(0.0, 1.0, step);
        break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
        camera_->zoom(1.0);
        break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
        camera_->zoom(-1.0);
        break;
    case GLFW_KEY_ESCAPE:
        tools.selectedNode = -1;
        break;
    default:
        break;
    }
}

bool StudioApp::takeScreenshot(const std::string& path, int w, int h) {
    try {
        io::Image img;
        img.width = w;
        img.height = h;
        img.channels = {"R", "G", "B"};
        img.floats = readBackBuffer(w, h);
        io::writeImage(path, img);
        ws_.journal().note("screenshot " + path);
        return true;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "semshade-studio: error: screenshot: %s\n", e.what());
        return false;
    }
}

} // namespace semshade::studio
