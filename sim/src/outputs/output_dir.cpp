// outputs/output_dir.cpp — a set of files written into a directory all-or-nothing
// (outputs/output_dir.hpp).
#include "mer/sim/outputs/output_dir.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <system_error>
#include <utility>
#include <vector>

namespace mer::sim {

namespace {

namespace fs = std::filesystem;

std::string os_reason(int err) { return std::error_code(err, std::generic_category()).message(); }

std::string quoted(const fs::path& p) {
  std::string q(1, '\'');  // (not "'" + p.string(): g++ 12 warns falsely, -Wrestrict)
  q += p.string();
  q += '\'';
  return q;
}

tl::expected<void, std::string> write_file(const fs::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return tl::make_unexpected("cannot create " + quoted(path) + ": " + os_reason(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      return tl::make_unexpected("cannot write " + quoted(path) + ": " + os_reason(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return tl::make_unexpected("cannot sync " + quoted(path) + ": " + os_reason(err));
  }
  if (::close(fd) != 0) {
    return tl::make_unexpected("cannot close " + quoted(path) + ": " + os_reason(errno));
  }
  return {};
}

// Removes the temporary directory on every path out of write_outputs.
class TempDir {
 public:
  explicit TempDir(fs::path path) : path_(std::move(path)) {}
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

tl::expected<fs::path, std::string> make_temp_dir(const fs::path& parent, const std::string& name) {
  std::string pattern = (parent / ("." + name + ".tmp-XXXXXX")).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr) {
    return tl::make_unexpected("cannot create a temporary directory in " + quoted(parent) + ": " +
                               os_reason(errno));
  }
  return fs::path(buf.data());
}

}  // namespace

tl::expected<void, std::string> write_files(const fs::path& dir, std::span<const OutputFile> files) {
  // 1. The output directory (with parents).
  std::error_code ec;
  fs::path target = fs::absolute(dir, ec);
  if (ec) return tl::make_unexpected("cannot resolve " + quoted(dir) + ": " + ec.message());
  target = target.lexically_normal();
  if (!target.has_filename()) target = target.parent_path();
  fs::create_directories(target, ec);
  if (ec) {
    return tl::make_unexpected("cannot create output directory " + quoted(target) + ": " +
                               ec.message());
  }
  if (!fs::is_directory(target, ec)) {
    return tl::make_unexpected("cannot use " + quoted(target) +
                               " as output directory: " + os_reason(ENOTDIR));
  }

  // 2. A fresh temporary directory next to it (same filesystem, so rename(2) works); inside it
  // when the parent refuses (e.g. an existing DIR in a read-only parent).
  auto temp_path = make_temp_dir(target.parent_path(), target.filename().string());
  if (!temp_path) {
    auto inside = make_temp_dir(target, "outputs");
    if (!inside) return tl::make_unexpected(temp_path.error() + "; and " + inside.error());
    temp_path = std::move(inside);
  }
  const TempDir temp(*temp_path);

  // 3. Write and sync every file there.
  for (const OutputFile& f : files) {
    if (auto ok = write_file(temp.path() / f.name, f.bytes); !ok) return ok;
  }

  // 4. Check the targets, and keep a hard link to each existing older file for rollback.
  std::vector<bool> had_old(files.size(), false);
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path dest = target / files[i].name;
    struct stat st {};
    if (::lstat(dest.c_str(), &st) != 0) {
      if (errno == ENOENT) continue;
      return tl::make_unexpected("cannot inspect " + quoted(dest) + ": " + os_reason(errno));
    }
    if (!S_ISREG(st.st_mode)) {
      return tl::make_unexpected("cannot replace " + quoted(dest) +
                                 ": it exists and is not a regular file");
    }
    const fs::path old = temp.path() / (files[i].name + ".old");
    if (::link(dest.c_str(), old.c_str()) != 0) {
      return tl::make_unexpected("cannot keep the previous " + quoted(dest) +
                                 " for rollback: " + os_reason(errno));
    }
    had_old[i] = true;
  }

  // 5. Rename each into place; on failure, put back what was there.
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path src = temp.path() / files[i].name;
    const fs::path dest = target / files[i].name;
    if (::rename(src.c_str(), dest.c_str()) == 0) continue;
    std::string message =
        "cannot move " + quoted(src) + " to " + quoted(dest) + ": " + os_reason(errno);
    for (std::size_t j = 0; j < i; ++j) {
      const fs::path done = target / files[j].name;
      const fs::path old = temp.path() / (files[j].name + ".old");
      const int rc = had_old[j] ? ::rename(old.c_str(), done.c_str()) : ::unlink(done.c_str());
      if (rc != 0) message += "; rollback of " + quoted(done) + " failed: " + os_reason(errno);
    }
    return tl::make_unexpected(message);
  }

  // 6. Make the renames durable (best effort: a directory fsync failure is not an output error).
  const int dfd = ::open(target.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    static_cast<void>(::fsync(dfd));
    ::close(dfd);
  }
  return {};
}

}  // namespace mer::sim
