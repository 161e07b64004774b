// All-or-nothing outputs (io/OutputSet.hpp) and their temporaries (io/TemporaryFiles.hpp):
// commit and rollback, the destination checks, collisions, stale-temporary recognition with
// real dead and live PIDs, and removal on SIGTERM in a child process.
#include "TestDevice.hpp"
#include "io/AtomicFile.hpp"
#include "io/OutputSet.hpp"
#include "io/TemporaryFiles.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <gtest/gtest.h>
#include <signal.h>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace semshade;

namespace {

class OutputSetTest : public ::testing::Test {
  protected:
    fs::path dir;
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() /
              ("semshade-outputs-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override {
        std::error_code ec;
        fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add, ec);
        fs::remove_all(dir, ec);
    }
    static std::string read(const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    static void write(const fs::path& p, const std::string& text) {
        std::ofstream(p, std::ios::binary) << text;
    }
    /// Every name in `dir`, sorted: what a test expects the directory to hold, temporaries included.
    std::vector<std::string> names() const {
        std::vector<std::string> n;
        for (const auto& e : fs::directory_iterator(dir))
            n.push_back(e.path().filename().string());
        std::sort(n.begin(), n.end());
        return n;
    }
    /// Sets a file's modification time `ago` before now.
    static void backdate(const fs::path& p, std::chrono::seconds ago) {
        fs::last_write_time(p, fs::file_time_type::clock::now() - ago);
    }
};

/// A child process that waits until it is released (or killed): a live PID that is not ours.
struct LiveChild {
    pid_t pid = -1;
    int release = -1;
    LiveChild() {
        int fds[2];
        if (::pipe(fds) != 0) throw std::runtime_error("pipe");
        pid = ::fork();
        if (pid == 0) {
            ::close(fds[1]);
            char c;
            (void)!::read(fds[0], &c, 1); // returns when the parent closes its end
            ::_exit(0);
        }
        ::close(fds[0]);
        release = fds[1];
    }
    /// Lets the child exit and reaps it: afterwards `pid` names no process (until reused).
    void finish() {
        if (release >= 0) ::close(release);
        release = -1;
        if (pid > 0) ::waitpid(pid, nullptr, 0);
    }
    ~LiveChild() { finish(); }
};

fs::path temporaryOfPid(const fs::path& target, pid_t pid, int counter = 0) {
    return target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(pid) + "-" +
                                   std::to_string(counter) + target.extension().string());
}

} // namespace

TEST_F(OutputSetTest, CommitRenamesEveryOutputAndNothingBefore) {
    write(dir / "a.txt", "old a");
    {
        io::OutputSet set;
        set.stageText(dir / "a.txt", "new a");
        set.stageText(dir / "b.json", "new b");
        EXPECT_EQ(read(dir / "a.txt"), "old a");
        EXPECT_FALSE(fs::exists(dir / "b.json"));
        EXPECT_EQ(names().size(), 3u); // a.txt and two temporaries
        EXPECT_EQ(set.targets().size(), 2u);
        set.commit();
        EXPECT_TRUE(set.empty());
    }
    EXPECT_EQ(read(dir / "a.txt"), "new a");
    EXPECT_EQ(read(dir / "b.json"), "new b");
    EXPECT_EQ(names(), (std::vector<std::string>{"a.txt", "b.json"}));
}

TEST_F(OutputSetTest, DestructionWithoutCommitRemovesTheTemporaries) {
    write(dir / "a.txt", "old a");
    {
        io::OutputSet set;
        set.stageText(dir / "a.txt", "new a");
        set.stageText(dir / "b.txt", "new b");
    }
    EXPECT_EQ(read(dir / "a.txt"), "old a");
    EXPECT_EQ(names(), (std::vector<std::string>{"a.txt"}));
}

TEST_F(OutputSetTest, AFailingWriterLeavesNoTemporaryAndNoOutput) {
    write(dir / "a.txt", "old a");
    try {
        io::OutputSet set;
        set.stageText(dir / "a.txt", "new a");
        set.stage(dir / "b.exr", [](const fs::path& temp) {
            write(temp, "half an image");
            throw std::runtime_error("disk full");
        });
        set.commit();
        FAIL() << "the writer's exception was swallowed";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "disk full");
    }
    EXPECT_EQ(read(dir / "a.txt"), "old a");
    EXPECT_EQ(names(), (std::vector<std::string>{"a.txt"}));
}

TEST_F(OutputSetTest, CommitChecksEveryDestinationBeforeTheFirstRename) {
    write(dir / "a.txt", "old a");
    io::OutputSet set;
    set.stageText(dir / "a.txt", "new a");
    set.stageText(dir / "b.txt", "new b");
    fs::create_directory(dir / "b.txt"); // appears after staging, before commit
    try {
        set.commit();
        FAIL() << "commit onto a directory succeeded";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("b.txt: is a directory"), std::string::npos) << e.what();
    }
    EXPECT_EQ(read(dir / "a.txt"), "old a");
    EXPECT_EQ(names(), (std::vector<std::string>{"a.txt", "b.txt"}));
    EXPECT_TRUE(set.empty());
}

TEST_F(OutputSetTest, CommitRefusesAVanishedDirectory) {
    fs::create_directory(dir / "sub");
    io::OutputSet set;
    set.stageText(dir / "a.txt", "new a");
    set.stageText(dir / "sub" / "b.txt", "new b");
    fs::remove_all(dir / "sub");
    EXPECT_THROW(set.commit(), std::runtime_error);
    EXPECT_EQ(names(), std::vector<std::string>{});
}

TEST_F(OutputSetTest, OneTargetStagedTwiceIsRefused) {
    io::OutputSet set;
    set.stageText(dir / "a.txt", "one");
    EXPECT_THROW(set.stageText(dir / "." / "a.txt", "two"), std::logic_error);
    set.commit();
    EXPECT_EQ(read(dir / "a.txt"), "one");
}

TEST_F(OutputSetTest, CollidingOutputsFindsOneFileByAnyName) {
    write(dir / "img.png", "x");
    fs::create_symlink(dir / "img.png", dir / "link.png");
    fs::create_hard_link(dir / "img.png", dir / "hard.png");
    const auto collide = [](const fs::path& a, const fs::path& b) {
        return io::collidingOutputs({{"--out", a}, {"--stats", b}});
    };
    EXPECT_EQ(collide(dir / "img.png", dir / "img.png"),
              (dir / "img.png").string() + ": --stats is the same file as --out");
    EXPECT_NE(collide(dir / "img.png", dir / "sub" / ".." / "img.png"), "");
    EXPECT_NE(collide(dir / "img.png", dir / "link.png"), "");
    EXPECT_NE(collide(dir / "img.png", dir / "hard.png"), "");
    EXPECT_NE(collide(dir / "new.png", dir / "." / "new.png"), ""); // neither exists yet
    EXPECT_EQ(collide(dir / "img.png", dir / "img.json"), "");
    // Inputs may repeat; an output may not be one of them.
    const std::vector<io::NamedOutput> inputs = {{"input image", dir / "img.png"},
                                                 {"input image", dir / "img.png"}};
    EXPECT_EQ(io::collidingOutputs({{"--map", dir / "map.png"}}, inputs), "");
    EXPECT_NE(
        io::collidingOutputs({{"--map", dir / "link.png"}}, inputs).find("is the same file as input image"),
        std::string::npos);
}

TEST(TemporaryFiles, NamesCarryThePidAndParseBackForTheirTargetOnly) {
    const fs::path target = "/some/dir/x.depth.exr";
    const fs::path temp = io::temporarySibling(target);
    EXPECT_EQ(temp.parent_path(), target.parent_path());
    EXPECT_EQ(temp.extension(), ".exr");
    EXPECT_EQ(io::temporaryWriterPid(target, temp.filename()), ::getpid());
    EXPECT_EQ(io::temporaryWriterPid(target, ".x.depth.tmp42-7.exr"), 42);
    EXPECT_EQ(io::temporaryWriterPid("x.exr", ".x.depth.tmp42-7.exr"), std::nullopt); // another target's
    EXPECT_EQ(io::temporaryWriterPid(target, ".x.depth.tmp42-7.png"), std::nullopt);
    EXPECT_EQ(io::temporaryWriterPid(target, ".x.depth.tmp42.exr"), std::nullopt);
    EXPECT_EQ(io::temporaryWriterPid(target, ".x.depth.tmp-7.exr"), std::nullopt);
    EXPECT_EQ(io::temporaryWriterPid(target, ".x.depth.tmp4a-7.exr"), std::nullopt);
    EXPECT_EQ(io::temporaryWriterPid(target, ".x.depth.tmp0-7.exr"), std::nullopt);
    EXPECT_EQ(io::temporaryWriterPid(target, ".x.depth.tmp99999999999-7.exr"), std::nullopt);
    EXPECT_EQ(io::temporaryWriterPid(target, "x.depth.exr"), std::nullopt);
    EXPECT_EQ(io::temporaryWriterPid("noext", ".noext.tmp12-0"), 12);
}

TEST_F(OutputSetTest, ATemporaryOfADeadProcessIsStaleAndTheNextWriteRemovesIt) {
    const fs::path target = dir / "out.png";
    LiveChild child;
    const fs::path temp = temporaryOfPid(target, child.pid);
    write(temp, "left by a killed run");
    child.finish(); // the writer dies; a reused PID would start after the write, also stale
    EXPECT_TRUE(io::isStaleTemporary(temp, child.pid));
    // Another target's temporary in the same directory stays.
    const fs::path other = temporaryOfPid(dir / "out.depth.exr", child.pid);
    write(other, "another target's");
    io::writeFileAtomically(target, "image");
    EXPECT_EQ(read(target), "image");
    EXPECT_FALSE(fs::exists(temp));
    EXPECT_TRUE(fs::exists(other));
}

TEST_F(OutputSetTest, ALiveWritersTemporaryIsLeftAlone) {
    const fs::path target = dir / "out.png";
    LiveChild child;
    const fs::path temp = temporaryOfPid(target, child.pid);
    write(temp, "being written by another process");
    EXPECT_FALSE(io::isStaleTemporary(temp, child.pid));
    EXPECT_EQ(io::removeStaleTemporaries(target), 0);
    io::writeFileAtomically(target, "image");
    EXPECT_TRUE(fs::exists(temp));
    // This process's own temporaries are never stale, however old.
    const fs::path own = temporaryOfPid(target, ::getpid(), 999);
    write(own, "ours");
    backdate(own, std::chrono::hours(48));
    EXPECT_FALSE(io::isStaleTemporary(own, ::getpid()));
}

TEST_F(OutputSetTest, ALivePidThatStartedAfterTheWriteIsAReusedPid) {
    const fs::path target = dir / "out.png";
    LiveChild child; // started now
    const fs::path temp = temporaryOfPid(target, child.pid);
    write(temp, "written an hour ago by the PID's previous owner");
    backdate(temp, std::chrono::hours(1));
    EXPECT_TRUE(io::isStaleTemporary(temp, child.pid));
}

TEST_F(OutputSetTest, ATemporaryOlderThanTheLimitIsStaleWhoeverWroteIt) {
    LiveChild child;
    const fs::path temp = temporaryOfPid(dir / "out.png", child.pid);
    write(temp, "abandoned"); // after the child started: its PID is no reused one
    EXPECT_FALSE(io::isStaleTemporary(temp, child.pid, std::chrono::hours(1)));
    EXPECT_TRUE(io::isStaleTemporary(temp, child.pid, std::chrono::seconds(-1)));
    // Only regular files: a directory of that name is nobody's temporary.
    const fs::path notAFile = temporaryOfPid(dir / "out.png", child.pid, 1);
    fs::create_directory(notAFile);
    EXPECT_FALSE(io::isStaleTemporary(notAFile, child.pid, std::chrono::seconds(-1)));
}

TEST_F(OutputSetTest, SigtermRemovesRegisteredTemporariesAndStillKills) {
    // Under nohup or a shell that ignores SIGTERM the handler stays out (by design): this test
    // asks for the default disposition first, so it tests the handler wherever it runs.
    struct sigaction current {};
    ::sigaction(SIGTERM, nullptr, &current);
    if (current.sa_handler == SIG_IGN) {
        struct sigaction dfl {};
        dfl.sa_handler = SIG_DFL;
        ::sigemptyset(&dfl.sa_mask);
        ::sigaction(SIGTERM, &dfl, nullptr);
    }
    const fs::path temp = dir / ".out.tmp1-0.png";
    write(temp, "half written");
    const int slot = io::removeOnSignal(temp); // the child inherits the table and the handler
    ASSERT_GE(slot, 0);
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    if (pid == 0) {
        // Only async-signal-safe calls in the child of a possibly threaded process.
        ::close(ready[0]);
        (void)!::write(ready[1], "r", 1);
        for (;;)
            ::pause();
    }
    ::close(ready[1]);
    char c;
    ASSERT_EQ(::read(ready[0], &c, 1), 1);
    ::close(ready[0]);
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    io::releaseOnSignal(slot);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
    EXPECT_FALSE(fs::exists(temp));
}

// A handler installed before ours is chained, not skipped: PoCL installs SIGINT, SIGTERM and
// SIGHUP handlers with its first OpenCL context, and the studio (or any command that touches the
// device before it writes) makes one before its first temporary. Each case runs in a fresh
// process (a threadsafe-style death test re-executes the binary), so ours is installed there
// after the other one whatever this process ran before. The child finds the temporary's path in
// the environment, which the re-executed binary inherits.
namespace {

const char* const kChainTempVariable = "SEMSHADE_TEST_SIGNAL_CHAIN_TEMP";
char g_marker[512];

extern "C" void markThenDie(int sig) {
    const int fd = ::open(g_marker, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0) {
        (void)!::write(fd, "m", 1);
        ::close(fd);
    }
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

/// The temporary both processes use: made (with content) by the parent, inherited by the child.
fs::path chainTemporary(const std::string& label) {
    if (const char* inherited = std::getenv(kChainTempVariable)) return inherited;
    const fs::path temp = fs::temp_directory_path() /
                          (".semshade-chain-" + label + ".tmp" + std::to_string(::getpid()) + "-0.png");
    std::ofstream(temp, std::ios::binary) << "half written";
    ::setenv(kChainTempVariable, temp.c_str(), 1);
    return temp;
}

bool sigtermHasAHandler() {
    struct sigaction current {};
    ::sigaction(SIGTERM, nullptr, &current);
    return (current.sa_flags & SA_SIGINFO) ||
           (current.sa_handler != SIG_DFL && current.sa_handler != SIG_IGN);
}

} // namespace

TEST(SignalChain, SigtermAfterPoclsOwnHandlerStillRemovesTheTemporaryAndKills) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const fs::path temp = chainTemporary("pocl");
    EXPECT_EXIT(
        {
            test::device();                        // PoCL installs its handlers here
            if (!sigtermHasAHandler()) ::_exit(3); // nothing to chain: the case is not tested
            if (io::removeOnSignal(temp) < 0) ::_exit(4);
            ::raise(SIGTERM);
            ::_exit(5);
        },
        ::testing::KilledBySignal(SIGTERM), "");
    ::unsetenv(kChainTempVariable);
    EXPECT_FALSE(fs::exists(temp)) << temp;
    fs::remove(temp);
}

TEST(SignalChain, AHandlerInstalledBeforeOursStillRuns) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const fs::path temp = chainTemporary("marker");
    const std::string marker = temp.string() + ".marker";
    ASSERT_LT(marker.size(), sizeof g_marker);
    fs::remove(marker);
    EXPECT_EXIT(
        {
            std::strcpy(g_marker, marker.c_str());
            ::signal(SIGTERM, markThenDie);
            if (io::removeOnSignal(temp) < 0) ::_exit(4);
            ::raise(SIGTERM);
            ::_exit(5);
        },
        ::testing::KilledBySignal(SIGTERM), "");
    ::unsetenv(kChainTempVariable);
    EXPECT_FALSE(fs::exists(temp)) << temp;
    EXPECT_TRUE(fs::exists(marker)) << "the handler installed before ours did not run";
    fs::remove(temp);
    fs::remove(marker);
}
