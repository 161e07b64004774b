// FrameGraph (FrameGraph.hpp): culling by a reverse walk, lifetimes, pooled buffers shared by
// transient resources whose lifetimes do not overlap, and the frame's execution.
#include "graph/FrameGraph.hpp"

#include <algorithm>
#include <climits>
#include <stdexcept>

namespace semshade {

size_t elementBytes(Element e) {
    switch (e) {
    case Element::Float:
    case Element::Uint:
        return 4;
    case Element::Uint2:
        return 8;
    }
    return 4;
}

size_t ImageDesc::bytes(const FrameSize& frame) const {
    const int d = std::max(downscale, 1);
    const FrameSize s = d == 1 ? frame : FrameSize::of((frame.width + d - 1) / d, (frame.height + d - 1) / d);
    return s.plane() * size_t(std::max(planes, 1)) * elementBytes(element);
}

// --- declaration ---------------------------------------------------------------------------

FrameGraph::Id FrameGraph::Builder::create(std::string name, const ImageDesc& desc, Lifetime lifetime) {
    if (graph_.lookup(name) >= 0) throw std::logic_error("frame graph: '" + name + "' is created twice");
    Resource r;
    r.name = std::move(name);
    r.desc = desc;
    r.lifetime = lifetime;
    r.producer = pass_;
    graph_.resources_.push_back(std::move(r));
    const Id id = Id(graph_.resources_.size() - 1);
    graph_.passes_[size_t(pass_)].creates.push_back(id);
    return id;
}

FrameGraph::Id FrameGraph::Builder::read(std::string_view name) {
    const Id id = graph_.lookup(name);
    if (id < 0) throw std::logic_error("frame graph: nothing produces '" + std::string(name) + "'");
    graph_.passes_[size_t(pass_)].reads.push_back(id);
    return id;
}

void FrameGraph::Builder::forward(std::string name, Id of) {
    if (graph_.lookup(name) >= 0) throw std::logic_error("frame graph: '" + name + "' is created twice");
    Resource r;
    r.name = std::move(name);
    r.forwardOf = graph_.resolve(of);
    r.desc = graph_.resources_[size_t(r.forwardOf)].desc;
    graph_.resources_.push_back(std::move(r));
}

void FrameGraph::Builder::sideEffect() {
    graph_.passes_[size_t(pass_)].sideEffect = true;
}

void FrameGraph::reset(const FrameSize& frame) {
    frame_ = frame;
    passes_.clear();
    resources_.clear();
}

void FrameGraph::addPass(std::string name, const std::function<void(Builder&)>& setup,
                         std::function<void(const Resources&)> execute, std::string idleReason) {
    Pass p;
    p.name = std::move(name);
    p.idleReason = std::move(idleReason);
    p.run = std::move(execute);
    passes_.push_back(std::move(p));
    Builder b(*this, int(passes_.size() - 1));
    setup(b);
}

FrameGraph::Id FrameGraph::resolve(Id id) const {
    while (id >= 0 && resources_[size_t(id)].forwardOf >= 0)
        id = resources_[size_t(id)].forwardOf;
    return id;
}

FrameGraph::Id FrameGraph::lookup(std::string_view name) const {
    for (size_t i = 0; i < resources_.size(); ++i)
        if (resources_[i].name == name) return Id(i);
    return -1;
}

// --- compile and run ------------------------------------------------------------------------

std::vector<bool> FrameGraph::livePasses(const std::vector<Id>& requested) const {
    std::vector<bool> wanted(resources_.size(), false), live(passes_.size(), false);
    for (const Id r : requested)
        wanted[size_t(r)] = true;
    // Passes are in topological order: one reverse sweep settles every pass.
    for (size_t i = passes_.size(); i-- > 0;) {
        const Pass& p = passes_[i];
        const bool useful = p.sideEffect || std::any_of(p.creates.begin(), p.creates.end(),
                                                        [&](Id c) { return wanted[size_t(c)]; });
        if (!useful) continue;
        live[i] = true;
        for (const Id r : p.reads)
            wanted[size_t(resolve(r))] = true;
    }
    return live;
}

int FrameGraph::acquire(size_t bytes) {
    // Best fit among the free buffers: a resource may live in a larger buffer (passes see its
    // own size through Resources::share), so a 1-plane temp can take a finished 3-plane image.
    int best = -1;
    for (size_t i = 0; i < pool_.size(); ++i)
        if (!pool_[i].inUse && pool_[i].buffer.bytes >= bytes &&
            (best < 0 || pool_[i].buffer.bytes < pool_[size_t(best)].buffer.bytes))
            best = int(i);
    if (best >= 0) {
        pool_[size_t(best)].inUse = pool_[size_t(best)].touched = true;
        return best;
    }
    Slot s;
    s.buffer = ctx_.createBuffer(bytes);
    s.inUse = s.touched = true;
    pool_.push_back(std::move(s));
    return int(pool_.size() - 1);
}

int FrameGraph::acquirePersistent(const std::string& name, size_t bytes) {
    for (size_t i = 0; i < persistent_.size(); ++i)
        if (persistent_[i].name == name) {
            if (persistent_[i].buffer.bytes != bytes) persistent_[i].buffer = ctx_.createBuffer(bytes);
            persistent_[i].touched = true;
            return int(i);
        }
    Slot s;
    s.name = name;
    s.buffer = ctx_.createBuffer(bytes);
    s.touched = true;
    persistent_.push_back(std::move(s));
    return int(persistent_.size() - 1);
}

void FrameGraph::allocate(const std::vector<bool>& live, const std::vector<Id>& requested) {
    for (Slot& s : pool_)
        s.inUse = s.touched = false;
    for (Slot& s : persistent_)
        s.touched = false;
    // Last pass that uses each resource; INT_MAX keeps it to the end of the frame (and after).
    std::vector<int> last(resources_.size(), -1);
    for (size_t i = 0; i < passes_.size(); ++i) {
        if (!live[i]) continue;
        for (const Id c : passes_[i].creates)
            last[size_t(c)] = std::max(last[size_t(c)], int(i));
        for (const Id r : passes_[i].reads)
            last[size_t(resolve(r))] = std::max(last[size_t(resolve(r))], int(i));
    }
    for (const Id r : requested)
        last[size_t(r)] = INT_MAX;
    for (size_t i = 0; i < passes_.size(); ++i) {
        if (!live[i]) continue;
        for (const Id c : passes_[i].creates) {
            Resource& r = resources_[size_t(c)];
            const size_t bytes = r.desc.bytes(frame_);
            r.storage =
                r.lifetime == Lifetime::Persistent ? acquirePersistent(r.name, bytes) : acquire(bytes);
        }
        // Buffers whose resource this pass used last go back to the pool for later passes.
        for (size_t c = 0; c < resources_.size(); ++c)
            if (last[c] == int(i) && resources_[c].lifetime == Lifetime::Transient &&
                resources_[c].storage >= 0)
                pool_[size_t(resources_[c].storage)].inUse = false;
    }
    // Free what this frame did not use: culled passes, and old sizes, hold no device memory.
    const auto compact = [&](std::vector<Slot>& slots, Lifetime kind) {
        std::vector<int> remap(slots.size(), -1);
        std::vector<Slot> kept;
        for (size_t i = 0; i < slots.size(); ++i)
            if (slots[i].touched) {
                remap[i] = int(kept.size());
                kept.push_back(std::move(slots[i]));
            }
        slots = std::move(kept);
        for (Resource& r : resources_)
            if (r.forwardOf < 0 && r.lifetime == kind && r.storage >= 0) r.storage = remap[size_t(r.storage)];
    };
    compact(pool_, Lifetime::Transient);
    compact(persistent_, Lifetime::Persistent);
}

FrameGraph::Result FrameGraph::execute(const std::vector<std::string>& requested) {
    std::vector<Id> wanted;
    for (const auto& name : requested) {
        const Id id = lookup(name);
        if (id < 0) throw std::logic_error("frame graph: nothing produces '" + name + "'");
        wanted.push_back(resolve(id));
    }
    const std::vector<bool> live = livePasses(wanted);
    allocate(live, wanted);

    Result result;
    for (size_t c = 0; c < resources_.size(); ++c)
        if (resources_[c].forwardOf < 0 && resources_[c].storage >= 0)
            result.memory.declaredBytes += resources_[c].desc.bytes(frame_);
    result.memory.heldBytes = heldBytes();
    result.memory.buffers = int(pool_.size() + persistent_.size());

    const Resources view(*this);
    for (size_t i = 0; i < passes_.size(); ++i) {
        const Pass& p = passes_[i];
        if (!live[i]) {
            result.culled.push_back(
                {p.name, p.idleReason.empty() ? "no requested output reads it" : p.idleReason});
            continue;
        }
        p.run(view);
        result.ran.push_back(p.name);
    }
    // Only what stays to the end keeps its contents: a transient buffer may since hold another.
    std::vector<bool> kept(resources_.size(), false);
    for (const Id r : wanted)
        kept[size_t(r)] = true;
    for (size_t c = 0; c < resources_.size(); ++c)
        resources_[c].produced = resources_[c].storage >= 0 && resources_[c].forwardOf < 0 &&
                                 (kept[c] || resources_[c].lifetime == Lifetime::Persistent);
    return result;
}

const cl::Buffer* FrameGraph::find(std::string_view name, ImageDesc* desc) const {
    const Id id = resolve(lookup(name));
    if (id < 0 || !resources_[size_t(id)].produced) return nullptr;
    const Resource& r = resources_[size_t(id)];
    if (desc) *desc = r.desc;
    return r.lifetime == Lifetime::Persistent ? &persistent_[size_t(r.storage)].buffer
                                              : &pool_[size_t(r.storage)].buffer;
}

size_t FrameGraph::heldBytes() const {
    size_t n = 0;
    for (const Slot& s : pool_)
        n += s.buffer.bytes;
    for (const Slot& s : persistent_)
        n += s.buffer.bytes;
    return n;
}

const cl::Buffer& FrameGraph::Resources::operator[](Id id) const {
    const Id r = graph_.resolve(id);
    const Resource& res = graph_.resources_.at(size_t(r));
    if (res.storage < 0)
        throw std::logic_error("frame graph: '" + res.name + "' has no storage (not declared by this pass?)");
    return res.lifetime == Lifetime::Persistent ? graph_.persistent_[size_t(res.storage)].buffer
                                                : graph_.pool_[size_t(res.storage)].buffer;
}

cl::Buffer FrameGraph::Resources::share(Id id) const {
    // The view reports the resource's own size: passes that check or allocate by size
    // (ensureBuffer) keep a graph buffer that is larger than the resource.
    cl::Buffer view = (*this)[id].share();
    view.bytes = graph_.resources_.at(size_t(graph_.resolve(id))).desc.bytes(graph_.frame_);
    return view;
}

} // namespace semshade
