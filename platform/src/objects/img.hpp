// IMG — image acquisition: grabs stereo pairs for MOBM; a camera that does not answer or an
// image failing its checksum is an IMG error.
#pragma once

#include <cstdint>

#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Img final : public Object {
 public:
  explicit Img(TelemetryLog& log) : log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;

 private:
  TelemetryLog& log_;
  bool camera_ok_ = true;
  bool checksum_ok_ = true;
  std::uint32_t next_buffer_ = 1;
};

}  // namespace mer::platform
