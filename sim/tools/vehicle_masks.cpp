// vehicle_masks — writes the fixed vehicle mask tables (sim/include/mer/sim/vehicle_masks.hpp)
// generated from the rover's fixed geometry through the camera models:
//
//   build/default/sim/vehicle_masks platform/src/vehicle_mask_table.inc
//
// (no argument: to standard output). Exit 2 with one line on a bad argument or an unwritable file.
#include <cstdio>
#include <string>

#include "mer/sim/vehicle_masks.hpp"

int main(int argc, char** argv) {
  if (argc > 2) {
    std::fprintf(stderr, "usage: vehicle_masks [OUT.inc]\n");
    return 2;
  }
  const auto text = mer::sim::vehicle_mask_table_source();
  if (!text) {
    std::fprintf(stderr, "vehicle_masks: a camera model failed\n");
    return 1;
  }
  if (argc < 2) {
    std::fputs(text->c_str(), stdout);
    return 0;
  }
  std::FILE* out = std::fopen(argv[1], "wb");
  if (out == nullptr) {
    std::fprintf(stderr, "vehicle_masks: cannot write %s\n", argv[1]);
    return 2;
  }
  const bool ok = std::fwrite(text->data(), 1, text->size(), out) == text->size();
  if (std::fclose(out) != 0 || !ok) {
    std::fprintf(stderr, "vehicle_masks: writing %s failed\n", argv[1]);
    return 2;
  }
  return 0;
}
