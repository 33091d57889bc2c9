// output_dir_test.cpp — writing the outputs (outputs.hpp write_outputs, outputs/output_dir.hpp
// write_files): the four files and no temporaries, replacing an older set, failing before any
// rename, an unwritable directory (also as root: CI runs as root), the fallback for a read-only
// parent, a rendering error that writes nothing.
#include "mer/sim/outputs.hpp"

#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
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
  static std::set<std::string> entries(const fs::path& p) {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(p)) out.insert(e.path().filename().string());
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

}  // namespace
}  // namespace mer::sim::test
