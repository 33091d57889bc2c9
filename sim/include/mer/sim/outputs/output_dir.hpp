// outputs/output_dir.hpp — a set of files put into a directory so that no file in it is ever
// half-written, and a failure leaves what was there before.
//
// Guarantee: the files are written and fsync'ed into a fresh temporary directory next to dir
// (same parent, so the same filesystem: "<parent>/.<name>.tmp-XXXXXX"; inside dir when the parent
// refuses new entries), then each is rename(2)d into dir. Each rename is atomic. Every check that
// can fail (mkdir, writing, targets that are not regular files) happens before the first rename,
// and an existing older file is hard-linked aside first; if a rename still fails, the files
// already renamed are rolled back (old ones restored, new ones removed), so dir ends with either
// the complete new set or what it had before (only a failure of the rollback itself, reported in
// the message, can leave a mix). The temporary directory is removed on every path. Other files in
// dir are left alone. The error message names the path concerned and the OS reason (strerror).
//
//   std::vector<mer::sim::OutputFile> files = {{"a.txt", "hello\n"}};
//   if (auto ok = mer::sim::write_files("out", files); !ok) std::cerr << ok.error() << "\n";
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include <tl/expected.hpp>

namespace mer::sim {

struct OutputFile {
  std::string name;   // a plain file name (no directory part)
  std::string bytes;
};

[[nodiscard]] tl::expected<void, std::string> write_files(const std::filesystem::path& dir,
                                                          std::span<const OutputFile> files);

}  // namespace mer::sim
