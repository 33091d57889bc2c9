// outputs/outputs.cpp — the four files of `rover drive --out DIR` (outputs.hpp).
#include "mer/sim/outputs.hpp"

#include <vector>

namespace mer::sim {

tl::expected<void, std::string> write_outputs(const RunRecord& run, const Terrain& terrain,
                                              const std::filesystem::path& dir) {
  auto png = map_png(run, terrain);
  if (!png) {
    return tl::make_unexpected("cannot render map.png for '" + dir.string() + "': " + png.error());
  }
  const std::vector<OutputFile> files = {
      {kOutputFileNames[0], report_json(run)},
      {kOutputFileNames[1], telemetry_csv(run)},
      {kOutputFileNames[2], std::string(reinterpret_cast<const char*>(png->data()), png->size())},
      {kOutputFileNames[3], report_html(run, *png)},
  };
  return write_files(dir, files);
}

}  // namespace mer::sim
