// The scene model (Scene.hpp): hierarchy paths, bounds, counts, memory and validation.
#include "scene/Scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace semshade {

void MoleculeTemplate::computeBounds() {
    if (atoms.empty()) {
        boundsCentre = glm::vec3(0.0f);
        boundsRadius = 0.0f;
        return;
    }
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const auto& a : atoms) {
        lo = glm::min(lo, glm::vec3(a) - a.w);
        hi = glm::max(hi, glm::vec3(a) + a.w);
    }
    boundsCentre = 0.5f * (lo + hi);
    float r = 0.0f;
    for (const auto& a : atoms)
        r = std::max(r, glm::length(glm::vec3(a) - boundsCentre) + a.w);
    boundsRadius = r;
}

int Scene::addNode(const std::string& nodeName, int parent, PackedColor color) {
    HierarchyNode n;
    n.name = nodeName;
    n.parent = parent;
    n.depth = parent < 0 ? 0 : nodes.at(parent).depth + 1;
    n.color = color;
    nodes.push_back(n);
    const int index = static_cast<int>(nodes.size()) - 1;
    if (parent >= 0) nodes[parent].children.push_back(index);
    return index;
}

std::string Scene::path(int node) const {
    std::string p = nodes.at(node).name;
    for (int n = nodes[node].parent; n >= 0; n = nodes[n].parent)
        p = nodes[n].name + "/" + p;
    return p;
}

int Scene::ancestorAtDepth(int node, int depth) const {
    while (node >= 0 && nodes[size_t(node)].depth > depth)
        node = nodes[size_t(node)].parent;
    return node;
}

int Scene::findNode(const std::string& p) const {
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
        if (path(i) == p) return i;
    return -1;
}

int Scene::maxDepth() const {
    int d = 0;
    for (const auto& n : nodes)
        d = std::max(d, n.depth);
    return d;
}

bool Scene::hasResidues() const {
    return std::any_of(templates.begin(), templates.end(),
                       [](const MoleculeTemplate& t) { return !t.residueOfAtom.empty(); });
}

void Scene::finalize() {
    for (auto& t : templates)
        t.computeBounds();
    Bounds b;
    b.min = glm::dvec3(std::numeric_limits<double>::max());
    b.max = glm::dvec3(-std::numeric_limits<double>::max());
    for (const auto& inst : instances) {
        const auto& t = templates.at(inst.templateIndex);
        if (t.atoms.empty()) continue;
        // Bounding sphere of the instance: exact enough for framing and far cheaper than atoms.
        const glm::dvec3 c = inst.position + inst.rotation * glm::dvec3(t.boundsCentre);
        b.min = glm::min(b.min, c - double(t.boundsRadius));
        b.max = glm::max(b.max, c + double(t.boundsRadius));
    }
    if (b.min.x > b.max.x) b.min = b.max = glm::dvec3(0.0);
    const glm::dvec3 centre = b.centre();
    for (const auto& inst : instances) {
        const auto& t = templates[inst.templateIndex];
        if (t.atoms.empty()) continue;
        const glm::dvec3 c = inst.position + inst.rotation * glm::dvec3(t.boundsCentre);
        b.sphereRadius = std::max(b.sphereRadius, glm::length(c - centre) + double(t.boundsRadius));
    }
    bounds_ = b;
}

uint64_t Scene::atomCount() const {
    uint64_t n = 0;
    for (const auto& inst : instances)
        n += templates[inst.templateIndex].atoms.size();
    return n;
}

size_t Scene::hostBytes() const {
    size_t bytes = instances.size() * sizeof(Instance) + nodes.size() * sizeof(HierarchyNode);
    for (const auto& t : templates)
        bytes += t.atoms.size() * (sizeof(glm::vec4) + sizeof(PackedColor)) + t.elements.size() * 8;
    return bytes;
}

void Scene::validate() const {
    for (size_t i = 0; i < instances.size(); ++i) {
        const auto& inst = instances[i];
        if (inst.templateIndex >= templates.size())
            throw std::invalid_argument("instance " + std::to_string(i) + ": template index " +
                                        std::to_string(inst.templateIndex) + " out of range");
        if (inst.node >= nodes.size())
            throw std::invalid_argument("instance " + std::to_string(i) + ": node index " +
                                        std::to_string(inst.node) + " out of range");
    }
    for (const auto& t : templates) {
        if (t.colors.size() != t.atoms.size())
            throw std::invalid_argument("template " + t.name + ": colour count differs from atom count");
        if (!t.residueOfAtom.empty() && t.residueOfAtom.size() != t.atoms.size())
            throw std::invalid_argument("template " + t.name + ": residue count differs from atom count");
        for (const auto& a : t.atoms)
            if (!(a.w > 0.0f) || !std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(a.z))
                throw std::invalid_argument("template " + t.name +
                                            ": atom with non-finite position or radius <= 0");
    }
}

} // namespace semshade
