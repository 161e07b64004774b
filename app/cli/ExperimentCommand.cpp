// semshade experiment clutter-zoom: the paper's Fig. 5. The default scene rendered at the four
// zoom stages of presets/hiv-zoom-{1..4}.json (their camera bookmarks stage1..4 span the depth
// thresholds) with five looks — SSAO baseline, semantic SSDO, semantic SSDO + shadows, flat and
// semantic SSDO + semantic outlines — each measured with Feature Congestion (core/metrics).
// Writes into --out, all or none (committed together after the last, io/OutputSet.hpp):
//   zoomN-CONFIG.png        the 20 renders (the measured pixels: `semshade clutter` on a file
//                           gives the CSV's number)
//   clutter-zoom.csv        zoom,distance,config,clutter,color,contrast,orientation,image
//   clutter-zoom.md         a Markdown table, configurations × zoom levels
//   clutter-zoom-sheet.png  contact sheet: rows = configuration, columns = zoom, value under each
//   clutter-zoom-plot.png   clutter vs zoom per configuration (app/cli/plot_clutter_zoom.py,
//                           matplotlib), unless --no-plot
#include "CliProgress.hpp"
#include "CliUtil.hpp"
#include "Commands.hpp"
#include "ZoomStages.hpp"
#include "cl/Context.hpp"
#include "io/AtomicFile.hpp"
#include "io/Image.hpp"
#include "io/InstallPaths.hpp"
#include "io/OutputSet.hpp"
#include "metrics/FeatureCongestion.hpp"
#include "preset/Preset.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <malloc.h>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace semshade::cli {
namespace {

namespace fs = std::filesystem;

struct Config {
    const char* key;    ///< file-name part and CSV value
    const char* label;  ///< contact sheet / table / plot
    const char* preset; ///< shipped preset laid over the zoom stage's preset
};

// The stage presets carry the camera, the thresholds and the radii; each configuration changes
// only the shading mode, the shadow / bounce strengths and (the fifth, added after the paper's
// four) the outlines, so the looks differ in nothing else. "semantic" keeps the stage's bounce
// (SSDO's colour bleeding) and drops the shadows; "semantic-outlines" is "semantic" plus the
// outline pass, so the pair measures what the lines alone add.
constexpr Config kConfigs[] = {
    {"ssao", "SSAO baseline", "ssao-baseline"},
    {"semantic", "semantic SSDO", "semantic"},
    {"semantic-shadows", "semantic SSDO + shadows", "semantic-shadows"},
    {"flat", "flat (reference)", "flat"},
    {"semantic-outlines", "semantic SSDO + outlines", "semantic-outlines"},
};
constexpr int kZoomLevels = 4;

struct Measurement {
    int zoom = 0;
    double distance = 0.0;
    const Config* config = nullptr;
    metrics::FeatureCongestion fc;
    std::string image; ///< file name inside --out
    io::Image pixels;  ///< the 8-bit-quantised display image that was measured
};

struct ExperimentOptions {
    std::string out = "clutter-zoom";
    int width = 1280, height = 720;
    std::string size; ///< --size WxH, the older spelling of --width/--height (checked by sizeWxH)
    std::string scene = "builtin:hiv";
    std::string device;
    bool noPlot = false;
};

/// The display image as the PNG stores it (k/255), so the measurement is that of the file.
io::Image quantised(io::Image img) {
    for (float& v : img.floats)
        v = float(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)) / 255.0f;
    return img;
}

std::string fixed(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

std::string csvOf(const std::vector<Measurement>& ms) {
    std::ostringstream s;
    s << "zoom,distance,config,clutter,color,contrast,orientation,image\n";
    for (const auto& m : ms)
        s << m.zoom << "," << fixed(m.distance, 1) << "," << m.config->key << "," << fixed(m.fc.clutter, 6)
          << "," << fixed(m.fc.colorMean, 6) << "," << fixed(m.fc.contrastMean, 6) << ","
          << fixed(m.fc.orientationMean, 6) << "," << m.image << "\n";
    return s.str();
}

const Measurement& find(const std::vector<Measurement>& ms, int zoom, const Config& c) {
    for (const auto& m : ms)
        if (m.zoom == zoom && m.config == &c) return m;
    throw std::logic_error("clutter-zoom: missing measurement");
}

std::string markdownOf(const std::vector<Measurement>& ms, int w, int h) {
    std::ostringstream s;
    s << "Feature Congestion (Rosenholtz et al. 2007) of builtin:hiv at " << w << "x" << h << "\n\n";
    s << "| configuration |";
    for (int z = 1; z <= kZoomLevels; ++z)
        s << " zoom " << z << " (" << fixed(find(ms, z, kConfigs[0]).distance, 0) << " Å) |";
    s << "\n|---|";
    for (int z = 1; z <= kZoomLevels; ++z)
        s << "---:|";
    s << "\n";
    for (const auto& c : kConfigs) {
        s << "| " << c.label << " |";
        for (int z = 1; z <= kZoomLevels; ++z)
            s << " " << fixed(find(ms, z, c).fc.clutter, 3) << " |";
        s << "\n";
    }
    s << "| semantic SSDO / SSAO |";
    for (int z = 1; z <= kZoomLevels; ++z)
        s << " " << fixed(find(ms, z, kConfigs[1]).fc.clutter / find(ms, z, kConfigs[0]).fc.clutter, 3)
          << " |";
    s << "\n";
    return s.str();
}

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; // fonts-dejavu-core

void text(OIIO::ImageBuf& buf, int x, int y, const std::string& t, int size, float grey,
          OIIO::ImageBufAlgo::TextAlignX align = OIIO::ImageBufAlgo::TextAlignX::Left) {
    const float colour[3] = {grey, grey, grey};
    if (!OIIO::ImageBufAlgo::render_text(buf, x, y, t, size, kFont, colour, align))
        throw std::runtime_error(std::string("contact sheet: cannot draw text with ") + kFont + ": " +
                                 buf.geterror());
}

int textWidth(const std::string& t, int size) {
    const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(t, size, kFont);
    if (!r.defined())
        throw std::runtime_error(std::string("contact sheet: cannot measure text with ") + kFont);
    return r.width();
}

// OIIO 2.4's render_text decodes UTF-8 wrongly (U+00C5 comes out as U+0005), so a label's
// "Å" is drawn as an 'A' with a small 'o' set just above its cap height: distances stay in
// Å on the sheet, as everywhere else.
const std::string kAngstrom = "\xc3\x85";

std::string withPlainA(std::string t) {
    for (size_t at; (at = t.find(kAngstrom)) != std::string::npos;)
        t.replace(at, kAngstrom.size(), "A");
    return t;
}

/// A label centred on x, with each "Å" composed as described above.
void centredLabel(OIIO::ImageBuf& buf, int x, int y, const std::string& t, int size, float grey) {
    const std::string plain = withPlainA(t);
    const int left = x - textWidth(plain, size) / 2;
    text(buf, left, y, plain, size, grey);
    const int ring = std::max(6, size / 2), capHeight = int(std::lround(0.73 * size));
    for (size_t from = 0, at; (at = t.find(kAngstrom, from)) != std::string::npos; from = at + 1) {
        const std::string before = withPlainA(t.substr(0, at));
        const int centre = left +
                           (before.empty() ? 0 : textWidth(before + "A", size) - textWidth("A", size)) +
                           textWidth("A", size) / 2;
        text(buf, centre, y - capHeight - 1, "o", ring, grey, OIIO::ImageBufAlgo::TextAlignX::Center);
    }
}

std::string angstroms(double distance) {
    return fixed(distance, 0) + " " + kAngstrom;
}

/// Rows = configuration, columns = zoom level; under each thumbnail its clutter value.
io::Image contactSheet(const std::vector<Measurement>& ms, int w, int h) {
    const int font = 15, pad = 8;
    const int thumbW = std::min(w, 320), thumbH = std::max(1, int(std::lround(double(h) * thumbW / w)));
    int colW = std::max(thumbW, textWidth("clutter 88.888", font) + 2 * pad), left = 0;
    for (int z = 1; z <= kZoomLevels; ++z)
        colW = std::max(
            colW,
            textWidth(withPlainA("zoom 4 (" + angstroms(find(ms, z, kConfigs[0]).distance) + ")"), font) +
                2 * pad);
    for (const auto& c : kConfigs)
        left = std::max(left, textWidth(c.label, font) + 2 * pad);
    const int top = font + 2 * pad, label = font + 2 * pad, rowH = thumbH + label;
    const int sheetW = left + kZoomLevels * colW + pad, sheetH = top + int(std::size(kConfigs)) * rowH;
    OIIO::ImageBuf sheet(OIIO::ImageSpec(sheetW, sheetH, 3, OIIO::TypeDesc::FLOAT));
    const float background[3] = {1.0f, 1.0f, 1.0f};
    OIIO::ImageBufAlgo::fill(sheet, background);
    const auto centre = OIIO::ImageBufAlgo::TextAlignX::Center;
    for (int z = 1; z <= kZoomLevels; ++z)
        centredLabel(sheet, left + (z - 1) * colW + colW / 2, top - pad,
                     "zoom " + std::to_string(z) + " (" + angstroms(find(ms, z, kConfigs[0]).distance) + ")",
                     font, 0.1f);
    for (size_t row = 0; row < std::size(kConfigs); ++row) {
        const Config& c = kConfigs[row];
        const int y0 = top + int(row) * rowH;
        text(sheet, pad, y0 + thumbH / 2 + font / 2, c.label, font, 0.1f);
        for (int z = 1; z <= kZoomLevels; ++z) {
            const Measurement& m = find(ms, z, c);
            OIIO::ImageBuf full(OIIO::ImageSpec(m.pixels.width, m.pixels.height, 3, OIIO::TypeDesc::FLOAT),
                                const_cast<float*>(m.pixels.floats.data()));
            OIIO::ImageBuf thumb =
                OIIO::ImageBufAlgo::resize(full, "", 0.0f, OIIO::ROI(0, thumbW, 0, thumbH, 0, 1, 0, 3));
            const int x0 = left + (z - 1) * colW + (colW - thumbW) / 2;
            if (thumb.has_error() || !OIIO::ImageBufAlgo::paste(sheet, x0, y0, 0, 0, thumb))
                throw std::runtime_error("contact sheet: " + thumb.geterror() + sheet.geterror());
            text(sheet, left + (z - 1) * colW + colW / 2, y0 + thumbH + font + pad / 2,
                 "clutter " + fixed(m.fc.clutter, 3), font, 0.1f, centre);
        }
    }
    io::Image img;
    img.width = sheetW;
    img.height = sheetH;
    img.channels = {"R", "G", "B"};
    img.floats.resize(size_t(sheetW) * sheetH * 3);
    if (!sheet.get_pixels(OIIO::ROI(0, sheetW, 0, sheetH, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                          img.floats.data()))
        throw std::runtime_error("contact sheet: " + sheet.geterror());
    return img;
}

/// Shell-quotes one argument for std::system.
std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char ch : s)
        q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
}

std::string imageName(int zoom, const Config& c) {
    return "zoom" + std::to_string(zoom) + "-" + c.key + ".png";
}

int runClutterZoom(const ExperimentOptions& o) {
    mallopt(M_MMAP_THRESHOLD, 1 << 30); // see ClutterCommand: many image-sized planes
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    // Both spellings of the size were range-checked when the command line was parsed.
    const std::array<int, 2> sides =
        o.size.empty() ? std::array<int, 2>{o.width, o.height} : sideLengths(o.size);
    const int w = sides[0], h = sides[1];
    const fs::path out = o.out;
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
        throw std::runtime_error("--out " + o.out + ": cannot create the directory");
    // Every file the run will write, checked before minutes of rendering.
    std::vector<fs::path> files = {"clutter-zoom.csv", "clutter-zoom.md", "clutter-zoom-sheet.png"};
    if (!o.noPlot) files.push_back("clutter-zoom-plot.png");
    for (int z = 1; z <= kZoomLevels; ++z)
        for (const Config& c : kConfigs)
            files.push_back(imageName(z, c));
    for (const fs::path& f : files)
        io::checkWritableTarget(out / f);
    const fs::path plotScript = dataDir() / "scripts" / "plot_clutter_zoom.py";
    if (!o.noPlot && !fs::exists(plotScript))
        throw std::runtime_error(plotScript.string() + ": plot script missing");

    std::printf("clutter-zoom: loading %s\n", o.scene.c_str());
    std::fflush(stdout);
    const Scene scene = loadSceneReporting(o.scene);
    scene.validate();
    cl::Context ctx(cl::selectDevice(o.device));
    ctx.setProgress(&progress());
    Renderer renderer(ctx, scene);

    // Every file of the run, renders included, is staged and committed after the last (the
    // plot too, drawn from the staged CSV): an interrupted or failed run leaves none of them.
    io::OutputSet staged;
    std::vector<Measurement> ms;
    const int total = kZoomLevels * int(std::size(kConfigs));
    for (int z = 1; z <= kZoomLevels; ++z) {
        const ZoomStage zoom = loadZoomStage(z);
        const Settings& stage = zoom.settings;
        const Camera camera = makeCamera(scene, zoom.camera, w, h);
        for (const Config& c : kConfigs) {
            const auto t0 = std::chrono::steady_clock::now();
            renderer.setSettings(loadPreset(shippedPresetPath(c.preset), stage));
            renderer.render(camera, FrameSize::of(w, h));
            Measurement m;
            m.zoom = z;
            m.distance = *zoom.camera.distance;
            m.config = &c;
            m.pixels = quantised(renderer.readAov("final"));
            m.image = imageName(z, c);
            io::writeImage(staged, out / m.image, m.pixels);
            const auto t1 = std::chrono::steady_clock::now();
            m.fc = metrics::featureCongestion(m.pixels.width, m.pixels.height, m.pixels.channelCount(),
                                              m.pixels.floats.data());
            const auto t2 = std::chrono::steady_clock::now();
            std::printf(
                "[%2zu/%d] zoom %d (%.0f Å) %-24s clutter %.4f  (render %.2f s, clutter %.2f s) -> %s\n",
                ms.size() + 1, total, z, *zoom.camera.distance, c.label, m.fc.clutter,
                std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count(), (out / m.image).c_str());
            std::fflush(stdout);
            ms.push_back(std::move(m));
        }
    }

    const fs::path csv = out / "clutter-zoom.csv", md = out / "clutter-zoom.md",
                   sheet = out / "clutter-zoom-sheet.png";
    staged.stageText(csv, csvOf(ms));
    staged.stageText(md, markdownOf(ms, w, h));
    io::writeImage(staged, sheet, contactSheet(ms, w, h));
    const fs::path plot = out / "clutter-zoom-plot.png";
    if (!o.noPlot)
        staged.stage(plot, [&](const fs::path& temp) {
            const std::string cmd = quoted(SEMSHADE_PYTHON3) + " " + quoted(plotScript.string()) + " " +
                                    quoted(staged.temporaryOf(csv).string()) + " " + quoted(temp.string());
            std::fflush(stdout);
            if (std::system(cmd.c_str()) != 0)
                throw std::runtime_error("plot failed: " + cmd +
                                         " (needs python3-matplotlib; --no-plot skips it)");
        });
    staged.commit();
    std::printf("wrote %s\nwrote %s\nwrote %s\n", csv.c_str(), md.c_str(), sheet.c_str());
    if (!o.noPlot) std::printf("wrote %s\n", plot.c_str());
    std::printf("%s", markdownOf(ms, w, h).c_str());
    return 0;
}

} // namespace

Action addExperimentCommand(CLI::App& app) {
    auto o = std::make_shared<ExperimentOptions>();
    CLI::App* cmd = app.add_subcommand("experiment", "Reproduce an experiment of the paper");
    cmd->require_subcommand(1);
    CLI::App* zoom =
        cmd->add_subcommand("clutter-zoom", "Fig. 5: Feature Congestion of SSAO, semantic SSDO (+ shadows, + "
                                            "outlines) and flat at four zoom levels");
    zoom->add_option("--out", o->out, "Output directory (created)")->capture_default_str();
    const CLI::Validator side = numberIn(16, 8192, true);
    zoom->add_option("--width", o->width, "Render width in pixels")->check(side)->capture_default_str();
    zoom->add_option("--height", o->height, "Render height in pixels")->check(side)->capture_default_str();
    // One string checked whole (not split at 'x' by CLI11, which drops empty sides), so the
    // message quotes what was given: "--size 96x: '96x': '' is not a whole number".
    zoom->add_option("--size", o->size, "Render size as WIDTHxHEIGHT (instead of --width/--height)")
        ->check(sizeWxH(16, 8192))
        ->type_name("WxH")
        ->excludes("--width")
        ->excludes("--height");
    zoom->add_option("--scene", o->scene, "Scene (the zoom presets are made for builtin:hiv)")
        ->capture_default_str();
    zoom->add_flag("--no-plot", o->noPlot, "Skip the matplotlib line plot");
    addDeviceOption(*zoom, o->device);
    addQuietOption(*zoom);
    return [o] { return runClutterZoom(*o); };
}

} // namespace semshade::cli
