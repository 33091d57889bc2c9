// outputs/output_dir.cpp — a set of files published into a directory as one generation behind a
// symlink flip (outputs/output_dir.hpp has the layout and the crash-consistency argument).
#include "mer/sim/outputs/output_dir.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <set>
#include <system_error>
#include <utility>
#include <vector>

namespace mer::sim {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kLockName = ".rover.lock";
constexpr std::string_view kCurrentName = ".rover-current";
constexpr std::string_view kSetPrefix = ".rover-set-";
constexpr std::string_view kCurrentTmpPrefix = ".rover-current.tmp-";
constexpr std::string_view kReserved = ".rover";

std::string os_reason(int err) { return std::error_code(err, std::generic_category()).message(); }

std::string quoted(const fs::path& p) {
  std::string q(1, '\'');  // (not "'" + p.string(): g++ 12 warns falsely, -Wrestrict)
  q += p.string();
  q += '\'';
  return q;
}

tl::expected<void, std::string> fail(const std::string& what, const fs::path& p, int err) {
  return tl::make_unexpected(what + " " + quoted(p) + ": " + os_reason(err));
}

tl::expected<void, std::string> write_file(const fs::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return fail("cannot create", path, errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      return fail("cannot write", path, err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return fail("cannot sync", path, err);
  }
  if (::close(fd) != 0) return fail("cannot close", path, errno);
  return {};
}

// fsync of a directory: makes its entries (renames, links) durable.
tl::expected<void, std::string> sync_dir(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return fail("cannot open", dir, errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // Some filesystems refuse fsync on a directory (EINVAL): their entries are as durable as it gets.
  if (rc != 0 && err != EINVAL) return fail("cannot sync", dir, err);
  return {};
}

std::vector<std::string> list_dir(const fs::path& dir) {
  std::vector<std::string> names;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return names;
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n = e->d_name;
    if (n != "." && n != "..") names.emplace_back(n);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

std::optional<std::string> read_link(const fs::path& p) {
  std::string buf(4096, '\0');
  const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size());
  if (n < 0 || static_cast<std::size_t>(n) == buf.size()) return std::nullopt;
  buf.resize(static_cast<std::size_t>(n));
  return buf;
}

std::string link_text(const std::string& name) { return std::string(kCurrentName) + "/" + name; }

// ---- Cleanup on a terminating signal ----------------------------------------------------------
// An OutputDir that created its directory and has not committed yet is undone by its destructor
// (release); a SIGINT/SIGTERM/SIGHUP/SIGQUIT during the long computation between open and commit
// runs no destructor, so the handler below does the same work: it unlinks the lock file and
// removes the directories open created, deepest first (rmdir: only empty ones), then re-raises
// the signal with its default action, so the process still dies of it. A handler may only call
// async-signal-safe functions (unlink, rmdir, getpid, strlen, sigaction, raise): the paths are
// copied into static buffers when the slot is armed, and a slot belongs to the process that armed
// it (a forked child, such as a campaign worker, leaves its parent's directory alone). Handlers
// are installed once, for signals whose disposition is still the default (a SIG_IGN set by nohup
// or a shell stays). Paths longer than the buffer, or more open directories than slots, keep the
// old behaviour (leftovers that the destructor would have removed).
struct SignalCleanup {
  std::atomic<bool> armed{false};
  pid_t owner = 0;
  std::array<char, PATH_MAX> lock{};
  std::array<char, PATH_MAX> dir{};
  std::size_t created_len = 0;  // strlen of the topmost created directory (a prefix of dir)
};
constexpr std::size_t kCleanupSlots = 4;
std::array<SignalCleanup, kCleanupSlots> g_cleanups;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables): the handler's only state
std::atomic<bool> g_handlers_installed{false};
constexpr std::array<int, 4> kTerminatingSignals = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

// Undoes what open created, for release() and the signal handler alike (async-signal-safe): the
// lock file, then `dir` and its parents while they are empty, up to the created_len-long prefix
// (the topmost directory open made). `dir` is cut in place.
void undo_created(const char* lock, char* dir, std::size_t created_len) noexcept {
  ::unlink(lock);
  std::size_t len = std::strlen(dir);
  while (len >= created_len && ::rmdir(dir) == 0 && len > created_len) {
    while (len > 1 && dir[len - 1] != '/') --len;  // cut the last component
    if (len <= 1) break;
    dir[--len] = '\0';
  }
}

extern "C" void undo_created_and_reraise(int sig) {
  const pid_t me = ::getpid();
  for (SignalCleanup& c : g_cleanups) {
    if (!c.armed.load(std::memory_order_acquire) || c.owner != me) continue;
    undo_created(c.lock.data(), c.dir.data(), c.created_len);
  }
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);  // delivered when this handler returns: the process dies of the signal
}

void install_cleanup_handlers() {
  if (g_handlers_installed.exchange(true)) return;
  for (const int sig : kTerminatingSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;  // NOLINT(cppcoreguidelines-pro-type-union-access)
    struct sigaction act {};
    act.sa_handler = undo_created_and_reraise;  // NOLINT(cppcoreguidelines-pro-type-union-access)
    sigemptyset(&act.sa_mask);
    for (const int other : kTerminatingSignals) sigaddset(&act.sa_mask, other);
    ::sigaction(sig, &act, nullptr);
  }
}

// Arms a slot for DIR (created from `created` down); -1 when none is free or a path is too long.
int arm_cleanup(const fs::path& dir, const fs::path& created) {
  const std::string lock = (dir / kLockName).string();
  const std::string d = dir.string();
  const std::string top = created.string();
  if (lock.size() >= PATH_MAX || top.empty() || !d.starts_with(top)) return -1;
  for (std::size_t i = 0; i < g_cleanups.size(); ++i) {
    SignalCleanup& c = g_cleanups[i];
    if (c.armed.load(std::memory_order_acquire)) continue;
    std::memcpy(c.lock.data(), lock.c_str(), lock.size() + 1);
    std::memcpy(c.dir.data(), d.c_str(), d.size() + 1);
    c.created_len = top.size();
    c.owner = ::getpid();
    install_cleanup_handlers();
    c.armed.store(true, std::memory_order_release);
    return static_cast<int>(i);
  }
  return -1;
}

void disarm_cleanup(int slot) noexcept {
  if (slot >= 0) g_cleanups[static_cast<std::size_t>(slot)].armed.store(false, std::memory_order_release);
}

// Blocks the terminating signals a user or a scheduler sends while a commit runs; they are
// delivered (and act) when the commit is over.
class SignalsHeld {
 public:
  SignalsHeld() {
    sigset_t block;
    sigemptyset(&block);
    for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&block, s);
    pthread_sigmask(SIG_BLOCK, &block, &previous_);
  }
  ~SignalsHeld() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

 private:
  sigset_t previous_{};
};

// A generation directory removed on destruction unless kept (published).
class Generation {
 public:
  explicit Generation(fs::path path) : path_(std::move(path)) {}
  Generation(const Generation&) = delete;
  Generation& operator=(const Generation&) = delete;
  ~Generation() {
    if (keep_) return;
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] std::string name() const { return path_.filename().string(); }
  void keep() { keep_ = true; }

 private:
  fs::path path_;
  bool keep_ = false;
};

tl::expected<fs::path, std::string> make_generation(const fs::path& dir) {
  std::string pattern = (dir / (std::string(kSetPrefix) + "XXXXXX")).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr) {
    return tl::make_unexpected("cannot create a temporary directory in " + quoted(dir) + ": " +
                               os_reason(errno));
  }
  return fs::path(buf.data());
}

// Makes DIR/NAME a symlink to `target` in one rename(2) of a fresh link over it (through a
// temporary name among the hidden leftovers a next commit removes).
tl::expected<void, std::string> replace_with_link(const fs::path& dir, const std::string& name,
                                                  const std::string& target) {
  const fs::path tmp = dir / (std::string(kCurrentTmpPrefix) + std::to_string(::getpid()));
  ::unlink(tmp.c_str());
  if (::symlink(target.c_str(), tmp.c_str()) != 0) return fail("cannot create", tmp, errno);
  const fs::path dest = dir / name;
  if (::rename(tmp.c_str(), dest.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return fail("cannot replace", dest, err);
  }
  return {};
}

// Points DIR/.rover-current at `generation` — the commit point — and syncs DIR.
tl::expected<void, std::string> flip(const fs::path& dir, const std::string& generation) {
  if (auto ok = replace_with_link(dir, std::string(kCurrentName), generation); !ok) return ok;
  return sync_dir(dir);
}

// Replaces DIR/NAME (absent or a plain file) by the symlink ".rover-current/NAME", atomically.
tl::expected<void, std::string> install_link(const fs::path& dir, const std::string& name) {
  return replace_with_link(dir, name, link_text(name));
}

enum class Target : std::uint8_t { absent, linked, plain };

void notify(const CommitObserver& observer, std::string_view step) {
  if (observer) observer(step);
}

}  // namespace

tl::expected<OutputDir, OutputDirError> OutputDir::open(const fs::path& dir) {
  const auto unusable = [](std::string m) {
    return tl::make_unexpected(OutputDirError{OutputDirErrorKind::unusable, std::move(m)});
  };
  std::error_code ec;
  fs::path target = fs::absolute(dir, ec);
  if (ec) return unusable("cannot resolve " + quoted(dir) + ": " + ec.message());
  target = target.lexically_normal();
  if (!target.has_filename()) target = target.parent_path();
  fs::path created;  // the topmost directory that does not exist yet
  for (fs::path p = target; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
    created = p;
    if (p == p.parent_path()) break;
  }
  fs::create_directories(target, ec);
  if (ec) return unusable("cannot create output directory " + quoted(target) + ": " + ec.message());
  if (!fs::is_directory(target, ec)) {
    return unusable("cannot use " + quoted(target) + " as output directory: " + os_reason(ENOTDIR));
  }
  const fs::path lock_path = target / kLockName;
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) {
    return unusable("cannot write in output directory " + quoted(target) + ": " + os_reason(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) {
      return tl::make_unexpected(OutputDirError{
          OutputDirErrorKind::busy, "output directory " + quoted(target) + " is in use by another run"});
    }
    return unusable("cannot lock " + quoted(lock_path) + ": " + os_reason(err));
  }
  // The lock file may be left from an earlier run in a directory that has since become
  // read-only: prove that entries can still be created and removed.
  auto probe = make_generation(target);
  if (!probe) {
    ::close(fd);
    return unusable("cannot write in output directory " + quoted(target) + ": " + probe.error());
  }
  if (::rmdir(probe->c_str()) != 0) {
    const int err = errno;
    ::close(fd);
    return unusable("cannot remove " + quoted(*probe) + ": " + os_reason(err));
  }
  const int slot = created.empty() ? -1 : arm_cleanup(target, created);
  return OutputDir(std::move(target), fd, std::move(created), slot);
}

OutputDir::OutputDir(OutputDir&& other) noexcept
    : dir_(std::move(other.dir_)),
      lock_fd_(std::exchange(other.lock_fd_, -1)),
      created_(std::move(other.created_)),
      committed_(other.committed_),
      cleanup_slot_(std::exchange(other.cleanup_slot_, -1)) {}

OutputDir& OutputDir::operator=(OutputDir&& other) noexcept {
  if (this != &other) {
    release();
    dir_ = std::move(other.dir_);
    lock_fd_ = std::exchange(other.lock_fd_, -1);
    created_ = std::move(other.created_);
    committed_ = other.committed_;
    cleanup_slot_ = std::exchange(other.cleanup_slot_, -1);
  }
  return *this;
}

OutputDir::~OutputDir() { release(); }

void OutputDir::release() noexcept {
  if (lock_fd_ < 0) return;
  disarm_cleanup(std::exchange(cleanup_slot_, -1));
  if (!committed_ && !created_.empty()) {
    // Nothing was published in directories this open made: take them away again (rmdir only
    // removes empty ones, so anything put there meanwhile stays).
    std::string dir = dir_.string();
    undo_created((dir_ / kLockName).c_str(), dir.data(), created_.string().size());
  }
  ::close(lock_fd_);  // releases the flock
  lock_fd_ = -1;
}

namespace {

// What is at each target now; refuses, before any change, names that are not plain file names
// and targets that are neither absent, a plain file nor this layout's link.
tl::expected<std::vector<Target>, std::string> classify_targets(const fs::path& dir,
                                                                std::span<const OutputFile> files) {
  std::vector<Target> targets(files.size(), Target::absent);
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string& name = files[i].name;
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
        name.starts_with(kReserved)) {
      return tl::make_unexpected("cannot publish a file named '" + name + "' in " + quoted(dir));
    }
    const fs::path dest = dir / name;
    struct stat st {};
    if (::lstat(dest.c_str(), &st) != 0) {
      if (errno == ENOENT) continue;
      return tl::make_unexpected(fail("cannot inspect", dest, errno).error());
    }
    if (S_ISLNK(st.st_mode) && read_link(dest) == link_text(name)) {
      targets[i] = Target::linked;
    } else if (S_ISREG(st.st_mode)) {
      targets[i] = Target::plain;
    } else {
      return tl::make_unexpected("cannot replace " + quoted(dest) + ": it exists and is not a regular file");
    }
  }
  return targets;
}

// Removes what killed commits left: every generation but `keep`, and temporary links.
void remove_leftovers(const fs::path& dir, const std::optional<std::string>& keep) {
  for (const std::string& n : list_dir(dir)) {
    const bool stale_set = n.starts_with(kSetPrefix) && n != keep;
    if (stale_set || n.starts_with(kCurrentTmpPrefix)) {
      std::error_code ignored;
      fs::remove_all(dir / n, ignored);
    }
  }
}

// Plain files (an older layout, or put there by hand) become a generation first, so that they
// can then be replaced by links without anything visible changing.
tl::expected<void, std::string> convert_plain_files(const fs::path& dir, const std::optional<std::string>& in_force,
                                                    std::span<const OutputFile> files, std::vector<Target>& targets,
                                                    const CommitObserver& observer) {
  auto made = make_generation(dir);
  if (!made) return tl::make_unexpected(made.error());
  Generation converted(*made);
  if (in_force && in_force->starts_with(kSetPrefix)) {
    for (const std::string& n : list_dir(dir / *in_force)) {
      const fs::path src = dir / *in_force / n;
      if (::link(src.c_str(), (converted.path() / n).c_str()) != 0) return fail("cannot link", src, errno);
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (targets[i] != Target::plain) continue;
    const fs::path src = dir / files[i].name;
    const fs::path dst = converted.path() / files[i].name;
    ::unlink(dst.c_str());  // a plain file wins over a stale one in the generation
    if (::link(src.c_str(), dst.c_str()) != 0) return fail("cannot link", src, errno);
  }
  if (auto ok = sync_dir(converted.path()); !ok) return ok;
  if (auto ok = flip(dir, converted.name()); !ok) return ok;
  converted.keep();
  notify(observer, "converted_generation");
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (targets[i] != Target::plain) continue;
    if (auto ok = install_link(dir, files[i].name); !ok) return ok;
    targets[i] = Target::linked;
    notify(observer, "converted_file");
  }
  return sync_dir(dir);
}

// Our links to names the new set no longer has.
void remove_unpublished_links(const fs::path& dir, std::span<const OutputFile> files) {
  std::set<std::string> published;
  for (const OutputFile& f : files) published.insert(f.name);
  for (const std::string& n : list_dir(dir)) {
    if (!n.starts_with(kReserved) && !published.contains(n) && read_link(dir / n) == link_text(n)) {
      ::unlink((dir / n).c_str());
    }
  }
}

}  // namespace

tl::expected<void, std::string> OutputDir::commit(std::span<const OutputFile> files,
                                                  const CommitObserver& observer) {
  const SignalsHeld held;
  // 1. What is there; refuse before any change. 2. Leftovers of killed commits.
  auto targets = classify_targets(dir_, files);
  if (!targets) return tl::make_unexpected(targets.error());
  const std::optional<std::string> in_force = read_link(dir_ / kCurrentName);
  remove_leftovers(dir_, in_force);
  // 3. Plain files into a generation of their own.
  if (std::any_of(targets->begin(), targets->end(), [](Target t) { return t == Target::plain; })) {
    if (auto ok = convert_plain_files(dir_, in_force, files, *targets, observer); !ok) return ok;
  }
  // 4. The new generation, written and synced.
  auto made = make_generation(dir_);
  if (!made) return tl::make_unexpected(made.error());
  Generation fresh(*made);
  for (const OutputFile& f : files) {
    if (auto ok = write_file(fresh.path() / f.name, f.bytes); !ok) return ok;
  }
  if (auto ok = sync_dir(fresh.path()); !ok) return ok;
  notify(observer, "generation_written");
  // 5. Links for new names (they resolve to nothing until the flip, as before).
  for (std::size_t i = 0; i < files.size(); ++i) {
    if ((*targets)[i] != Target::absent) continue;
    if (auto ok = install_link(dir_, files[i].name); !ok) return ok;
    notify(observer, "linked");
  }
  // 6. The commit point.
  if (auto ok = flip(dir_, fresh.name()); !ok) return ok;
  fresh.keep();
  committed_ = true;
  disarm_cleanup(std::exchange(cleanup_slot_, -1));  // the directory now holds a set: keep it
  notify(observer, "flipped");
  // 7. Clean up: older generations, and links to names the new set no longer has.
  remove_leftovers(dir_, fresh.name());
  remove_unpublished_links(dir_, files);
  notify(observer, "cleaned");
  return sync_dir(dir_);
}

tl::expected<void, std::string> write_files(const fs::path& dir, std::span<const OutputFile> files) {
  auto out = OutputDir::open(dir);
  if (!out) return tl::make_unexpected(out.error().message);
  return out->commit(files);
}

}  // namespace mer::sim
