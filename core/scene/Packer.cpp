// The deterministic overlap-free instance packer (Packer.hpp).
#include "scene/Packer.hpp"

#include "io/Progress.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace semshade {

// ---- random numbers ----

double Rng::normal() {
    // Box–Muller with our own uniforms; log/cos are correctly rounded enough for determinism
    // on one platform, which is what the tests ask.
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

glm::dvec3 Rng::unitVector() {
    const double z = uniform(-1.0, 1.0), phi = uniform(0.0, 6.283185307179586);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

glm::dquat Rng::rotation() {
    const double u1 = uniform(), u2 = uniform(0.0, 6.283185307179586), u3 = uniform(0.0, 6.283185307179586);
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    return glm::normalize(glm::dquat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3)));
}

glm::dquat rotationBetween(const glm::dvec3& from, const glm::dvec3& to) {
    const glm::dvec3 axis = glm::cross(from, to);
    return glm::normalize(glm::dquat(1.0 + glm::dot(from, to), axis.x, axis.y, axis.z));
}

glm::dquat alignZ(const glm::dvec3& dir, double spin) {
    const glm::dvec3 z(0.0, 0.0, 1.0);
    const glm::dvec3 d = glm::normalize(dir);
    glm::dquat q;
    const double c = glm::dot(z, d);
    if (c > 1.0 - 1e-12)
        q = glm::dquat(1, 0, 0, 0);
    else if (c < -1.0 + 1e-12)
        q = glm::dquat(0, 1, 0, 0); // 180° about x
    else
        q = rotationBetween(z, d);
    return glm::normalize(q * glm::angleAxis(spin, z));
}

// ---- volumes ----

glm::dvec3 Volume::normal(const glm::dvec3& p) const {
    const double h = 0.5;
    glm::dvec3 g(distance(p + glm::dvec3(h, 0, 0)) - distance(p - glm::dvec3(h, 0, 0)),
                 distance(p + glm::dvec3(0, h, 0)) - distance(p - glm::dvec3(0, h, 0)),
                 distance(p + glm::dvec3(0, 0, h)) - distance(p - glm::dvec3(0, 0, h)));
    const double len = glm::length(g);
    return len > 0.0 ? g / len : glm::dvec3(0.0, 0.0, 1.0);
}

glm::dvec3 Volume::sample(Rng& rng) const {
    const Aabb b = bounds();
    for (int i = 0; i < 100000; ++i) {
        const glm::dvec3 p(rng.uniform(b.min.x, b.max.x), rng.uniform(b.min.y, b.max.y),
                           rng.uniform(b.min.z, b.max.z));
        if (distance(p) <= 0.0) return p;
    }
    throw std::runtime_error("packer: volume too small to sample (no point inside after 100000 tries)");
}

double Volume::volume() const {
    const Aabb b = bounds();
    Rng rng(12345);
    const int n = 200000;
    int inside = 0;
    for (int i = 0; i < n; ++i) {
        const glm::dvec3 p(rng.uniform(b.min.x, b.max.x), rng.uniform(b.min.y, b.max.y),
                           rng.uniform(b.min.z, b.max.z));
        inside += distance(p) <= 0.0;
    }
    const glm::dvec3 e = b.max - b.min;
    return e.x * e.y * e.z * double(inside) / n;
}

namespace {

class BoxVol final : public Volume {
  public:
    BoxVol(glm::dvec3 lo, glm::dvec3 hi) : lo_(lo), hi_(hi) {}
    double distance(const glm::dvec3& p) const override {
        const glm::dvec3 c = 0.5 * (lo_ + hi_), h = 0.5 * (hi_ - lo_);
        const glm::dvec3 q = glm::abs(p - c) - h;
        return glm::length(glm::max(q, glm::dvec3(0.0))) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
    }
    Aabb bounds() const override { return {lo_, hi_}; }
    double volume() const override {
        const glm::dvec3 e = hi_ - lo_;
        return e.x * e.y * e.z;
    }

  private:
    glm::dvec3 lo_, hi_;
};

class ShellVol final : public Volume {
  public:
    ShellVol(glm::dvec3 c, double rIn, double rOut) : c_(c), rIn_(rIn), rOut_(rOut) {}
    double distance(const glm::dvec3& p) const override {
        const double d = glm::length(p - c_);
        return std::max(rIn_ - d, d - rOut_);
    }
    Aabb bounds() const override { return {c_ - rOut_, c_ + rOut_}; }
    double volume() const override {
        return 4.0 / 3.0 * 3.141592653589793 * (std::pow(rOut_, 3) - std::pow(rIn_, 3));
    }
    glm::dvec3 sample(Rng& rng) const override {
        // Exact inverse-CDF in r³, so thin shells sample without rejection.
        const double r3 = rng.uniform(std::pow(rIn_, 3), std::pow(rOut_, 3));
        return c_ + rng.unitVector() * std::cbrt(r3);
    }

  private:
    glm::dvec3 c_;
    double rIn_, rOut_;
};

class RoundConeVol final : public Volume {
  public:
    RoundConeVol(glm::dvec3 a, double ra, glm::dvec3 b, double rb, double lo, double hi)
        : a_(a), b_(b), ra_(ra), rb_(rb), lo_(lo), hi_(hi) {}
    double distance(const glm::dvec3& p) const override {
        const double s = roundConeDistance(p, a_, ra_, b_, rb_);
        if (lo_ == -std::numeric_limits<double>::infinity()) return s - hi_;
        const double mid = 0.5 * (lo_ + hi_), half = 0.5 * (hi_ - lo_);
        return std::abs(s - mid) - half;
    }
    Aabb bounds() const override {
        const double m = std::max(hi_, 0.0);
        return {glm::min(a_ - (ra_ + m), b_ - (rb_ + m)), glm::max(a_ + (ra_ + m), b_ + (rb_ + m))};
    }

  private:
    glm::dvec3 a_, b_;
    double ra_, rb_, lo_, hi_;
};

class BinaryVol final : public Volume {
  public:
    BinaryVol(VolumePtr a, VolumePtr b, bool subtract)
        : a_(std::move(a)), b_(std::move(b)), subtract_(subtract) {}
    double distance(const glm::dvec3& p) const override {
        const double da = a_->distance(p), db = b_->distance(p);
        return subtract_ ? std::max(da, -db) : std::max(da, db);
    }
    Aabb bounds() const override {
        Aabb box = a_->bounds();
        if (!subtract_) {
            const Aabb o = b_->bounds();
            box.min = glm::max(box.min, o.min);
            box.max = glm::min(box.max, o.max);
        }
        return box;
    }

  private:
    VolumePtr a_, b_;
    bool subtract_;
};

} // namespace

double roundConeDistance(const glm::dvec3& p, const glm::dvec3& a, double r1, const glm::dvec3& b,
                         double r2) {
    // Inigo Quilez, "sdRoundCone" (exact), in double.
    const glm::dvec3 ba = b - a;
    const double l2 = glm::dot(ba, ba);
    const double rr = r1 - r2;
    const double a2 = l2 - rr * rr;
    const double il2 = 1.0 / l2;
    const glm::dvec3 pa = p - a;
    const double y = glm::dot(pa, ba);
    const double z = y - l2;
    const glm::dvec3 xv = pa * l2 - ba * y;
    const double x2 = glm::dot(xv, xv);
    const double y2 = y * y * l2;
    const double z2 = z * z * l2;
    const double k = (rr > 0 ? 1.0 : rr < 0 ? -1.0 : 0.0) * rr * rr * x2;
    const auto sgn = [](double v) { return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0; };
    if (sgn(z) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
    if (sgn(y) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
    return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

VolumePtr boxVolume(const glm::dvec3& min, const glm::dvec3& max) {
    return std::make_shared<BoxVol>(min, max);
}
VolumePtr sphereVolume(const glm::dvec3& c, double r) {
    return std::make_shared<ShellVol>(c, 0.0, r);
}
VolumePtr shellVolume(const glm::dvec3& c, double rIn, double rOut) {
    if (!(rOut >= rIn && rIn >= 0.0)) throw std::invalid_argument("shell volume: need 0 <= rInner <= rOuter");
    return std::make_shared<ShellVol>(c, rIn, rOut);
}
VolumePtr roundConeVolume(const glm::dvec3& a, double ra, const glm::dvec3& b, double rb) {
    return std::make_shared<RoundConeVol>(a, ra, b, rb, -std::numeric_limits<double>::infinity(), 0.0);
}
VolumePtr roundConeShellVolume(const glm::dvec3& a, double ra, const glm::dvec3& b, double rb, double lo,
                               double hi) {
    return std::make_shared<RoundConeVol>(a, ra, b, rb, lo, hi);
}
VolumePtr subtractVolume(VolumePtr a, VolumePtr b) {
    return std::make_shared<BinaryVol>(std::move(a), std::move(b), true);
}

// ---- collision proxies ----

std::vector<glm::vec4> makeCollisionProxy(const MoleculeTemplate& t, int maxSpheres) {
    const size_t n = t.atoms.size();
    if (n == 0) return {};
    if (n <= 8) return t.atoms;
    // Molecule volume from its atoms (they roughly tile it): one proxy sphere per ~2000 Å^3,
    // i.e. spheres of ~8 Å radius, or the bounding sphere alone for ball-like molecules.
    double atomVolume = 0.0;
    for (const auto& a : t.atoms)
        atomVolume += 4.0 / 3.0 * 3.141592653589793 * double(a.w) * a.w * a.w;
    const double r = t.boundsRadius;
    if (r > 0.0 && atomVolume > 0.5 * 4.0 / 3.0 * 3.141592653589793 * r * r * r)
        return {glm::vec4(t.boundsCentre, r * 1.0001f)};
    const int k = std::clamp(int(std::ceil(atomVolume / 1000.0)), 1, std::max(1, maxSpheres));
    // Farthest-point seeding from the atom nearest the centroid: deterministic and spread out.
    glm::dvec3 mean(0.0);
    for (const auto& a : t.atoms)
        mean += glm::dvec3(a);
    mean /= double(n);
    size_t first = 0;
    double best = std::numeric_limits<double>::max();
    for (size_t i = 0; i < n; ++i) {
        const double d = glm::length(glm::dvec3(t.atoms[i]) - mean);
        if (d < best) best = d, first = i;
    }
    std::vector<glm::dvec3> centres{glm::dvec3(t.atoms[first])};
    std::vector<double> dist(n, std::numeric_limits<double>::max());
    while (int(centres.size()) < k) {
        size_t far = 0;
        double farD = -1.0;
        for (size_t i = 0; i < n; ++i) {
            dist[i] = std::min(dist[i], glm::length(glm::dvec3(t.atoms[i]) - centres.back()));
            if (dist[i] > farD) farD = dist[i], far = i;
        }
        centres.push_back(glm::dvec3(t.atoms[far]));
    }
    std::vector<int> label(n, 0);
    for (int iter = 0; iter < 8; ++iter) {
        std::vector<glm::dvec3> sum(k, glm::dvec3(0.0));
        std::vector<int> count(k, 0);
        for (size_t i = 0; i < n; ++i) {
            const glm::dvec3 p(t.atoms[i]);
            int bi = 0;
            double bd = std::numeric_limits<double>::max();
            for (int c = 0; c < k; ++c) {
                const glm::dvec3 d = p - centres[c];
                const double dd = glm::dot(d, d);
                if (dd < bd) bd = dd, bi = c;
            }
            label[i] = bi;
            sum[bi] += p;
            count[bi]++;
        }
        for (int c = 0; c < k; ++c)
            if (count[c]) centres[c] = sum[c] / double(count[c]);
    }
    std::vector<double> radius(k, 0.0);
    for (size_t i = 0; i < n; ++i) {
        const auto& a = t.atoms[i];
        radius[label[i]] =
            std::max(radius[label[i]], glm::length(glm::dvec3(a) - centres[label[i]]) + double(a.w));
    }
    std::vector<glm::vec4> out;
    for (int c = 0; c < k; ++c)
        if (radius[c] > 0.0) out.emplace_back(glm::vec3(centres[c]), float(radius[c]) * 1.0001f);
    return out;
}

// ---- packer ----

Packer::Packer(Scene& scene, double cell) : scene_(scene), cell_(cell), invCell_(1.0 / cell) {
    if (!(cell > 0.0)) throw std::invalid_argument("packer: cell size must be positive");
}

void Packer::setProxy(uint32_t t, std::vector<glm::vec4> spheres) {
    if (proxies_.size() <= t) proxies_.resize(t + 1), haveProxy_.resize(t + 1, false);
    proxies_[t] = std::move(spheres);
    haveProxy_[t] = true;
}

const std::vector<glm::vec4>& Packer::proxy(uint32_t t) {
    if (t >= scene_.templates.size()) throw std::out_of_range("packer: template index out of range");
    if (proxies_.size() <= t) proxies_.resize(t + 1), haveProxy_.resize(t + 1, false);
    if (!haveProxy_[t]) {
        proxies_[t] = makeCollisionProxy(scene_.templates[t]);
        haveProxy_[t] = true;
    }
    return proxies_[t];
}

Packer::Key Packer::keyOf(const glm::dvec3& p) const {
    return {int32_t(std::floor(p.x * invCell_)), int32_t(std::floor(p.y * invCell_)),
            int32_t(std::floor(p.z * invCell_))};
}

void Packer::transformProxy(uint32_t t, const glm::dvec3& pos, const glm::dquat& rot,
                            std::vector<glm::dvec4>& out) {
    const auto& px = proxy(t);
    out.clear();
    const glm::dmat3 m = glm::mat3_cast(rot);
    for (const auto& s : px)
        out.emplace_back(pos + m * glm::dvec3(s), double(s.w));
}

bool Packer::overlaps(const std::vector<glm::dvec4>& world, double tolerance) const {
    for (const auto& s : world) {
        const glm::dvec3 c(s);
        const Key lo = keyOf(c - s.w), hi = keyOf(c + s.w);
        for (int32_t x = lo.x; x <= hi.x; ++x)
            for (int32_t y = lo.y; y <= hi.y; ++y)
                for (int32_t z = lo.z; z <= hi.z; ++z) {
                    const auto it = grid_.find({x, y, z});
                    if (it == grid_.end()) continue;
                    for (const uint32_t j : it->second) {
                        const glm::dvec4& o = spheres_[j];
                        const double reach = s.w + o.w - tolerance;
                        if (reach <= 0.0) continue;
                        const glm::dvec3 d = c - glm::dvec3(o);
                        if (glm::dot(d, d) < reach * reach) return true;
                    }
                }
    }
    return false;
}

void Packer::insert(const std::vector<glm::dvec4>& world) {
    for (const auto& s : world) {
        const uint32_t index = uint32_t(spheres_.size());
        spheres_.push_back(s);
        const glm::dvec3 c(s);
        const Key lo = keyOf(c - s.w), hi = keyOf(c + s.w);
        for (int32_t x = lo.x; x <= hi.x; ++x)
            for (int32_t y = lo.y; y <= hi.y; ++y)
                for (int32_t z = lo.z; z <= hi.z; ++z)
                    grid_[{x, y, z}].push_back(index);
    }
}

bool Packer::fits(uint32_t t, const glm::dvec3& pos, const glm::dquat& rot, double tolerance) {
    transformProxy(t, pos, rot, scratch_);
    return !overlaps(scratch_, tolerance);
}

bool Packer::sphereFits(const glm::dvec3& c, double r, double tolerance) const {
    return !overlaps({glm::dvec4(c, r)}, tolerance);
}

int Packer::tryPlace(uint32_t t, uint32_t node, const glm::dvec3& pos, const glm::dquat& rot,
                     PackedColor color, double tolerance) {
    transformProxy(t, pos, rot, scratch_);
    if (overlaps(scratch_, tolerance)) return -1;
    insert(scratch_);
    Instance inst;
    inst.templateIndex = t;
    inst.node = node;
    inst.position = pos;
    inst.rotation = rot;
    inst.color = color;
    scene_.instances.push_back(inst);
    return int(scene_.instances.size()) - 1;
}

std::vector<PackOutcome> Packer::pack(const std::vector<PackRequest>& requests, Rng& rng,
                                      ProgressStep* progress, bool stopAtFirstGiveUp) {
    std::vector<PackOutcome> out(requests.size());
    std::vector<Rng> streams;
    for (size_t i = 0; i < requests.size(); ++i)
        streams.push_back(rng.fork(i + 1));
    std::vector<double> size(requests.size(), 0.0);
    for (size_t i = 0; i < requests.size(); ++i) {
        const auto& r = requests[i];
        if (!r.volume) throw std::invalid_argument("packer: request without a volume");
        if (r.count < 0) throw std::invalid_argument("packer: negative count");
        if (r.giveUpAfter < 0) throw std::invalid_argument("packer: negative giveUpAfter");
        if (r.node >= scene_.nodes.size()) throw std::invalid_argument("packer: node index out of range");
        // Size for ordering: a solid ball (LDL) blocks more than a sparse Y (IgG) of the same
        // bounding radius, so take the larger of the biggest proxy sphere and half the bounds.
        const MoleculeTemplate& t = scene_.templates.at(r.templateIndex);
        for (const auto& ps : proxy(r.templateIndex))
            size[i] = std::max(size[i], double(ps.w));
        size[i] = std::max(size[i], 0.5 * double(t.boundsRadius));
        out[i] = {r.templateIndex, r.node, r.count, 0};
    }
    // cellPACK-like order: size classes a factor √2 apart, largest first; within a class the
    // copies of all requests interleave at random, so if space runs out the shortfall spreads
    // over the ingredients in proportion instead of falling on whichever came last.
    struct Copy {
        int sizeClass;
        uint64_t key;
        uint32_t request;
    };
    std::vector<Copy> copies;
    Rng order = rng.fork(0);
    for (size_t i = 0; i < requests.size(); ++i) {
        const int cls = size[i] > 0.0 ? int(std::floor(2.0 * std::log2(size[i]))) : 0;
        for (int c = 0; c < requests[i].count; ++c)
            copies.push_back({cls, order.next(), uint32_t(i)});
    }
    std::stable_sort(copies.begin(), copies.end(), [](const Copy& a, const Copy& b) {
        return a.sizeClass != b.sizeClass ? a.sizeClass > b.sizeClass : a.key < b.key;
    });
    std::vector<bool> empty(requests.size(), false);
    std::vector<int> failedInARow(requests.size(), 0);
    if (progress) progress->setTotal(copies.size());
    for (const Copy& copy : copies) {
        if (progress) progress->advance();
        const size_t i = copy.request;
        if (empty[i] || out[i].gaveUp) continue;
        const PackRequest& r = requests[i];
        Rng& g = streams[i];
        proxy(r.templateIndex);
        const MoleculeTemplate& tpl = scene_.templates[r.templateIndex];
        const int placedBefore = out[i].placed;
        for (int attempt = 0; attempt < r.attempts; ++attempt) {
            glm::dvec3 p;
            try {
                p = r.volume->sample(g);
            } catch (const std::runtime_error&) {
                empty[i] = true; // an empty volume: nothing of this request can be placed
                break;
            }
            glm::dquat q;
            switch (r.orientation) {
            case Orientation::Random:
                q = g.rotation();
                break;
            case Orientation::Normal:
                q = alignZ(r.volume->normal(p), g.uniform(0.0, 6.283185307179586));
                break;
            case Orientation::Radial:
                q = alignZ(p - r.centre, g.uniform(0.0, 6.283185307179586));
                break;
            case Orientation::Upright:
                q = alignZ({0, 0, 1}, g.uniform(0.0, 6.283185307179586));
                break;
            }
            if (r.within && !r.within->containsSphere(p + q * glm::dvec3(tpl.boundsCentre), tpl.boundsRadius))
                continue;
            transformProxy(r.templateIndex, p, q, scratch_);
            bool inside = true;
            if (r.containment == Containment::Whole)
                for (const auto& s : scratch_)
                    if (!r.volume->containsSphere(glm::dvec3(s), s.w)) {
                        inside = false;
                        break;
                    }
            if (!inside || overlaps(scratch_, r.tolerance)) continue;
            insert(scratch_);
            Instance inst;
            inst.templateIndex = r.templateIndex;
            inst.node = r.node;
            inst.position = p;
            inst.rotation = q;
            inst.color = r.color;
            scene_.instances.push_back(inst);
            out[i].placed++;
            break;
        }
        if (out[i].placed == placedBefore) {
            if (r.giveUpAfter > 0 && ++failedInARow[i] >= r.giveUpAfter) {
                out[i].gaveUp = true;
                if (stopAtFirstGiveUp) break;
            }
        } else {
            failedInARow[i] = 0;
        }
    }
    return out;
}

} // namespace semshade
