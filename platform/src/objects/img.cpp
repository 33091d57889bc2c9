// IMG: image acquisition (img.hpp).
#include "img.hpp"

namespace mer::platform {

void Img::receive(const Envelope& e, Bus& bus) {
  if (const auto* hw = std::get_if<HwReadings>(&e.body)) {
    camera_ok_ = hw->frame.camera_ok;
    checksum_ok_ = hw->frame.image_checksum_ok;
  } else if (const auto* req = std::get_if<ImageRequest>(&e.body)) {
    const bool ok = camera_ok_ && checksum_ok_;
    if (!ok) log_.add(bus.now_s(), NoteLog{camera_ok_ ? "IMG: image failed its checksum" : "IMG: camera does not answer"});
    bus.post(ObjectId::img, ObjectId::mobm, ImageReady{req->serial, ok, ok ? next_buffer_++ : 0U});
  }
}

}  // namespace mer::platform
