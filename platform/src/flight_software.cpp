// FlightSoftware: the objects on one bus (flight_software.hpp).
#include "mer/platform/flight_software.hpp"

#include "objects/cmd.hpp"
#include "objects/drive.hpp"
#include "objects/img.hpp"
#include "objects/imu.hpp"
#include "objects/krn.hpp"
#include "objects/mobm.hpp"
#include "objects/mot.hpp"
#include "objects/nav.hpp"
#include "objects/resources.hpp"
#include "objects/sapp.hpp"

namespace mer::platform {

struct FlightSoftware::Objects {
  Objects(const FswConfig& c, kernel::KernelState k, Navigator& navigator, CameraDevice& camera)
      : mot(log),
        imu(c.start_pose.heading_rad),
        sapp(c.params, c.geometry, c.start_pose, log),
        drive(c.params, c.geometry, log),
        krn(k, c.sol_start_ms, log),
        arb(ObjectId::arb, {kernel::Resource::arb_granted}),
        acm(ObjectId::acm, {kernel::Resource::acm_ok_to_drive, kernel::Resource::sw_enabled,
                            kernel::Resource::idd_stowed}),
        cmd(c.params, c.tod_limit_ms, log),
        mobm(c.params, log),
        img(c.params, camera, log),
        nav(navigator, c.params, img.pool(), log) {
    scheduler.attach(ObjectId::mot, mot);
    scheduler.attach(ObjectId::imu, imu);
    scheduler.attach(ObjectId::sapp, sapp);
    scheduler.attach(ObjectId::drive, drive);
    scheduler.attach(ObjectId::krn, krn);
    scheduler.attach(ObjectId::arb, arb);
    scheduler.attach(ObjectId::acm, acm);
    scheduler.attach(ObjectId::cmd, cmd);
    scheduler.attach(ObjectId::mobm, mobm);
    scheduler.attach(ObjectId::img, img);
    scheduler.attach(ObjectId::nav, nav);
  }
  TelemetryLog log;
  Scheduler scheduler;
  Mot mot;
  Imu imu;
  Sapp sapp;
  Drive drive;
  Krn krn;
  Resources arb;
  Resources acm;
  Cmd cmd;
  Mobm mobm;
  Img img;
  Nav nav;
};

tl::expected<std::unique_ptr<FlightSoftware>, std::string> FlightSoftware::create(
    FswConfig config, Navigator& navigator, CameraDevice& camera) {
  const kernel::KernelParams kp = config.params.kernel();
  const kernel::ParamCheck check = kernel::make_limits(kp);
  if (!check.ok) {
    return tl::unexpected("kernel parameter '" + std::string(check.bad ? check.bad->name : "?") +
                          "' is out of range");
  }
  auto state = kernel::initial_state(kp);
  if (!state) return tl::unexpected(std::string("the kernel parameters do not make a valid state"));
  std::unique_ptr<FlightSoftware> fsw(new FlightSoftware());
  fsw->objects_ = std::make_unique<Objects>(config, *state, navigator, camera);
  return fsw;
}

FlightSoftware::~FlightSoftware() = default;

void FlightSoftware::load_sequence(std::vector<Uplink> sequence) { objects_->cmd.load(std::move(sequence)); }
void FlightSoftware::uplink_realtime(const Uplink& command) {
  Uplink u = command;
  u.realtime = true;
  objects_->cmd.realtime(u);
}

ActuatorFrame FlightSoftware::cycle(double t_s, const HardwareFrame& readings) {
  Bus& bus = objects_->scheduler.bus();
  for (const ObjectId to : {ObjectId::mot, ObjectId::imu}) bus.post(ObjectId::hw, to, HwReadings{readings});
  objects_->scheduler.run_cycle(t_s);
  return objects_->mot.actuators();
}

bool FlightSoftware::sequence_done() const noexcept { return objects_->cmd.done(); }
const kernel::KernelState& FlightSoftware::kernel_state() const noexcept { return objects_->krn.state(); }
std::optional<kernel::Primitive> FlightSoftware::active_primitive() const noexcept {
  if (const auto* m = std::get_if<kernel::Moving>(&objects_->krn.state().mode)) return m->primitive;
  return std::nullopt;
}
const PoseEstimate& FlightSoftware::pose() const noexcept { return objects_->sapp.estimate(); }
const ImuState& FlightSoftware::imu() const noexcept { return objects_->imu.state(); }
std::vector<LogEntry> FlightSoftware::drain_log() { return objects_->log.drain(); }
Bus& FlightSoftware::bus() noexcept { return objects_->scheduler.bus(); }
void FlightSoftware::corrupt_drive_tables() { objects_->drive.corrupt_tables(); }
void FlightSoftware::set_resource(kernel::Resource resource, bool value) {
  if (resource == kernel::Resource::arb_granted) {
    objects_->arb.set(resource, value);
  } else {
    objects_->acm.set(resource, value);
  }
}

}  // namespace mer::platform
