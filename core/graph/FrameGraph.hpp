// The per-frame render graph, in the manner of Filament's FrameGraph: passes declare through a
// Builder which images they create and read (element type, planes, size relative to the
// frame); compile() culls every pass whose outputs no requested resource needs (recording
// why), works out each resource's lifetime, and gives it device memory from a pool the graph
// owns — transient images whose lifetimes do not overlap share one buffer (best fit: a small
// image may take a larger finished one's), and buffers no
// live resource needs are freed at the end of the frame, so a culled pass holds nothing.
// Persistent resources (refinement's running means, the G-buffer reused across its frames)
// keep their contents from frame to frame while some frame keeps declaring them.
#pragma once

#include "cl/Context.hpp"
#include "passes/GBuffer.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace semshade {

/// What one pixel of one plane holds.
enum class Element : uint8_t {
    Float, ///< 32-bit float
    Uint,  ///< 32-bit unsigned integer (ids, flags, packed RGBA8)
    Uint2, ///< two 32-bit unsigned integers (the packed depth + regions word)
};
size_t elementBytes(Element e);

/// A planar image in the frame's padded layout (passes/GBuffer.hpp): `planes` planes of
/// `element`, each FrameSize::of(ceil(w / downscale), ceil(h / downscale)).plane() elements.
struct ImageDesc {
    Element element = Element::Float;
    int planes = 1;
    int downscale = 1;
    size_t bytes(const FrameSize& frame) const;
    bool operator==(const ImageDesc&) const = default;
};

enum class Lifetime : uint8_t {
    Transient,  ///< valid from its producer to its last reader in this frame; memory may be shared
    Persistent, ///< contents kept across frames (same name, same size); never shared
};

class FrameGraph {
  public:
    using Id = int;

    /// How a pass states its inputs and outputs; handed to the pass's setup function.
    class Builder {
      public:
        /// A new resource this pass writes. Names are unique within a frame.
        Id create(std::string name, const ImageDesc& desc, Lifetime lifetime = Lifetime::Transient);
        /// A resource an earlier pass created (or forwarded); throws std::logic_error if none did.
        Id read(std::string_view name);
        /// `name` becomes another name for `of`, without a copy: a disabled blur's output is its input.
        void forward(std::string name, Id of);
        /// The pass runs even when nothing reads its outputs.
        void sideEffect();

      private:
        friend class FrameGraph;
        Builder(FrameGraph& graph, int pass) : graph_(graph), pass_(pass) {}
        FrameGraph& graph_;
        int pass_;
    };

    /// The buffers of the resources a pass declared, valid while it executes.
    class Resources {
      public:
        const cl::Buffer& operator[](Id id) const;
        /// A second owning handle of the same memory, for structs that hold cl::Buffer; its
        /// `bytes` is the resource's size (operator[] gives the buffer, which may be larger).
        cl::Buffer share(Id id) const;

      private:
        friend class FrameGraph;
        explicit Resources(const FrameGraph& graph) : graph_(graph) {}
        const FrameGraph& graph_;
    };

    struct Culled {
        std::string pass, reason;
    };
    /// Device memory of the frame's resources: what each resource would need alone, and what
    /// the graph holds after sharing transient buffers.
    struct Memory {
        size_t declaredBytes = 0;
        size_t heldBytes = 0;
        int buffers = 0;
    };
    struct Result {
        std::vector<std::string> ran;
        std::vector<Culled> culled;
        Memory memory;
    };

    explicit FrameGraph(cl::Context& ctx) : ctx_(ctx) {}

    /// Starts a frame: forgets last frame's passes (the pool and persistent contents stay).
    void reset(const FrameSize& frame);
    /// Declares a pass. `idleReason` is why it is culled when its effect is off (empty: "no
    /// requested output reads it"). Declaration order is execution order: producers first.
    void addPass(std::string name, const std::function<void(Builder&)>& setup,
                 std::function<void(const Resources&)> execute, std::string idleReason = "");
    /// Culls, allocates and runs every pass the `requested` resources (and side effects) need.
    /// Requested resources stay valid until the next reset().
    Result execute(const std::vector<std::string>& requested);

    /// After execute(): the buffer and layout of a requested (or persistent) resource, or
    /// null if the last frame did not produce it.
    const cl::Buffer* find(std::string_view name, ImageDesc* desc = nullptr) const;
    const FrameSize& frame() const { return frame_; }
    /// Device bytes the graph holds now (pool and persistent resources).
    size_t heldBytes() const;

  private:
    struct Resource {
        std::string name;
        ImageDesc desc;
        Lifetime lifetime = Lifetime::Transient;
        int producer = -1;
        Id forwardOf = -1; ///< ≥ 0: an alias of that resource
        int storage = -1;  ///< index into pool_ or persistent_ (see lifetime)
        bool produced = false;
    };
    struct Pass {
        std::string name, idleReason;
        std::vector<Id> reads, creates;
        bool sideEffect = false;
        std::function<void(const Resources&)> run;
    };
    struct Slot {
        std::string name; ///< persistent slots: the resource name they hold
        cl::Buffer buffer;
        bool inUse = false, touched = false;
    };

    Id resolve(Id id) const;
    Id lookup(std::string_view name) const;
    std::vector<bool> livePasses(const std::vector<Id>& requested) const;
    void allocate(const std::vector<bool>& live, const std::vector<Id>& requested);
    int acquire(size_t bytes);
    int acquirePersistent(const std::string& name, size_t bytes);

    cl::Context& ctx_;
    FrameSize frame_;
    std::vector<Pass> passes_;
    std::vector<Resource> resources_;
    std::vector<Slot> pool_, persistent_;
};

} // namespace semshade
