// semshade-studio: the illustrator's window onto the same core API the CLI uses. This is the
// boundary where exceptions become one-line messages and an exit status.
#include "StudioApp.hpp"
#include "scene/SceneSource.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    semshade::studio::StudioOptions o;
    CLI::App app{
        "semshade-studio: paint which regions cast occlusion and shadows, tune levels, inspect buffers, "
        "edit presets"};
    app.set_version_flag("--version", "semshade-studio 0.1.0");
    app.add_option("--scene", o.scene, semshade::kSceneSpecHelp)->type_name("SPEC")->capture_default_str();
    app.add_option(
           "--preset", o.preset,
           "Preset JSON file to edit, or the name of a user or shipped preset (see `semshade preset list`)")
        ->type_name("NAME|FILE");
    app.add_option("--device", o.device, "OpenCL device: index or name part (see `semshade devices`)")
        ->type_name("INDEX|NAME");
    app.add_option("--width", o.width, "Window width in pixels")
        ->capture_default_str()
        ->check(CLI::Range(200, 16384));
    app.add_option("--height", o.height, "Window height in pixels")
        ->capture_default_str()
        ->check(CLI::Range(150, 16384));
    app.add_option("--view", o.view,
                   "Buffer shown in the viewport (final, depth, normal, id, region, occlusion, ...)")
        ->type_name("NAME")
        ->check(CLI::IsMember(semshade::Renderer::aovNames()))
        ->capture_default_str();
    app.add_option("--render-scale", o.renderScale, "Frame size relative to the viewport")
        ->capture_default_str()
        ->check(CLI::Range(0.1, 2.0));
    app.add_option("--refine", o.refineFrames,
                   "Progressive refinement: most frames accumulated while the camera rests (1: off; the "
                   "Parameters panel sets it too)")
        ->capture_default_str()
        ->check(CLI::Range(1, 4096));
    app.add_flag("--paint", o.paint, "Start in paint mode");
    app.add_option(
           "--frames", o.frames,
           "Testing: exit after this many UI frames once the newest frame is on screen (0: run until closed)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--screenshot", o.screenshot,
                   "Testing: with --frames, write the window as PNG before exiting")
        ->type_name("FILE");
    app.add_flag("--no-ini", o.noIni, "Do not read or write the window layout file (tests)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);
        std::fprintf(stderr, "semshade-studio: error: %s (see 'semshade-studio --help')\n", e.what());
        return 1;
    }
    if (!o.screenshot.empty() && o.frames == 0) {
        std::fprintf(stderr, "semshade-studio: error: --screenshot needs --frames N\n");
        return 1;
    }
    try {
        semshade::studio::StudioApp studio(o);
        return studio.run();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "semshade-studio: error: %s\n", e.what());
        return 1;
    }
}
