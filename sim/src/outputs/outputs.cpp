// outputs/outputs.cpp — the four files of `rover drive --out DIR` (outputs.hpp).
#include "mer/sim/outputs.hpp"

#include <utility>
#include <vector>

namespace mer::sim {

namespace {

tl::expected<std::vector<OutputFile>, std::string> output_files(const RunRecord& run, const Terrain& terrain,
                                                                const std::filesystem::path& dir) {
  auto png = map_png(run, terrain);
  if (!png) {
    return tl::make_unexpected("cannot render map.png for '" + dir.string() + "': " + png.error());
  }
  // The per-step figures' maps (report.html draws the ones it keeps; see step_figure.hpp).
  std::vector<std::vector<std::uint8_t>> figure_maps;
  figure_maps.reserve(run.figures.size());
  for (const StepFigure& f : run.figures) {
    auto bytes = goodness_png(f.map);
    if (!bytes) return tl::make_unexpected("cannot render report.html's step figures for '" + dir.string() + "': " + bytes.error());
    figure_maps.push_back(*std::move(bytes));
  }
  std::vector<OutputFile> files = {
      {kOutputFileNames[0], report_json(run)},
      {kOutputFileNames[1], telemetry_csv(run)},
      {kOutputFileNames[2], std::string(reinterpret_cast<const char*>(png->data()), png->size())},
      {kOutputFileNames[3], report_html(run, *png, figure_maps)},
  };
  return files;
}

}  // namespace

tl::expected<void, std::string> write_outputs(const RunRecord& run, const Terrain& terrain,
                                              const std::filesystem::path& dir) {
  const auto files = output_files(run, terrain, dir);  // rendered before DIR is touched
  if (!files) return tl::make_unexpected(files.error());
  return write_files(dir, *files);
}

tl::expected<void, std::string> write_outputs(const RunRecord& run, const Terrain& terrain, OutputDir& out) {
  const auto files = output_files(run, terrain, out.path());
  if (!files) return tl::make_unexpected(files.error());
  return out.commit(*files);
}

}  // namespace mer::sim
