// FrameGraph: culling with reasons, lifetimes and buffer sharing, persistence across frames,
// forwards, and through the Renderer: culled passes hold no device memory.
#include "TestDevice.hpp"
#include "graph/FrameGraph.hpp"
#include "render/Renderer.hpp"
#include "scene/SceneSource.hpp"

#include <cstring>
#include <gtest/gtest.h>
#include <memory>

namespace semshade {
namespace {

constexpr ImageDesc kOnePlane{Element::Float, 1, 1};

// A pass that creates `out` from `ins` and writes `value` into every element of it.
void addFill(FrameGraph& g, std::vector<std::string>& ran, const std::string& name,
             std::vector<std::string> ins, std::string out, float value, std::string why = "",
             ImageDesc desc = kOnePlane, Lifetime lifetime = Lifetime::Transient) {
    auto id = std::make_shared<FrameGraph::Id>(-1);
    g.addPass(
        name,
        [&, id](FrameGraph::Builder& b) {
            for (const auto& i : ins)
                b.read(i);
            *id = b.create(out, desc, lifetime);
        },
        [&ran, name, id, value](const FrameGraph::Resources& r) {
            uint32_t bits;
            std::memcpy(&bits, &value, 4);
            test::device().fill(r[*id], bits, r[*id].bytes);
            ran.push_back(name);
        },
        std::move(why));
}

float firstValue(const cl::Buffer& b) {
    return test::device().read<float>(b, 1)[0];
}

TEST(FrameGraph, CullsPassesNothingRequestedReadsWithTheirReasons) {
    FrameGraph g(test::device());
    std::vector<std::string> ran;
    g.reset(FrameSize::of(16, 16));
    addFill(g, ran, "a", {}, "A", 1);
    addFill(g, ran, "b", {"A"}, "B", 2, "effect off");
    addFill(g, ran, "c", {"A"}, "C", 3);
    addFill(g, ran, "d", {"A", "C"}, "D", 4);
    const auto r = g.execute({"D"});
    EXPECT_EQ(ran, (std::vector<std::string>{"a", "c", "d"}));
    EXPECT_EQ(r.ran, ran);
    ASSERT_EQ(r.culled.size(), 1u);
    EXPECT_EQ(r.culled[0].pass, "b");
    EXPECT_EQ(r.culled[0].reason, "effect off");
    EXPECT_THROW(g.execute({"nothing"}), std::logic_error);
    EXPECT_THROW(addFill(g, ran, "e", {"missing"}, "E", 5), std::logic_error);
}

TEST(FrameGraph, SideEffectPassesRunWithoutReaders) {
    FrameGraph g(test::device());
    std::vector<std::string> ran;
    g.reset(FrameSize::of(16, 16));
    addFill(g, ran, "a", {}, "A", 1);
    g.addPass(
        "log", [](FrameGraph::Builder& b) { b.read("A"), b.sideEffect(); },
        [&](const FrameGraph::Resources&) { ran.push_back("log"); });
    addFill(g, ran, "unused", {"A"}, "U", 2);
    const auto r = g.execute({});
    EXPECT_EQ(ran, (std::vector<std::string>{"a", "log"}));
    ASSERT_EQ(r.culled.size(), 1u);
    EXPECT_EQ(r.culled[0].reason, "no requested output reads it");
}

TEST(FrameGraph, TransientsWhoseLifetimesDoNotOverlapShareOneBuffer) {
    FrameGraph g(test::device());
    std::vector<std::string> ran;
    const FrameSize size = FrameSize::of(32, 16);
    const size_t bytes = size.plane() * 4;
    g.reset(size);
    // A lives a..b, B lives b..c, C lives c..end (requested): A and C may share.
    addFill(g, ran, "a", {}, "A", 1);
    addFill(g, ran, "b", {"A"}, "B", 2);
    addFill(g, ran, "c", {"B"}, "C", 3);
    const auto r = g.execute({"C"});
    EXPECT_EQ(r.memory.declaredBytes, 3 * bytes);
    EXPECT_EQ(r.memory.heldBytes, 2 * bytes);
    EXPECT_EQ(r.memory.buffers, 2);
    ASSERT_NE(g.find("C"), nullptr);
    EXPECT_EQ(firstValue(*g.find("C")), 3.0f);
    // Only requested (or persistent) resources can be read after the frame.
    EXPECT_EQ(g.find("A"), nullptr);
    EXPECT_EQ(g.find("B"), nullptr);

    // Overlapping lifetimes (d reads both) get separate buffers of their own sizes.
    g.reset(size);
    ran.clear();
    addFill(g, ran, "a", {}, "A", 1);
    addFill(g, ran, "b", {}, "B", 2, "", {Element::Float, 2, 1});
    addFill(g, ran, "d", {"A", "B"}, "D", 4);
    const auto r2 = g.execute({"D"});
    EXPECT_EQ(r2.memory.heldBytes, 4 * bytes); // A, B (two planes) and D are all live in d
    EXPECT_EQ(g.heldBytes(), 4 * bytes);

    // Best fit: a one-plane image takes the finished two-plane buffer rather than a new one,
    // and a pass sees the resource's own size through share(). (A new graph: g's pool still
    // has last frame's one-plane buffers, which E would fit best.)
    FrameGraph g3(test::device());
    g3.reset(size);
    ran.clear();
    addFill(g3, ran, "b", {}, "B", 2, "", {Element::Float, 2, 1});
    addFill(g3, ran, "c", {"B"}, "C", 3);
    size_t seen = 0;
    g3.addPass(
        "e",
        [](FrameGraph::Builder& b) {
            b.read("C");
            b.create("E", kOnePlane);
        },
        [&](const FrameGraph::Resources& r) { seen = r.share(FrameGraph::Id(2)).bytes; });
    const auto r3 = g3.execute({"E"});
    EXPECT_EQ(r3.memory.declaredBytes, 4 * bytes);
    EXPECT_EQ(r3.memory.heldBytes, 3 * bytes); // E lives in B's buffer
    EXPECT_EQ(seen, bytes);
}

TEST(FrameGraph, PersistentResourcesKeepContentsAcrossFramesUntilNoFrameDeclaresThem) {
    FrameGraph g(test::device());
    std::vector<std::string> ran;
    const FrameSize size = FrameSize::of(16, 16);
    g.reset(size);
    addFill(g, ran, "history", {}, "H", 7, "", kOnePlane, Lifetime::Persistent);
    g.execute({"H"});
    const cl_mem first = g.find("H")->get();
    // The next frame declares H again but does not write it: the contents are still there.
    g.reset(size);
    g.addPass(
        "keep", [](FrameGraph::Builder& b) { b.create("H", kOnePlane, Lifetime::Persistent); },
        [](const FrameGraph::Resources&) {});
    g.execute({"H"});
    ASSERT_NE(g.find("H"), nullptr);
    EXPECT_EQ(g.find("H")->get(), first);
    EXPECT_EQ(firstValue(*g.find("H")), 7.0f);
    // A frame that no longer declares it frees it.
    g.reset(size);
    addFill(g, ran, "other", {}, "O", 1);
    g.execute({"O"});
    EXPECT_EQ(g.heldBytes(), size.plane() * 4);
}

TEST(FrameGraph, ForwardedNamesResolveToTheirSource) {
    FrameGraph g(test::device());
    std::vector<std::string> ran;
    g.reset(FrameSize::of(16, 16));
    addFill(g, ran, "a", {}, "A", 5);
    g.addPass(
        "blur", [](FrameGraph::Builder& b) { b.forward("A-blurred", b.read("A")); },
        [&](const FrameGraph::Resources&) { ran.push_back("blur"); }, "blur radius is 0");
    addFill(g, ran, "use", {"A-blurred"}, "U", 6);
    const auto r = g.execute({"U", "A-blurred"});
    EXPECT_EQ(ran, (std::vector<std::string>{"a", "use"}));
    ASSERT_EQ(r.culled.size(), 1u);
    EXPECT_EQ(r.culled[0].reason, "blur radius is 0");
    ASSERT_NE(g.find("A-blurred"), nullptr);
    EXPECT_EQ(g.find("A-blurred")->get(), g.find("A")->get());
    EXPECT_EQ(firstValue(*g.find("A-blurred")), 5.0f);
}

// Through the renderer: the G-buffer (10 planes of 4 bytes), the composite (3 planes) and the
// display (1) are all a flat frame needs (no effect reads the regions, so they are culled
// too); the effects' buffers are freed as soon as a frame culls them.
TEST(FrameGraph, CulledPassesHoldNoDeviceMemory) {
    const Scene scene = makeSpheresScene(800, 5);
    Renderer r(test::device(), scene);
    const FrameSize size = FrameSize::of(64, 48);
    const Camera cam = makeCamera(scene, CameraSpec{}, 64, 48);
    const size_t plane4 = size.plane() * 4;
    const size_t flatBytes = (10 + 3 + 1) * plane4;

    Settings flat;
    flat.mode = ShadingMode::Flat;
    r.setSettings(flat);
    FrameStats st = r.render(cam, size);
    EXPECT_EQ(r.deviceBytes(), flatBytes);
    EXPECT_EQ(st.memory.heldBytes, flatBytes);

    r.setSettings(Settings{});
    st = r.render(cam, size, {"occlusion", "bounce-blurred"});
    EXPECT_GT(r.deviceBytes(), flatBytes + (5 + 4 + 3) * plane4); // regions, occlusion, bounce
    EXPECT_LT(st.memory.heldBytes, st.memory.declaredBytes);      // transient buffers were shared
    EXPECT_NO_THROW(r.readAov("occlusion"));

    r.setSettings(flat);
    r.render(cam, size);
    EXPECT_EQ(r.deviceBytes(), flatBytes);
    EXPECT_THROW(r.readAov("occlusion"), std::logic_error);

    // Refinement keeps its running means only while it refines.
    r.setSettings(Settings{});
    r.refine(cam, size);
    const size_t refining = r.deviceBytes();
    EXPECT_GT(refining, flatBytes + (5 + 4 + 3 + 1 + 1 + 1) * plane4); // regions, means, both M2 planes
    r.setSettings(flat);
    r.render(cam, size);
    EXPECT_EQ(r.deviceBytes(), flatBytes);
}

} // namespace
} // namespace semshade
