// The multiscale (Chameleon) colour scheme's per-level colour tables (MultiscaleColors.hpp).
#include "scene/MultiscaleColors.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <map>
#include <string>

namespace semshade {
namespace {

color::Oklch fromPacked(PackedColor c) {
    return color::toOklch(color::toOklab(color::unpackLinear(c)));
}

} // namespace

namespace {
constexpr double kRootChroma = 0.15;
} // namespace

color::Oklch MultiscaleColors::rootColor(int i) {
    // Hues far apart in Oklab (blue, orange, green, red, violet, yellow, teal, magenta), so
    // the first two compartments are the paper's Fig. 1 pair: blue plasma, orange virion.
    static constexpr std::array<double, 8> kHues = {255.0, 55.0, 145.0, 20.0, 305.0, 95.0, 200.0, 340.0};
    const int round = i / int(kHues.size());
    color::Oklch c{round % 2 ? 0.54 : 0.62, kRootChroma, kHues[size_t(i) % kHues.size()]};
    return color::clampChroma(c);
}

color::Oklch MultiscaleColors::childColor(const color::Oklch& parent, int i, int n) {
    if (n <= 1) return parent;
    // Even lightness steps over a span that grows with the number of children; the span is
    // shifted (not squeezed) to stay within [kMinL, kMaxL], so that no child goes black or
    // white however deep it lies (lit and tone-mapped, a cap of 0.93 washed the capsid's subtree out to
    // white).
    constexpr double kMinL = 0.38, kMaxL = 0.72;
    const double u = double(i) / double(n - 1) - 0.5; // -0.5 .. 0.5
    const double span = std::min(0.24 + 0.02 * (n - 2), 0.36);
    double lo = parent.L - 0.5 * span, hi = parent.L + 0.5 * span;
    if (lo < kMinL) hi += kMinL - lo, lo = kMinL;
    if (hi > kMaxL) lo -= hi - kMaxL, hi = kMaxL;
    lo = std::max(lo, kMinL);
    color::Oklch c = parent;
    c.L = lo + (u + 0.5) * (hi - lo);
    // Darker children more saturated, lighter ones less (as watercolour washes are), about a
    // chroma pulled halfway back to the roots' chroma each generation, so a deep child is neither
    // grey nor garish; with many children every other one is less saturated again, so
    // neighbours in lightness also differ in chroma.
    c.C = (0.5 * parent.C + 0.5 * kRootChroma) * (1.0 - 0.8 * u) * (n > 3 && i % 2 ? 0.75 : 1.0);
    return color::clampChroma(c);
}

float MultiscaleColors::elementScale(std::string_view element) {
    std::string e(element);
    for (char& ch : e)
        ch = char(std::toupper(static_cast<unsigned char>(ch)));
    if (e == "C") return 1.0f;
    if (e == "N") return 0.84f;
    if (e == "O") return 0.80f;
    if (e == "S") return 1.12f;
    if (e == "P") return 1.08f;
    if (e == "H" || e == "D") return 1.10f;
    return e.empty() ? 1.0f : 0.92f;
}

float MultiscaleColors::atomWeight(const LevelSelection& sel, int atomLevel) {
    if (sel.levelK == atomLevel) return 1.0f;
    return sel.levelK1 == atomLevel ? sel.t : 0.0f;
}

MultiscaleColors::MultiscaleColors(const Scene& scene,
                                   const std::vector<std::optional<PackedColor>>& regionColors)
    : scene_(scene), depth_(scene.maxDepth()) {
    const size_t nodes = scene.nodes.size();
    std::vector<std::vector<uint32_t>> templatesOf(nodes); // templates of each node's own molecules
    for (const Instance& inst : scene.instances)
        templatesOf[inst.node].push_back(inst.templateIndex);
    for (auto& t : templatesOf) {
        std::sort(t.begin(), t.end());
        t.erase(std::unique(t.begin(), t.end()), t.end());
    }
    // A region colour a node sets itself (not one it inherits) replaces the derived colour.
    const auto ownColor = [&](size_t n) -> std::optional<PackedColor> {
        const int p = scene.nodes[n].parent;
        if (n >= regionColors.size() || !regionColors[n]) return std::nullopt;
        if (p >= 0 && regionColors[size_t(p)] == regionColors[n]) return std::nullopt;
        return regionColors[n];
    };
    own_.resize(nodes);
    self_.resize(nodes);
    int roots = 0;
    // Parents come first (Scene::addNode): each node colours its children when it is reached.
    for (size_t n = 0; n < nodes; ++n) {
        const HierarchyNode& node = scene.nodes[n];
        if (node.parent < 0) {
            const auto c = ownColor(n);
            own_[n] = c ? fromPacked(*c) : rootColor(roots);
            ++roots;
        }
        const bool selfChild = !templatesOf[n].empty() && !node.children.empty();
        const int count = int(node.children.size()) + (selfChild ? 1 : 0);
        self_[n] = own_[n];
        int j = 0;
        if (selfChild) self_[n] = childColor(own_[n], j++, count);
        for (const int child : node.children) {
            const auto c = ownColor(size_t(child));
            own_[size_t(child)] = c ? fromPacked(*c) : childColor(own_[n], j, count);
            ++j;
        }
    }
    // Molecule types of each compartment: steps of the colour of its own molecules.
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> classOfPair;
    for (size_t n = 0; n < nodes; ++n)
        for (size_t j = 0; j < templatesOf[n].size(); ++j) {
            classOfPair[{uint32_t(n), templatesOf[n][j]}] = uint32_t(molecule_.size());
            molecule_.push_back(childColor(self_[n], int(j), int(templatesOf[n].size())));
        }
    moleculeClass_.resize(scene.instances.size());
    for (size_t i = 0; i < scene.instances.size(); ++i)
        moleculeClass_[i] = classOfPair.at({scene.instances[i].node, scene.instances[i].templateIndex});
}

uint32_t MultiscaleColors::classOf(int level, uint32_t instance) const {
    const uint32_t nodes = uint32_t(scene_.nodes.size());
    const int node = int(scene_.instances[instance].node);
    if (level > depth_) return 2 * nodes + moleculeClass_[instance];
    const int a = scene_.ancestorAtDepth(node, level);
    // At its own depth a compartment is one region; deeper, its own molecules keep theirs.
    return 2 * uint32_t(a) + (scene_.nodes[size_t(a)].depth == level ? 0u : 1u);
}

const color::Oklch& MultiscaleColors::colorOfClass(uint32_t c) const {
    const uint32_t nodes = uint32_t(scene_.nodes.size());
    if (c >= 2 * nodes) return molecule_[c - 2 * nodes];
    return c % 2 ? self_[c / 2] : own_[c / 2];
}

color::Oklch MultiscaleColors::regionColor(int level, uint32_t instance) const {
    return colorOfClass(classOf(level, instance));
}

void MultiscaleColors::instanceColors(const LevelSelection& sel, std::vector<PackedColor>& out) {
    const size_t n = scene_.instances.size();
    if (cachedK_ != sel.levelK || cachedK1_ != sel.levelK1) {
        // The few distinct (level k, level k+1) colour pairs, and which one each instance has.
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> index;
        pairs_.clear();
        pairOf_.resize(n);
        for (uint32_t i = 0; i < n; ++i) {
            const std::pair<uint32_t, uint32_t> key{classOf(sel.levelK, i), classOf(sel.levelK1, i)};
            const auto [it, fresh] = index.emplace(key, uint32_t(pairs_.size()));
            if (fresh) pairs_.push_back(key);
            pairOf_[i] = it->second;
        }
        cachedK_ = sel.levelK;
        cachedK1_ = sel.levelK1;
    }
    std::vector<PackedColor> packed(pairs_.size());
    for (size_t p = 0; p < pairs_.size(); ++p)
        packed[p] =
            color::packOklab(color::mix(color::toOklab(colorOfClass(pairs_[p].first)),
                                        color::toOklab(colorOfClass(pairs_[p].second)), double(sel.t)));
    out.resize(n);
    for (size_t i = 0; i < n; ++i)
        out[i] = packed[pairOf_[i]];
}

} // namespace semshade
