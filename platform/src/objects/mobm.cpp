// MOBM: the mobility manager (mobm.hpp).
#include "mobm.hpp"

#include <algorithm>
#include <cmath>

#include "commands.hpp"
#include "mer/platform/camera_rig.hpp"
#include "mer/platform/math.hpp"
#include "param_mirror.hpp"

namespace mer::platform {

namespace {
void post_report(kernel::Report r, Bus& bus) {
  bus.post(ObjectId::mobm, ObjectId::krn, KernelInput{kernel::SubsystemReport{r}});
}
}  // namespace


Mobm::Active* Mobm::find(kernel::CommandId id) noexcept {
  for (Active& a : commands_) {
    if (a.id == id) return &a;
  }
  return nullptr;
}

void Mobm::receive(const Envelope& e, Bus& bus) {
  if (const auto* p = std::get_if<PoseEstimate>(&e.body)) {
    pose_ = *p;
  } else if (const auto* m = std::get_if<MobilityCommand>(&e.body)) {
    on_command(*m, bus);
  } else if (const auto* k = std::get_if<KernelOutput>(&e.body)) {
    on_kernel(k->action, bus);
  } else if (const auto* img = std::get_if<ImageReady>(&e.body)) {
    on_images(*img, bus);
  } else if (const auto* r = std::get_if<PlanResult>(&e.body)) {
    Active* a = driving_ ? find(*driving_) : nullptr;
    if (a == nullptr) return;
    switch (r->verdict) {
      case PlanVerdict::propose:
        a->proposed = r->primitive;
        a->assess_next = r->assess_next;
        log_.add(bus.now_s(), ProposalLog{r->primitive, a->index, r->candidate, kernel::traits(a->mode).terrain_assessment});
        bus.post(ObjectId::mobm, ObjectId::krn, KernelInput{kernel::Proposal{r->primitive, r->map}});
        return;
      case PlanVerdict::goal_reached: return post_report(kernel::Report::goal_reached, bus);
      case PlanVerdict::no_path: return post_report(kernel::Report::nav_no_path, bus);
      case PlanVerdict::no_progress: return post_report(kernel::Report::no_progress, bus);
    }
  } else if (const auto* end = std::get_if<PrimitiveEnded>(&e.body)) {
    Active* a = driving_ ? find(*driving_) : nullptr;
    if (a != nullptr && a->stepped_arc && end->nominal) a->remaining_m -= a->proposed.length_m;
  } else if (const auto* pc = std::get_if<ParamChanged>(&e.body)) {
    apply_param_change(params_, *pc, ObjectId::mobm, log_, bus.now_s());
  }
}

void Mobm::on_images(const ImageReady& img, Bus& bus) {
  // IMG reported a failed acquisition to the kernel itself; the command ends there.
  if (!img.ok) return;
  const Active* a = driving_ ? find(*driving_) : nullptr;
  if (img.serial != image_serial_ || a == nullptr) {
    // Not (or no longer) wanted: the buffers go straight back.
    bus.post(ObjectId::mobm, ObjectId::img, ImageRelease{img.pair.left, img.pair.right});
    return;
  }
  if (kernel::traits(a->mode).visual_odometry && !visodom_noted_) {
    log_.add(bus.now_s(), NoteLog{"MOBM: visual odometry is not built yet: images taken, no pose update"});
    visodom_noted_ = true;
  }
  if (a->goal || kernel::traits(a->mode).terrain_assessment) {
    // NAV gets them with the step's first plan (a guarded arc's step too), and releases them.
    step_images_ = img.pair;
  } else {
    // A directed step in a visodom mode: nothing consumes the pair yet (visual odometry is not
    // built), so MOBM gives it back.
    bus.post(ObjectId::mobm, ObjectId::img, ImageRelease{img.pair.left, img.pair.right});
  }
  plan(bus);
}

void Mobm::on_command(const MobilityCommand& m, Bus& bus) {
  kernel::GroundCommand g = m.command;
  if (m.absolute_heading_rad) {
    g.body = kernel::TurnInPlaceCmd{math::wrap_pi(*m.absolute_heading_rad - pose_.pose.heading_rad)};
  }
  Active a;
  a.index = m.index;
  a.id = g.id;
  a.realtime = m.realtime;
  if (const auto* w = std::get_if<kernel::GoToWaypointCmd>(&g.body)) {
    a.goal = true;
    a.waypoint = *w;
    a.mode = w->mode;
  } else if (const auto* arc = std::get_if<kernel::ArcCmd>(&g.body)) {
    a.mode = arc->mode;
    a.stepped_arc = kernel::steps_between_images(arc->mode);
    a.curvature_per_m = arc->curvature_per_m;
    a.remaining_m = arc->length_m;
  } else if (std::holds_alternative<kernel::TurnToRockCmd>(g.body)) {
    a.turn_to_rock = true;
  }
  if (is_motion(g.body)) driving_ = g.id;
  commands_.push_back(a);
  bus.post(ObjectId::mobm, ObjectId::krn, KernelInput{g});
}

void Mobm::on_kernel(const kernel::Action& action, Bus& bus) {
  if (const auto* c = std::get_if<kernel::Completion>(&action)) {
    const Active* a = find(c->command);
    if (a == nullptr) return;
    bus.post(ObjectId::mobm, ObjectId::cmd,
             CommandDone{a->index, a->id, a->realtime, c->outcome, c->fault, c->veto, std::nullopt});
    if (driving_ == c->command) {
      driving_.reset();
      if (step_images_) {  // the command ended before NAV got its pair
        bus.post(ObjectId::mobm, ObjectId::img, ImageRelease{step_images_->left, step_images_->right});
        step_images_.reset();
      }
    }
    commands_.erase(commands_.begin() + (a - commands_.data()));
    return;
  }
  if (const auto* mc = std::get_if<kernel::ModeChanged>(&action)) {
    if (mc->to == kernel::ModeId::stationary) next_step(bus);
    return;
  }
  if (const auto* v = std::get_if<kernel::Veto>(&action)) {
    Active* a = driving_ ? find(*driving_) : nullptr;
    if (v->command || a == nullptr) return;
    // A vetoed proposal: NAV blocks that candidate and tries another; a stepped directed arc has
    // no other, so its step cannot be driven.
    if (!a->goal || ++a->attempt > kMaxPlanAttempts) return post_report(kernel::Report::nav_no_path, bus);
    plan(bus);
  }
}

CameraId Mobm::step_camera(kernel::DrivingMode mode) const {
  // Terrain assessment images with the pair Table 3 names (camera_rig.hpp autonav_camera:
  // nav.autonav_camera 0 = the HAZCAMs, Spirit; 1 = the NAVCAMs, Opportunity; autonav steps are
  // driven forward, so the front pair); visual odometry always with the NAVCAMs (paper §5: the
  // HAZCAMs' wide field makes feature tracking difficult).
  if (kernel::traits(mode).terrain_assessment) return autonav_camera(params_, /*driving_backward=*/false);
  return CameraId::navcam;
}

void Mobm::next_step(Bus& bus) {
  Active* a = driving_ ? find(*driving_) : nullptr;
  if (a == nullptr) return;
  a->attempt = 0;
  if (a->turn_to_rock) {
    log_.add(bus.now_s(), NoteLog{"MOBM: TURN_TO_A_ROCK needs rock detection (perception), not built yet"});
    return post_report(kernel::Report::nav_no_path, bus);
  }
  const kernel::ModeTraits t = kernel::traits(a->mode);
  // The Extended Mission's skip: NAV said the map already proves the next step's paths safe.
  const bool skip = a->goal && t.terrain_assessment && !t.visual_odometry && !a->assess_next;
  a->assess_next = true;
  if ((t.terrain_assessment || t.visual_odometry) && !skip) {
    bus.post(ObjectId::mobm, ObjectId::img, ImageRequest{++image_serial_, step_camera(a->mode)});
    return;
  }
  plan(bus);
}

void Mobm::plan(Bus& bus) {
  Active* a = driving_ ? find(*driving_) : nullptr;
  if (a == nullptr) return;
  // What NAV is asked for a step: the pose, the mode, and the step's pair (handed over once).
  const auto request = [&] {
    PlanRequest req;
    req.pose = pose_.pose;
    req.mode = a->mode;
    req.attempt = a->attempt;
    if (step_images_) {
      req.images[0] = *step_images_;
      req.image_count = 1;
      step_images_.reset();
    }
    return req;
  };
  if (a->goal) {
    PlanRequest req = request();
    req.goal_x_m = a->waypoint.x_m;
    req.goal_y_m = a->waypoint.y_m;
    req.tolerance_m = a->waypoint.tolerance_m;
    req.new_command = a->first_step;
    req.goal = a->waypoint;
    a->first_step = false;
    bus.post(ObjectId::mobm, ObjectId::nav, req);
    return;
  }
  if (a->stepped_arc) {
    const double step = std::min(std::fabs(a->remaining_m), params_.get("max_image_step_m"));
    a->proposed = kernel::Primitive::arc(a->curvature_per_m, std::copysign(step, a->remaining_m));
    if (kernel::traits(a->mode).terrain_assessment) {
      // Guarded motion: NAV assesses the step's pairs and proposes this very step with the map.
      PlanRequest req = request();
      req.directed = a->proposed;
      bus.post(ObjectId::mobm, ObjectId::nav, req);
      return;
    }
    log_.add(bus.now_s(), ProposalLog{a->proposed, a->index, -1});
    bus.post(ObjectId::mobm, ObjectId::krn, KernelInput{kernel::Proposal{a->proposed, kernel::GoodnessMap{}}});
  }
}

}  // namespace mer::platform
