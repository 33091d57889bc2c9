// output_dir_test.cpp — writing the outputs (outputs.hpp write_outputs, outputs/output_dir.hpp
// write_files): the four files and no temporaries, replacing an older set, failing before any
// rename, an unwritable directory (also as root: CI runs as root), the fallback for a read-only
// parent, a rendering error that writes nothing.
#include "mer/sim/outputs.hpp"

#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fixture.hpp"

namespace mer::sim::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class OutputsWriteTest : public OutputsTest {
 protected:
  void SetUp() override {
    base = fs::path(::testing::TempDir()) /
           ("mer_outputs_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base);
    fs::create_directories(base);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(base, fs::perms::owner_all, ec);
    fs::remove_all(base, ec);
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // The names a reader sees (the hidden .rover* bookkeeping of output_dir.hpp left out).
  static std::set<std::string> entries(const fs::path& p) {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(p)) {
      const std::string n = e.path().filename().string();
      if (!n.starts_with(".rover")) out.insert(n);
    }
    return out;
  }
  // The hidden ones, generations counted rather than named.
  static std::multiset<std::string> hidden(const fs::path& p) {
    std::multiset<std::string> out;
    for (const auto& e : fs::directory_iterator(p)) {
      const std::string n = e.path().filename().string();
      if (n.starts_with(".rover-set-")) {
        out.insert(".rover-set-*");
      } else if (n.starts_with(".rover")) {
        out.insert(n);
      }
    }
    return out;
  }
  fs::path base;
};

TEST_F(OutputsWriteTest, WritesTheFourFilesAndNoTemporaries) {
  const fs::path out = base / "a" / "b" / "out";
  auto ok = write_outputs(run, terrain, out);
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(entries(out),
            (std::set<std::string>{"report.json", "telemetry.csv", "map.png", "report.html"}));
  EXPECT_EQ(entries(base / "a" / "b"), (std::set<std::string>{"out"}));  // temp dir gone
  EXPECT_EQ(slurp(out / "report.json"), report_json(run));
  EXPECT_EQ(slurp(out / "telemetry.csv"), telemetry_csv(run));
  const cv::Mat img = cv::imread((out / "map.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, map_geometry(terrain).image_width_px());
  EXPECT_NE(slurp(out / "report.html").find("data:image/png;base64,"), std::string::npos);

  // Again, over the old files, with a trailing slash and another record.
  run.seed = 43;
  ok = write_outputs(run, terrain, out.string() + "/");
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(json::parse(slurp(out / "report.json"))["seed"], 43);
  EXPECT_EQ(entries(base / "a" / "b"), (std::set<std::string>{"out"}));
}

TEST_F(OutputsWriteTest, FailsWhenTheDirectoryCannotBeCreatedAndLeavesNothing) {
  const fs::path blocker = base / "blocker";
  std::ofstream(blocker) << "a regular file";
  const fs::path out = blocker / "out";
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().find(out.string()), std::string::npos) << ok.error();
  EXPECT_NE(ok.error().find("Not a directory"), std::string::npos) << ok.error();
  EXPECT_EQ(entries(base), (std::set<std::string>{"blocker"}));
  EXPECT_EQ(slurp(blocker), "a regular file");
}

TEST_F(OutputsWriteTest, FailsBeforeAnyRenameWhenATargetIsADirectory) {
  const fs::path out = base / "out";
  fs::create_directories(out / "report.html");  // cannot be replaced by a file
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().find((out / "report.html").string()), std::string::npos) << ok.error();
  EXPECT_EQ(entries(out), (std::set<std::string>{"report.html"}));  // no new file half-set
  EXPECT_EQ(entries(base), (std::set<std::string>{"out"}));         // temp dir gone
}

// A directory in which this process cannot create entries, whoever it runs as. An ordinary user:
// read and execute permission only. Root ignores permissions (CI runs as root), so then: the
// immutable attribute (chattr +i, FS_IOC_SETFLAGS: ext2/3/4, xfs, btrfs), which root cannot write
// through either; where the filesystem has no such attribute, /sys, where sysfs refuses mkdir to
// everyone. `how` says which; `path` is empty when none is available.
class Unwritable {
 public:
  explicit Unwritable(const fs::path& dir) {
    fs::create_directories(dir);
    if (::geteuid() != 0) {
      fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
      path = dir;
      how = "read-only permissions";
      restore_ = [dir] {
        std::error_code ec;
        fs::permissions(dir, fs::perms::owner_all, ec);
      };
      return;
    }
    if (set_immutable(dir, true)) {
      path = dir;
      how = "the immutable attribute (root)";
      restore_ = [dir] { static_cast<void>(set_immutable(dir, false)); };
      return;
    }
    std::error_code ec;
    if (fs::is_directory("/sys", ec) && ::mkdir("/sys/mer_outputs_probe", 0755) != 0) {
      path = "/sys";
      how = "sysfs (root, no immutable attribute on this filesystem)";
    }
  }
  ~Unwritable() {
    if (restore_) restore_();
  }
  Unwritable(const Unwritable&) = delete;
  Unwritable& operator=(const Unwritable&) = delete;

  fs::path path;
  std::string how;

 private:
  static bool set_immutable(const fs::path& dir, bool on) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return false;
    int flags = 0;
    bool ok = ::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0;
    if (ok) {
      flags = on ? (flags | FS_IMMUTABLE_FL) : (flags & ~FS_IMMUTABLE_FL);
      ok = ::ioctl(fd, FS_IOC_SETFLAGS, &flags) == 0;
    }
    ::close(fd);
    if (!ok || !on) return ok;
    // The attribute must really stop root: probe it.
    const fs::path probe = dir / ".probe";
    if (::mkdir(probe.c_str(), 0755) == 0) {
      ::rmdir(probe.c_str());
      static_cast<void>(set_immutable(dir, false));
      return false;
    }
    return true;
  }
  std::function<void()> restore_;
};

TEST_F(OutputsWriteTest, FailsInAnUnwritableDirectoryAndLeavesNoFiles) {
  const Unwritable parent(base / "ro");
  if (parent.path.empty()) {
    GTEST_SKIP() << "no directory this process cannot write to (root, no immutable attribute, no sysfs)";
  }
  std::cout << "unwritable directory: " << parent.path << " by " << parent.how << "\n";
  const fs::path out = parent.path / ("mer_outputs_test_out_" + std::to_string(::getpid()));
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_FALSE(ok.has_value()) << "wrote into " << out << " made unwritable by " << parent.how;
  EXPECT_NE(ok.error().find(out.string()), std::string::npos) << ok.error();
  const bool os_reason = ok.error().find("Permission denied") != std::string::npos ||
                         ok.error().find("Operation not permitted") != std::string::npos;
  EXPECT_TRUE(os_reason) << ok.error();
  std::error_code ec;
  EXPECT_FALSE(fs::exists(out, ec));
  if (parent.path != "/sys") {
    EXPECT_TRUE(entries(parent.path).empty());
  }
}

// An existing, writable DIR in a parent that refuses new entries: the temporary directory goes
// inside DIR instead, and is gone afterwards (the fallback path, as root too).
TEST_F(OutputsWriteTest, ExistingDirectoryInAnUnwritableParentStillWorks) {
  const fs::path out = base / "ro" / "out";
  fs::create_directories(out);
  const Unwritable parent(base / "ro");
  if (parent.path != base / "ro") GTEST_SKIP() << "cannot make a parent directory unwritable here";
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(entries(out),
            (std::set<std::string>{"report.json", "telemetry.csv", "map.png", "report.html"}));
  EXPECT_EQ(entries(base / "ro"), (std::set<std::string>{"out"}));
}

// write_files alone: any set of files, the previous set kept when a target cannot be replaced.
TEST_F(OutputsWriteTest, WriteFilesReplacesTheSetOrKeepsTheOldOne) {
  const fs::path out = base / "set";
  const std::vector<OutputFile> first = {{"a.txt", "one\n"}, {"b.txt", "two\n"}};
  ASSERT_TRUE(write_files(out, first).has_value());
  EXPECT_EQ(slurp(out / "a.txt"), "one\n");
  const std::vector<OutputFile> second = {{"a.txt", "ONE\n"}, {"b.txt", "TWO\n"}, {"c", ""}};
  ASSERT_TRUE(write_files(out, second).has_value());
  EXPECT_EQ(slurp(out / "b.txt"), "TWO\n");
  EXPECT_EQ(entries(out), (std::set<std::string>{"a.txt", "b.txt", "c"}));
  fs::create_directories(out / "d");  // a directory where a file should go: refused up front
  const std::vector<OutputFile> third = {{"a.txt", "three\n"}, {"d", "x"}};
  const auto failed = write_files(out, third);
  ASSERT_FALSE(failed.has_value());
  EXPECT_NE(failed.error().find((out / "d").string()), std::string::npos) << failed.error();
  EXPECT_EQ(slurp(out / "a.txt"), "ONE\n");                 // untouched
  EXPECT_EQ(entries(base), (std::set<std::string>{"set"}));  // no temporary left
}

TEST_F(OutputsWriteTest, ARenderingErrorWritesNothing) {
  run.map->known.clear();
  const fs::path out = base / "out";
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().find(out.string()), std::string::npos) << ok.error();
  EXPECT_FALSE(fs::exists(out));
}

// --- the published set: one generation behind one link (output_dir.hpp) ---

std::vector<OutputFile> tagged_set(const std::string& tag) {
  return {{"report.json", tag + "-report"}, {"telemetry.csv", tag + "-telemetry"},
          {"map.png", tag + "-map"}, {"report.html", tag + "-html"}};
}

// The tag every file of `dir` carries when they all come from one set; "" for a mix or a missing
// file (which is what a reader must never see).
std::string set_tag(const fs::path& dir) {
  std::string tag;
  for (const OutputFile& f : tagged_set("x")) {
    std::ifstream in(dir / f.name, std::ios::binary);
    if (!in) return "";
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto dash = text.find('-');
    if (dash == std::string::npos || text.substr(dash) != f.bytes.substr(1)) return "";
    const std::string t = text.substr(0, dash);
    if (!tag.empty() && t != tag) return "";
    tag = t;
  }
  return tag;
}

TEST_F(OutputsWriteTest, PublishesTheSetBehindOneLinkAndKeepsOtherFiles) {
  const fs::path out = base / "out";
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "mine";
  ASSERT_TRUE(write_files(out, tagged_set("A")).has_value());
  EXPECT_EQ(set_tag(out), "A");
  EXPECT_EQ(hidden(out), (std::multiset<std::string>{".rover-current", ".rover-set-*", ".rover.lock"}));
  EXPECT_TRUE(fs::is_symlink(out / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "report.json"));  // what a reader opens
  ASSERT_TRUE(write_files(out, tagged_set("B")).has_value());
  EXPECT_EQ(set_tag(out), "B");
  EXPECT_EQ(hidden(out), (std::multiset<std::string>{".rover-current", ".rover-set-*", ".rover.lock"}));
  // A smaller set: the names it no longer has go; the user's file stays.
  ASSERT_TRUE(write_files(out, std::vector<OutputFile>{{"report.json", "C"}}).has_value());
  EXPECT_EQ(entries(out), (std::set<std::string>{"notes.txt", "report.json"}));
  EXPECT_EQ(slurp(out / "notes.txt"), "mine");
  EXPECT_EQ(entries(base), (std::set<std::string>{"out"}));  // nothing beside DIR, ever
}

TEST_F(OutputsWriteTest, RefusesReservedAndPathNames) {
  const fs::path out = base / "out";
  for (const char* name : {".rover-current", "a/b", "..", ""}) {
    const auto ok = write_files(out, std::vector<OutputFile>{{name, "x"}});
    EXPECT_FALSE(ok.has_value()) << name;
  }
  EXPECT_FALSE(fs::exists(out));  // created by the open, removed again
}

// A second OutputDir on the same directory (another run) is refused while the first is open.
TEST_F(OutputsWriteTest, ASecondRunOnTheSameDirectoryIsRefusedAsBusy) {
  const fs::path out = base / "out";
  auto first = OutputDir::open(out);
  ASSERT_TRUE(first.has_value()) << first.error().message;
  const auto second = OutputDir::open(out);
  ASSERT_FALSE(second.has_value());
  EXPECT_EQ(second.error().kind, OutputDirErrorKind::busy);
  EXPECT_NE(second.error().message.find(out.string()), std::string::npos) << second.error().message;
  ASSERT_TRUE(first->commit(tagged_set("A")).has_value());
  { const OutputDir released = std::move(*first); }
  EXPECT_TRUE(OutputDir::open(out).has_value());
}

// A run refused after --out was opened (bad input found by the runner) leaves nothing: the
// directories open created go again; an existing directory keeps only its lock file.
TEST_F(OutputsWriteTest, AnOpenWithoutACommitLeavesNothingItCreated) {
  { const auto dropped = OutputDir::open(base / "new" / "deeper");
    ASSERT_TRUE(dropped.has_value()) << dropped.error().message;
    EXPECT_TRUE(fs::is_directory(base / "new" / "deeper")); }
  EXPECT_EQ(entries(base), std::set<std::string>{});
  fs::create_directories(base / "old");
  { const auto dropped = OutputDir::open(base / "old"); }
  EXPECT_EQ(entries(base), (std::set<std::string>{"old"}));
  EXPECT_TRUE(entries(base / "old").empty());
}

// The crash test: a child process commits set B over set A and is SIGKILLed after step k of the
// commit, for every k; the directory must then show all of A or all of B, and the next commit
// must succeed and leave one generation. Both starting layouts: a published set, and plain files
// (written by an older version: the conversion path).
TEST_F(OutputsWriteTest, KilledAtAnyStepOfACommitLeavesOneCompleteSet) {
  for (const bool plain_start : {false, true}) {
    int completed_without_kill = 0;
    for (int kill_after = 1; kill_after <= 16 && completed_without_kill == 0; ++kill_after) {
      const fs::path out = base / ("out_" + std::to_string(plain_start) + "_" + std::to_string(kill_after));
      fs::create_directories(out);
      if (plain_start) {
        for (const OutputFile& f : tagged_set("A")) std::ofstream(out / f.name) << f.bytes;
      } else {
        ASSERT_TRUE(write_files(out, tagged_set("A")).has_value());
      }
      ASSERT_EQ(set_tag(out), "A");
      const pid_t child = ::fork();
      ASSERT_GE(child, 0);
      if (child == 0) {
        int steps = 0;
        auto dir = OutputDir::open(out);
        if (!dir) ::_exit(10);
        const auto ok = dir->commit(tagged_set("B"), [&](std::string_view) {
          if (++steps == kill_after) ::raise(SIGKILL);
        });
        ::_exit(ok ? 0 : 11);
      }
      int status = 0;
      ASSERT_EQ(::waitpid(child, &status, 0), child);
      const bool killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
      if (!killed) {
        ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
        ++completed_without_kill;  // k is past the last step: every step was covered
      }
      const std::string tag = set_tag(out);
      EXPECT_TRUE(tag == "A" || tag == "B") << "a mixed or missing set after a kill at step " << kill_after
                                            << (plain_start ? " (plain start)" : "");
      if (!killed) {
        EXPECT_EQ(tag, "B");
      }
      ASSERT_TRUE(write_files(out, tagged_set("C")).has_value()) << "after a kill at step " << kill_after;
      EXPECT_EQ(set_tag(out), "C");
      EXPECT_EQ(hidden(out), (std::multiset<std::string>{".rover-current", ".rover-set-*", ".rover.lock"}))
          << "leftovers after a kill at step " << kill_after;
    }
    EXPECT_EQ(completed_without_kill, 1) << "the commit has more than 15 steps: raise the bound";
  }
}

// SIGTERM (and SIGINT, SIGHUP, SIGQUIT) arriving during a commit act after it: the process still
// dies of the signal, with the new set complete.
TEST_F(OutputsWriteTest, ATerminationSignalDuringACommitActsAfterIt) {
  const fs::path out = base / "out";
  ASSERT_TRUE(write_files(out, tagged_set("A")).has_value());
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto dir = OutputDir::open(out);
    if (!dir) ::_exit(10);
    const auto ok = dir->commit(tagged_set("B"), [](std::string_view step) {
      if (step == "generation_written") ::kill(::getpid(), SIGTERM);
    });
    ::_exit(ok ? 0 : 11);  // not reached when the signal acts after the commit
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_EQ(set_tag(out), "B");
}

// A terminating signal between open and the first commit (a user's Ctrl-C, a scheduler's SIGTERM
// during the simulation) removes what open created, as the destructor would, and the process
// still dies of the signal. An existing directory keeps its files; a forked child that gets the
// signal (a campaign worker) leaves its parent's directory alone; after a commit nothing goes.
TEST_F(OutputsWriteTest, ATerminationSignalBeforeTheCommitRemovesWhatOpenCreated) {
  fs::create_directories(base / "old");
  std::ofstream(base / "old" / "keep.txt") << "mine\n";
  for (const int sig : {SIGTERM, SIGINT, SIGHUP, SIGQUIT}) {
    const fs::path fresh = base / ("new" + std::to_string(sig));
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      auto created = OutputDir::open(fresh / "a" / "b");
      auto existing = OutputDir::open(base / "old");
      if (!created || !existing) ::_exit(10);
      const pid_t worker = ::fork();  // a worker process that dies of the same signal first
      if (worker == 0) {
        ::raise(sig);
        ::_exit(12);
      }
      int ws = 0;
      if (worker < 0 || ::waitpid(worker, &ws, 0) != worker || !WIFSIGNALED(ws)) ::_exit(13);
      if (!fs::is_directory(fresh / "a" / "b")) ::_exit(14);  // the worker removed our directory
      ::raise(sig);  // "during the simulation"
      ::_exit(11);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "signal " << sig << ": status " << status;
    EXPECT_FALSE(fs::exists(fresh)) << "signal " << sig << " left " << fresh;
    EXPECT_EQ(entries(base / "old"), (std::set<std::string>{"keep.txt"})) << "signal " << sig;
  }
  // After a commit the directory holds a set: a signal leaves it.
  const fs::path out = base / "committed";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto dir = OutputDir::open(out / "x");
    if (!dir || !dir->commit(tagged_set("A"))) ::_exit(10);
    ::raise(SIGTERM);
    ::_exit(11);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_EQ(set_tag(out / "x"), "A");
}

// --out on another filesystem than its parent (a tmpfs mounted here: a mount point, where the old
// temp-directory-in-the-parent design failed with EXDEV after the whole run).
TEST_F(OutputsWriteTest, WritesIntoAMountPoint) {
  const fs::path mnt = base / "mnt";
  fs::create_directories(mnt);
  if (::mount("mer_outputs_test", mnt.c_str(), "tmpfs", 0, "size=16m") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << "; needs root, CAP_SYS_ADMIN)";
  }
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  auto ok = write_outputs(run, terrain, mnt);
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(slurp(mnt / "report.json"), report_json(run));
  run.seed = 44;
  ok = write_outputs(run, terrain, mnt);
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(json::parse(slurp(mnt / "report.json"))["seed"], 44);
  EXPECT_EQ(entries(mnt), (std::set<std::string>{"report.json", "telemetry.csv", "map.png", "report.html"}));
  // And through a symlink to it.
  fs::create_symlink(mnt, base / "link");
  ok = write_outputs(run, terrain, base / "link");
  ASSERT_TRUE(ok.has_value()) << ok.error();
}

}  // namespace
}  // namespace mer::sim::test
