// outputs/output_dir.hpp — a set of files published into a directory so that a reader always sees
// one complete set, the old one or the new one, never a mix and never a half-written file.
//
// Layout inside DIR (everything but the published names is hidden):
//   DIR/.rover.lock          an empty file; flock(2)ed by the process that holds DIR (OutputDir)
//   DIR/.rover-set-XXXXXX/   one generation: the files, written and fsync'ed there
//   DIR/.rover-current       a symlink to the generation in force (".rover-set-XXXXXX")
//   DIR/NAME                 a symlink ".rover-current/NAME" for every published NAME
// Publishing = write the new generation, then rename(2) a new ".rover-current" symlink over the
// old one: one atomic step, inside DIR, so it works when DIR is a mount point or a symlink to
// another filesystem (no EXDEV). Every path DIR/NAME resolves through ".rover-current" at open
// time, so at every instant all names resolve into the same generation. A directory that still
// holds plain files (written before this layout) is converted first without a visible change: its
// files are hard-linked into a generation, ".rover-current" points there, then each plain file is
// replaced by its symlink (each replacement still shows the same bytes).
//
// Crash safety: before the flip nothing a reader resolves changes; after it the new set is
// complete and synced. A process killed at any step (SIGKILL included) leaves the old or the new
// set; the hidden leftovers (a generation, a ".rover-current.tmp-*" link) are removed by the next
// commit on DIR. SIGINT, SIGTERM, SIGHUP and SIGQUIT are blocked while a commit runs, so they take
// effect right after it. Other files in DIR are left alone.
//
// Concurrency: OutputDir::open takes an exclusive, non-blocking flock on DIR/.rover.lock and holds
// it until the OutputDir is destroyed (the kernel releases it if the process dies), so two runs on
// one DIR never mix: the second is refused at open, before it simulates anything.
//
//   auto out = mer::sim::OutputDir::open("out");          // before the work: checks and locks
//   if (!out) { std::cerr << out.error().message << "\n"; return 2; }
//   ... long computation ...
//   std::vector<mer::sim::OutputFile> files = {{"a.txt", "hello\n"}};
//   if (auto ok = out->commit(files); !ok) std::cerr << ok.error() << "\n";
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include <tl/expected.hpp>

namespace mer::sim {

struct OutputFile {
  std::string name;   // a plain file name (no directory part, not starting with ".rover")
  std::string bytes;
};

// Why OutputDir::open refused a directory.
enum class OutputDirErrorKind : std::uint8_t {
  unusable,  // cannot be created, is not a directory, cannot be written (read-only, /proc, …)
  busy,      // another process holds it (an OutputDir is open on it)
};

struct OutputDirError {
  OutputDirErrorKind kind = OutputDirErrorKind::unusable;
  std::string message;  // names the path and the OS reason
};

// Called after each step of a commit with the step's name ("generation_written", "converted",
// "flipped", …); a test seam to kill the process between steps. Empty: nothing called.
using CommitObserver = std::function<void(std::string_view step)>;

class OutputDir {
 public:
  // Creates DIR (with parents) if missing, proves it writable by creating its lock file, and
  // locks it. Nothing else in DIR is touched. Destroyed without a successful commit, it removes
  // what open created (the directories, when still empty but for the lock file), so a run refused
  // after open leaves nothing behind.
  [[nodiscard]] static tl::expected<OutputDir, OutputDirError> open(const std::filesystem::path& dir);

  OutputDir(OutputDir&& other) noexcept;
  OutputDir& operator=(OutputDir&& other) noexcept;
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  ~OutputDir();

  // Publishes `files` as DIR's new set (see the file comment); on failure DIR shows the old set.
  // Refused before any change: a name with a '/' or starting with ".rover", a DIR/NAME that is
  // neither absent, a plain file, nor this layout's symlink.
  [[nodiscard]] tl::expected<void, std::string> commit(std::span<const OutputFile> files,
                                                       const CommitObserver& observer = {});

  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }

 private:
  OutputDir(std::filesystem::path dir, int lock_fd, std::filesystem::path created)
      : dir_(std::move(dir)), lock_fd_(lock_fd), created_(std::move(created)) {}
  void release() noexcept;
  std::filesystem::path dir_;
  int lock_fd_ = -1;
  std::filesystem::path created_;  // the topmost directory open created; empty: none
  bool committed_ = false;
};

// OutputDir::open(dir) then commit(files), with open's refusal as the message.
[[nodiscard]] tl::expected<void, std::string> write_files(const std::filesystem::path& dir,
                                                          std::span<const OutputFile> files);

}  // namespace mer::sim
