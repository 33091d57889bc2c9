// run_log.cpp — runs.jsonl's append-only writer and reader (campaign/run_log.hpp).
#include "mer/sim/campaign/run_log.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace mer::sim::campaign {

namespace {

std::string os_error(const std::filesystem::path& p, const char* what) {
  return p.string() + ": " + what + ": " + std::strerror(errno);
}

// The text's complete lines, and how many bytes follow the last '\n'.
std::pair<std::vector<std::string>, std::size_t> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    if (nl > start) lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return {std::move(lines), text.size() - start};
}

tl::expected<std::string, std::string> slurp(const std::filesystem::path& path) {
  const std::ifstream in(path, std::ios::binary);
  if (!in) return tl::unexpected(os_error(path, "cannot read"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

tl::expected<RunLog, std::string> RunLog::open(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return tl::unexpected(os_error(path, "cannot open"));
  RunLog log(path, fd);
  if (::flock(fd, LOCK_EX) != 0) return tl::unexpected(os_error(path, "cannot lock"));
  auto text = slurp(path);
  if (!text) {
    static_cast<void>(::flock(fd, LOCK_UN));
    return tl::unexpected(text.error());
  }
  auto [complete, torn] = split_lines(*text);
  log.lines_ = std::move(complete);
  log.torn_bytes_ = torn;
  if (torn > 0 && (::ftruncate(fd, static_cast<off_t>(text->size() - torn)) != 0 || ::fsync(fd) != 0)) {
    static_cast<void>(::flock(fd, LOCK_UN));
    return tl::unexpected(os_error(path, "cannot remove the torn last line"));
  }
  static_cast<void>(::flock(fd, LOCK_UN));
  return log;
}

RunLog::RunLog(RunLog&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)), lines_(std::move(other.lines_)),
      torn_bytes_(other.torn_bytes_) {}

RunLog& RunLog::operator=(RunLog&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    lines_ = std::move(other.lines_);
    torn_bytes_ = other.torn_bytes_;
  }
  return *this;
}

RunLog::~RunLog() {
  if (fd_ >= 0) ::close(fd_);
}

tl::expected<void, std::string> RunLog::append(std::string_view line) const {
  if (line.find('\n') != std::string_view::npos) return tl::unexpected(path_.string() + ": a line holds a newline");
  std::string bytes(line);
  bytes += '\n';
  if (::flock(fd_, LOCK_EX) != 0) return tl::unexpected(os_error(path_, "cannot lock"));
  const off_t before = ::lseek(fd_, 0, SEEK_END);
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  const bool whole = n >= 0 && static_cast<std::size_t>(n) == bytes.size();
  const int write_errno = errno;
  // A short write (disk full) would glue the next line onto a torn one: take it back.
  if (!whole && n > 0 && before >= 0) static_cast<void>(::ftruncate(fd_, before));
  const bool synced = whole && ::fsync(fd_) == 0;
  static_cast<void>(::flock(fd_, LOCK_UN));
  if (!whole) {
    errno = n < 0 ? write_errno : ENOSPC;
    return tl::unexpected(os_error(path_, "cannot append a run line"));
  }
  if (!synced) return tl::unexpected(os_error(path_, "cannot sync"));
  return {};
}

tl::expected<RunLog, std::string> RunLog::reopen() const {
  const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) return tl::unexpected(os_error(path_, "cannot open"));
  return RunLog(path_, fd);
}

tl::expected<std::vector<std::string>, std::string> read_run_lines(const std::filesystem::path& path) {
  auto text = slurp(path);
  if (!text) return tl::unexpected(text.error());
  return split_lines(*text).first;
}

}  // namespace mer::sim::campaign
