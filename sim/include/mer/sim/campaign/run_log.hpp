// campaign/run_log.hpp — runs.jsonl, an append-only file of complete lines that survives a kill.
//
// Each line is written by one write(2) of the whole line and its '\n' on an O_APPEND descriptor,
// under an exclusive flock (so worker processes appending to one file never interleave), then
// fsync'ed; a line is finished when its '\n' is on disk. A kill mid-write can leave only a
// torn tail: bytes after the last '\n'. open() removes it (truncates to the last '\n', and
// reports it), so the file holds only complete lines and a resumed campaign reruns that run.
//
//   auto log = RunLog::open(dir / "runs.jsonl");       // creates it; repairs a torn tail
//   for (const std::string& line : log->lines()) ...   // the finished runs
//   if (auto ok = log->append(line); !ok) error(ok.error());
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

namespace mer::sim::campaign {

class RunLog {
 public:
  [[nodiscard]] static tl::expected<RunLog, std::string> open(const std::filesystem::path& path);
  RunLog(RunLog&& other) noexcept;
  RunLog& operator=(RunLog&& other) noexcept;
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;
  ~RunLog();

  // The complete lines the file held at open (without their '\n').
  [[nodiscard]] const std::vector<std::string>& lines() const noexcept { return lines_; }
  // Bytes of a torn last line that open() removed (0: none).
  [[nodiscard]] std::size_t torn_bytes() const noexcept { return torn_bytes_; }
  // Appends `line` (which must hold no '\n') and its '\n' durably.
  [[nodiscard]] tl::expected<void, std::string> append(std::string_view line) const;
  // A fresh descriptor for a forked worker (each process appends through its own).
  [[nodiscard]] tl::expected<RunLog, std::string> reopen() const;

 private:
  RunLog(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<std::string> lines_;
  std::size_t torn_bytes_ = 0;
};

// The complete lines of a runs.jsonl without changing it (merge reads shards this way); a torn
// tail is left out.
[[nodiscard]] tl::expected<std::vector<std::string>, std::string> read_run_lines(const std::filesystem::path& path);

}  // namespace mer::sim::campaign
