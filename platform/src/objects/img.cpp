// IMG: image acquisition (img.hpp).
#include "img.hpp"

namespace mer::platform {

std::string_view name(ImgError e) noexcept {
  switch (e) {
    case ImgError::camera_no_response: return "camera_no_response";
    case ImgError::camera_bad_request: return "camera_bad_request";
    case ImgError::checksum: return "checksum";
    case ImgError::pool_exhausted: return "pool_exhausted";
    case ImgError::stale_handle: return "stale_handle";
    case ImgError::double_release: return "double_release";
    case ImgError::bad_handle: return "bad_handle";
  }
  return "?";
}

namespace {

ImgError from_pool(PoolError e) noexcept {
  switch (e) {
    case PoolError::exhausted: return ImgError::pool_exhausted;
    case PoolError::bad_handle: return ImgError::bad_handle;
    case PoolError::stale_handle: return ImgError::stale_handle;
    case PoolError::double_release: return ImgError::double_release;
  }
  return ImgError::bad_handle;
}

// What the report shows (the first two texts are the ones earlier versions wrote).
std::string_view note(ImgError e) noexcept {
  switch (e) {
    case ImgError::camera_no_response: return "IMG: camera does not answer";
    case ImgError::camera_bad_request: return "IMG: the camera refused the request";
    case ImgError::checksum: return "IMG: image failed its checksum";
    case ImgError::pool_exhausted: return "IMG: no free image buffer";
    case ImgError::stale_handle: return "IMG: release of a stale image handle";
    case ImgError::double_release: return "IMG: image buffer released twice";
    case ImgError::bad_handle: return "IMG: release of an unknown image handle";
  }
  return "IMG: error";
}

}  // namespace

Img::Img(const ParamSet& params, CameraDevice& camera, TelemetryLog& log)
    : camera_(camera),
      log_(log),
      pool_(static_cast<std::size_t>(params.get("img.pool_buffers")),
            static_cast<std::uint32_t>(params.get("img.width_px")),
            static_cast<std::uint32_t>(params.get("img.height_px"))) {}

void Img::receive(const Envelope& e, Bus& bus) {
  if (const auto* p = std::get_if<PoseEstimate>(&e.body)) {
    pose_ = *p;
  } else if (const auto* i = std::get_if<ImuState>(&e.body)) {
    imu_ = *i;
  } else if (const auto* req = std::get_if<ImageRequest>(&e.body)) {
    acquire(*req, bus);
  } else if (const auto* rel = std::get_if<ImageRelease>(&e.body)) {
    release(*rel, bus);
  }
}

void Img::error(ImgError e, CameraId camera, Bus& bus) {
  log_.add(bus.now_s(), NoteLog{std::string(note(e))});
  log_.add(bus.now_s(), ImgErrorLog{e, camera});
  bus.post(ObjectId::img, ObjectId::krn, KernelInput{kernel::SubsystemReport{kernel::Report::img_error}});
}

void Img::acquire(const ImageRequest& request, Bus& bus) {
  const auto fail = [&](ImgError e) {
    error(e, request.camera, bus);
    bus.post(ObjectId::img, ObjectId::mobm, ImageReady{request.serial, false, e, {}});
  };
  const auto left = pool_.reserve();
  const auto right = pool_.reserve();
  const auto give_back = [&] {
    for (const auto& h : {left, right}) {
      if (!h) continue;
      // Reserved just now, so the release cannot fail; if it ever did, it is an IMG error too.
      if (const auto e = pool_.release(*h)) error(from_pool(*e), request.camera, bus);
    }
  };
  if (!left || !right) {
    give_back();
    return fail(ImgError::pool_exhausted);
  }
  const StereoRequest sr{request.camera, bus.now_s(), pool_.width_px(), pool_.height_px()};
  const auto frame = camera_.acquire(sr, *pool_.writable(*left), *pool_.writable(*right));
  if (!frame) {
    give_back();
    return fail(frame.error() == CameraError::no_response ? ImgError::camera_no_response
                                                          : ImgError::camera_bad_request);
  }
  const auto lv = pool_.view(*left);
  const auto rv = pool_.view(*right);
  if (!lv || !rv || !lv->valid() || !rv->valid() || frame_crc32(*lv) != frame->left_crc32 ||
      frame_crc32(*rv) != frame->right_crc32) {
    give_back();
    return fail(ImgError::checksum);
  }
  ImagePair pair;
  pair.camera = request.camera;
  pair.left = *left;
  pair.right = *right;
  pair.exposure_s = frame->exposure_s;
  pair.acquired.t_s = frame->pose_source.t_s;
  pair.acquired.pose = pose_.pose;
  pair.acquired.pose_valid = pose_.valid;
  pair.acquired.q_SB = math::from_kernel(imu_.q_SB);
  pair.acquired.attitude_valid = imu_.valid;
  pair.acquired.mast = frame->pose_source.mast;
  bus.post(ObjectId::img, ObjectId::mobm, ImageReady{request.serial, true, std::nullopt, pair});
}

void Img::release(const ImageRelease& r, Bus& bus) {
  for (const ImageHandle h : {r.left, r.right}) {
    if (const auto e = pool_.release(h)) error(from_pool(*e), CameraId::navcam, bus);
  }
}

}  // namespace mer::platform
