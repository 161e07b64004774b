// Level-of-detail sphere sets by k-means clustering of each template's atoms (LodSpheres.hpp).
#include "scene/LodSpheres.hpp"

#include "io/Progress.hpp"
#include "io/Srgb.hpp"
#include "scene/MortonOrder.hpp"
#include "task/TaskSystem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace semshade {
namespace {

float linearOf(uint32_t c, int channel) {
    const float v = float(c >> (8 * channel) & 255u) / 255.0f;
    return io::srgbToLinear(v);
}

uint32_t srgbByte(double linear) {
    return uint32_t(std::lround(io::linearToSrgb(linear) * 255.0));
}

// Centroids bucketed in a dense uniform grid over the atoms' box (compressed rows: cell
// starts, then centroid indices), for nearest-centroid queries that look only at the cells
// around an atom instead of at every centroid.
class CentroidGrid {
  public:
    CentroidGrid(const std::vector<glm::vec3>& c, const glm::vec3& lo, const glm::vec3& hi, float cell)
        : centres_(c), lo_(lo), cell_(cell) {
        // At most ~2M cells: a sparse template (a long chain) gets coarser cells instead.
        glm::vec3 extent = (hi - lo) / cell_;
        const double cells = double(extent.x + 1) * double(extent.y + 1) * double(extent.z + 1);
        if (cells > 2e6) {
            cell_ *= float(std::cbrt(cells / 2e6));
            extent = (hi - lo) / cell_;
        }
        dims_ = glm::ivec3(extent) + 1;
        start_.assign(size_t(dims_.x) * dims_.y * dims_.z + 1, 0);
        std::vector<uint32_t> cellOfCentre(c.size());
        for (uint32_t i = 0; i < c.size(); ++i) {
            cellOfCentre[i] = uint32_t(index(cellOf(c[i])));
            start_[cellOfCentre[i] + 1]++;
        }
        for (size_t k = 1; k < start_.size(); ++k)
            start_[k] += start_[k - 1];
        items_.resize(c.size());
        std::vector<uint32_t> at(start_.begin(), start_.end() - 1);
        for (uint32_t i = 0; i < c.size(); ++i)
            items_[at[cellOfCentre[i]]++] = i; // ascending per cell
    }

    /// Nearest centroid to p (ties: the smaller index). Searches growing rings of cells until
    /// no unsearched cell can hold anything nearer: centroids outside ring R are at least
    /// R cells away from p's own cell.
    uint32_t nearest(const glm::vec3& p) const {
        const glm::ivec3 home = cellOf(p);
        uint32_t best = 0;
        float bestD = std::numeric_limits<float>::max();
        const auto visit = [&](int x, int y, int z) {
            if (x < 0 || y < 0 || z < 0 || x >= dims_.x || y >= dims_.y || z >= dims_.z) return;
            const size_t k = index({x, y, z});
            for (uint32_t j = start_[k]; j < start_[k + 1]; ++j) {
                const uint32_t i = items_[j];
                const glm::vec3 d = centres_[i] - p;
                const float d2 = glm::dot(d, d);
                if (d2 < bestD || (d2 == bestD && i < best)) {
                    bestD = d2;
                    best = i;
                }
            }
        };
        const int maxRing = std::max({dims_.x, dims_.y, dims_.z});
        for (int ring = 0; ring <= maxRing; ++ring) {
            for (int dz = -ring; dz <= ring; ++dz)
                for (int dy = -ring; dy <= ring; ++dy) {
                    const bool face = std::abs(dz) == ring || std::abs(dy) == ring;
                    for (int dx = -ring; dx <= ring; dx += face || ring == 0 ? 1 : 2 * ring)
                        visit(home.x + dx, home.y + dy, home.z + dz);
                }
            const float reach = float(ring) * cell_;
            if (bestD <= reach * reach) break;
        }
        return best;
    }

  private:
    glm::ivec3 cellOf(const glm::vec3& p) const {
        return glm::clamp(glm::ivec3(glm::floor((p - lo_) / cell_)), glm::ivec3(0), dims_ - 1);
    }
    size_t index(const glm::ivec3& c) const { return (size_t(c.z) * dims_.y + c.y) * dims_.x + c.x; }
    const std::vector<glm::vec3>& centres_;
    glm::vec3 lo_;
    float cell_;
    glm::ivec3 dims_{1};
    std::vector<uint32_t> start_, items_;
};

// k-means of the atom centres into about k clusters: Morton-order runs as the start (equal
// counts, spatially compact, deterministic), then Lloyd iterations. Returns each atom's
// cluster, clusters numbered densely (empty ones dropped).
std::vector<uint32_t> kMeans(const std::vector<glm::vec4>& atoms, size_t k, int iterations) {
    const size_t n = atoms.size();
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const auto& a : atoms) {
        lo = glm::min(lo, glm::vec3(a));
        hi = glm::max(hi, glm::vec3(a));
    }
    const glm::vec3 span = glm::max(hi - lo, glm::vec3(1e-6f));
    const std::vector<uint32_t> order = mortonOrder(atoms);
    std::vector<uint32_t> cluster(n);
    for (size_t r = 0; r < n; ++r)
        cluster[order[r]] = uint32_t(r * k / n);

    std::vector<glm::vec3> centres(k);
    std::vector<glm::dvec3> sum(k);
    std::vector<uint32_t> count(k);
    const auto update = [&] {
        std::fill(sum.begin(), sum.end(), glm::dvec3(0.0));
        std::fill(count.begin(), count.end(), 0u);
        for (size_t i = 0; i < n; ++i) {
            sum[cluster[i]] += glm::dvec3(glm::vec3(atoms[i]));
            count[cluster[i]]++;
        }
        for (size_t c = 0; c < k; ++c)
            if (count[c]) centres[c] = glm::vec3(sum[c] / double(count[c]));
    };
    update();
    // Grid cells about one cluster across: the mean distance of atoms to their start centre,
    // doubled. A ring of 27 cells then usually holds the nearest centre.
    double spread = 0.0;
    for (size_t i = 0; i < n; ++i)
        spread += glm::length(glm::vec3(atoms[i]) - centres[cluster[i]]);
    const float cell = std::max(float(2.0 * spread / double(n)), 1e-3f * std::max({span.x, span.y, span.z}));
    for (int it = 0; it < iterations; ++it) {
        // Centres of empty clusters keep their place; nearest() never picks them again
        // unless they are nearest, which keeps the result independent of the iteration.
        std::vector<glm::vec3> live;
        std::vector<uint32_t> liveIndex;
        for (uint32_t c = 0; c < k; ++c)
            if (count[c]) {
                live.push_back(centres[c]);
                liveIndex.push_back(c);
            }
        const CentroidGrid grid(live, lo, hi, cell);
        size_t moved = 0;
        for (size_t i = 0; i < n; ++i) {
            const uint32_t c = liveIndex[grid.nearest(glm::vec3(atoms[i]))];
            moved += c != cluster[i] ? 1 : 0;
            cluster[i] = c;
        }
        update();
        // The tail of Lloyd's iteration moves a few atoms per round for little gain (the
        // summed squared distance is within ~1% of its limit once under 0.2% of atoms move).
        if (moved * 500 <= n) break;
    }
    std::vector<uint32_t> dense(k, 0);
    uint32_t next = 0;
    for (size_t c = 0; c < k; ++c)
        dense[c] = count[c] ? next++ : 0u;
    for (auto& c : cluster)
        c = dense[c];
    return cluster;
}

} // namespace

float clusterRadius(const glm::vec3& centre, const std::vector<glm::vec4>& atoms, const uint32_t* members,
                    size_t count) {
    double volume = 0.0, bound = 0.0;
    for (size_t m = 0; m < count; ++m) {
        const glm::vec4& a = atoms[members[m]];
        volume += double(a.w) * a.w * a.w;
        bound = std::max(bound, double(glm::length(glm::vec3(a) - centre)) + a.w);
    }
    return float(std::min(std::cbrt(volume), bound));
}

TemplateLod buildTemplateLod(const MoleculeTemplate& t, const LodBuildOptions& o) {
    TemplateLod lod;
    const size_t n = t.atoms.size();
    size_t previous = n;
    for (int level = 1; level <= o.levels; ++level) {
        const size_t k =
            std::max<size_t>(1, size_t(std::ceil(double(n) / std::pow(double(o.factor), level))));
        if (k >= previous) break;
        LodLevel L;
        L.clusterOf = kMeans(t.atoms, k, o.iterations);
        const size_t clusters = size_t(*std::max_element(L.clusterOf.begin(), L.clusterOf.end())) + 1;
        // Members grouped per cluster, in atom order.
        std::vector<uint32_t> first(clusters + 1, 0), members(n);
        for (uint32_t c : L.clusterOf)
            first[c + 1]++;
        std::partial_sum(first.begin(), first.end(), first.begin());
        std::vector<uint32_t> at(first.begin(), first.end() - 1);
        for (uint32_t i = 0; i < n; ++i)
            members[at[L.clusterOf[i]]++] = i;
        double radiusSum = 0.0;
        for (size_t c = 0; c < clusters; ++c) {
            const uint32_t* m = members.data() + first[c];
            const size_t count = first[c + 1] - first[c];
            glm::dvec3 centre(0.0), rgb(0.0);
            double alpha = 0.0;
            for (size_t j = 0; j < count; ++j) {
                centre += glm::dvec3(glm::vec3(t.atoms[m[j]]));
                const uint32_t col = m[j] < t.colors.size() ? t.colors[m[j]] : packColor(200, 200, 200);
                rgb += glm::dvec3(linearOf(col, 0), linearOf(col, 1), linearOf(col, 2));
                alpha += double(col >> 24);
            }
            const glm::vec3 cf(centre / double(count));
            uint32_t rep = m[0];
            float repD = std::numeric_limits<float>::max();
            for (size_t j = 0; j < count; ++j) {
                const float d = glm::length(glm::vec3(t.atoms[m[j]]) - cf);
                if (d < repD) repD = d, rep = m[j]; // members are in atom order: ties keep the first
            }
            const float r = clusterRadius(cf, t.atoms, m, count) * o.radiusScale;
            radiusSum += r;
            L.spheres.emplace_back(cf, r);
            rgb /= double(count);
            L.colors.push_back(srgbByte(rgb.x) | srgbByte(rgb.y) << 8 | srgbByte(rgb.z) << 16 |
                               uint32_t(std::lround(alpha / double(count))) << 24);
            L.atom.push_back(rep);
        }
        L.typicalRadius = float(radiusSum / double(clusters));
        previous = clusters;
        lod.levels.push_back(std::move(L));
    }
    return lod;
}

std::vector<TemplateLod> buildSceneLod(const Scene& scene, const LodBuildOptions& o, ProgressSink* progress) {
    // Templates are independent: one task each, largest first. Each result depends on its
    // template alone, so the levels do not depend on the thread count.
    const size_t n = scene.templates.size();
    std::vector<TemplateLod> out(n);
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return scene.templates[a].atoms.size() > scene.templates[b].atoms.size();
    });
    uint64_t atoms = 0;
    for (const auto& t : scene.templates)
        atoms += t.atoms.size();
    ProgressStep step = startStep(progress, "building LOD", atoms, "atoms");
    task::forEach(n, [&](size_t i) {
        out[order[i]] = buildTemplateLod(scene.templates[order[i]], o);
        step.advance(scene.templates[order[i]].atoms.size());
    });
    step.done(formatCount(n) + " templates, " + formatCount(atoms) + " atoms");
    return out;
}

} // namespace semshade
