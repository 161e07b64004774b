// The progress lines of long steps (core/io/Progress): the arithmetic of percentage, ETA and
// counts against hand-computed values, throttling of the terminal line, which style prints
// what, and counts advanced from many threads. A fake clock drives time: no sleeping.
#include "io/Progress.hpp"

#include <gtest/gtest.h>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace semshade {
namespace {

// A sink whose clock the test sets and whose output it records, one string per write.
struct Recorder {
    double now = 100.0;
    std::vector<std::string> writes;

    ProgressSink sink(ProgressStyle style) {
        ProgressOptions o;
        o.style = style;
        o.columns = 200;
        o.redrawThread = false;
        o.write = [this](std::string_view s) { writes.emplace_back(s); };
        o.clock = [this] { return now; };
        return ProgressSink(o);
    }
    std::string all() const {
        std::string s;
        for (const auto& w : writes)
            s += w;
        return s;
    }
};

TEST(Progress, CountsGetThousandsSeparators) {
    EXPECT_EQ(formatCount(0), "0");
    EXPECT_EQ(formatCount(999), "999");
    EXPECT_EQ(formatCount(1000), "1,000");
    EXPECT_EQ(formatCount(27400), "27,400");
    EXPECT_EQ(formatCount(1234567), "1,234,567");
}

TEST(Progress, DurationsReadAsSecondsMinutesHours) {
    EXPECT_EQ(formatSeconds(0.0), "0.0 s");
    EXPECT_EQ(formatSeconds(0.44), "0.4 s");
    EXPECT_EQ(formatSeconds(3.24), "3.2 s");
    EXPECT_EQ(formatSeconds(12.3), "12 s");
    EXPECT_EQ(formatSeconds(125.0), "2 min 05 s");  // 125 = 2 × 60 + 5
    EXPECT_EQ(formatSeconds(3725.0), "1 h 02 min"); // 3725 s = 62.08 min
}

TEST(Progress, EtaExtrapolatesTheRateSoFar) {
    // 25 of 100 in 10 s: 0.4 s per unit, 75 left → 30 s.
    EXPECT_DOUBLE_EQ(etaSeconds(25, 100, 10.0), 30.0);
    EXPECT_DOUBLE_EQ(etaSeconds(100, 100, 10.0), 0.0);
    EXPECT_LT(etaSeconds(0, 100, 10.0), 0.0); // no rate yet
    EXPECT_LT(etaSeconds(5, 0, 10.0), 0.0);   // no total
}

TEST(Progress, RunningLineHasBarPercentageCountsAndEta) {
    // 45 of 100 after 9 s: 45 %, 9 of 20 bar cells, ETA 9 × 55 / 45 = 11 s.
    EXPECT_EQ(runningLine("packing builtin:hiv", 45, 100, "molecules", 9.0, 200),
              "semshade: packing builtin:hiv [#########...........]  45%  45/100 molecules  ETA 11 s");
    // Without a total: the elapsed time.
    EXPECT_EQ(runningLine("compiling kernels/gbuffer.cl", 0, 0, "", 4.2, 200),
              "semshade: compiling kernels/gbuffer.cl ... 4.2 s");
    // Never as wide as the terminal (a wrapped line breaks \r).
    EXPECT_EQ(runningLine("packing builtin:hiv", 45, 100, "molecules", 9.0, 30).size(), 29u);
    // A count past the total (a late setTotal) never shows more than 100 %.
    EXPECT_NE(runningLine("x", 150, 100, "", 1.0, 200).find("100%"), std::string::npos);
}

TEST(Progress, FinalLineNamesStepSummaryAndTime) {
    EXPECT_EQ(finalLine("packing recipe X", 1234, "molecules", "", 3.21),
              "semshade: packing recipe X: 1,234 molecules, 3.2 s");
    EXPECT_EQ(finalLine("refining", 12, "frames", "12 frames, error 0.0019", 4.0),
              "semshade: refining: 12 frames, error 0.0019, 4.0 s");
    EXPECT_EQ(finalLine("compiling kernels/gbuffer.cl", 0, "", "", 2.7),
              "semshade: compiling kernels/gbuffer.cl: 2.7 s");
}

TEST(Progress, PlainPrintsOneLinePerLongStepOnly) {
    Recorder r;
    ProgressSink sink = r.sink(ProgressStyle::Plain);
    {
        ProgressStep s = sink.step("short", 10, "things");
        s.advance(10);
        r.now += 0.5;
        sink.poll(); // plain never draws a running line
    }
    EXPECT_TRUE(r.writes.empty());
    ProgressStep s = sink.step("packing recipe X", 2000, "molecules");
    r.now += 1.5;
    s.advance(1234);
    sink.poll();
    r.now += 1.7;
    EXPECT_TRUE(r.writes.empty());
    s.done();
    ASSERT_EQ(r.writes.size(), 1u);
    EXPECT_EQ(r.writes[0], "semshade: packing recipe X: 1,234 molecules, 3.2 s\n");
    s.done(); // ending twice prints nothing more
    EXPECT_EQ(r.writes.size(), 1u);
}

TEST(Progress, QuietPrintsNothing) {
    Recorder r;
    ProgressSink sink = r.sink(ProgressStyle::Quiet);
    ProgressStep s = sink.step("packing", 100, "molecules");
    r.now += 50.0;
    s.advance(100);
    sink.poll();
    s.done("100 molecules");
    EXPECT_TRUE(r.writes.empty());
}

TEST(Progress, TerminalRedrawsInPlaceAtMostTenTimesASecond) {
    Recorder r;
    ProgressSink sink = r.sink(ProgressStyle::Terminal);
    ProgressStep s = sink.step("tracing reference", 200, "rows");
    r.now += 0.9;
    sink.poll(); // younger than a second: nothing yet
    EXPECT_TRUE(r.writes.empty());
    // Polled every 10 ms from 1.0 s to 3.0 s: at most one draw per 0.1 s, i.e. 21 draws.
    int polls = 0;
    for (int i = 0; i <= 200; ++i, ++polls) {
        r.now = 101.0 + 0.01 * i;
        s.set(uint64_t(i));
        sink.poll();
    }
    EXPECT_EQ(polls, 201);
    EXPECT_EQ(r.writes.size(), 21u); // at 1.0, 1.1, ..., 3.0 s
    for (const auto& w : r.writes) {
        EXPECT_EQ(w.rfind("\r\033[K", 0), 0u) << w; // each draw returns to the line's start
        EXPECT_EQ(w.find('\n'), std::string::npos) << w;
    }
    // The first draw at 1.0 s with 0 rows done has no ETA yet; a later one extrapolates.
    EXPECT_EQ(r.writes.front(),
              "\r\033[Ksemshade: tracing reference [....................]   0%  0/200 rows");
    const size_t before = r.writes.size();
    r.now = 103.2;
    s.set(150);
    sink.poll(); // 150 of 200 after 3.2 s: 75 %, ETA 3.2 × 50 / 150 = 1.07 s
    ASSERT_EQ(r.writes.size(), before + 1);
    EXPECT_EQ(r.writes.back(),
              "\r\033[Ksemshade: tracing reference [###############.....]  75%  150/200 rows  ETA 1.1 s");
    s.done();
    // Cleared, then the final line stays.
    EXPECT_EQ(r.writes[r.writes.size() - 2], "\r\033[K");
    EXPECT_EQ(r.writes.back(), "semshade: tracing reference: 150 rows, 3.2 s\n");
}

TEST(Progress, TerminalStaysSilentForShortStepsAndShowsTheInnermostLongOne) {
    Recorder r;
    ProgressSink sink = r.sink(ProgressStyle::Terminal);
    {
        ProgressStep quick = sink.step("quick");
        r.now += 0.3;
        sink.poll();
    }
    EXPECT_TRUE(r.writes.empty());
    ProgressStep outer = sink.step("building scene");
    r.now += 2.0;
    ProgressStep inner = sink.step("packing", 10, "molecules");
    sink.poll(); // the inner step is new: the outer one is drawn
    ASSERT_EQ(r.writes.size(), 1u);
    EXPECT_NE(r.writes[0].find("building scene ... 2.0 s"), std::string::npos) << r.writes[0];
    r.now += 1.5;
    inner.advance(5);
    sink.poll();
    ASSERT_EQ(r.writes.size(), 2u);
    EXPECT_NE(r.writes[1].find("packing [##########..........]  50%"), std::string::npos) << r.writes[1];
}

TEST(Progress, AStepEndedByAnExceptionLeavesNoLine) {
    Recorder r;
    ProgressSink sink = r.sink(ProgressStyle::Terminal);
    try {
        ProgressStep s = sink.step("packing", 10, "molecules");
        r.now += 2.0;
        sink.poll();
        throw std::runtime_error("bad recipe");
    } catch (const std::runtime_error&) {
    }
    ASSERT_EQ(r.writes.size(), 2u);
    EXPECT_EQ(r.writes.back(), "\r\033[K"); // the running line is wiped; the error prints next
}

TEST(Progress, CountsFromManyThreadsAddUp) {
    Recorder r;
    ProgressSink sink = r.sink(ProgressStyle::Plain);
    ProgressStep s = sink.step("building LOD", 8 * 10000, "atoms");
    std::vector<std::thread> pool;
    for (int t = 0; t < 8; ++t)
        pool.emplace_back([&] {
            for (int i = 0; i < 10000; ++i)
                s.advance();
        });
    for (auto& t : pool)
        t.join();
    r.now += 2.0;
    s.done();
    ASSERT_EQ(r.writes.size(), 1u);
    EXPECT_EQ(r.writes[0], "semshade: building LOD: 80,000 atoms, 2.0 s\n");
}

TEST(Progress, NullSinkStepsDoNothing) {
    ProgressStep s = startStep(nullptr, "anything", 10);
    EXPECT_FALSE(s.active());
    s.advance(3);
    s.done("x"); // no crash, no output anywhere
}

} // namespace
} // namespace semshade
