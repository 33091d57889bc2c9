// objects.hpp — the flight-software objects (private to platform/; flight_software.hpp is the
// public face). Each object owns its state; the only way in or out is a message on the bus.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/drive_tables.hpp"
#include "mer/platform/flight_software.hpp"

namespace mer::platform {

class Mot final : public Object {
 public:
  explicit Mot(TelemetryLog& log) : log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;
  ActuatorFrame actuators() const noexcept;

 private:
  void on_readings(const HardwareFrame& f, Bus& bus);
  void on_group(const MotorGroupCommand& g);
  void hold_all() noexcept;
  TelemetryLog& log_;
  MotorStatus status_;
  bool initialised_ = false;
  bool active_ = false;
  std::uint16_t group_ = 0;
  std::uint16_t free_ = 0;
  std::array<double, kernel::kMotorCount> goal_{};
  std::array<double, kernel::kMotorCount> rate_{};
  std::array<double, kernel::kMotorCount> hold_{};
  double now_ = 0.0;
};

class Imu final : public Object {
 public:
  explicit Imu(double start_heading_rad) : start_heading_(start_heading_rad) {}
  void receive(const Envelope& e, Bus& bus) override;
  const ImuState& state() const noexcept { return state_; }

 private:
  static constexpr double kLevelTau_s = 5.0;  // complementary filter: accelerometer levelling
  double start_heading_;
  bool started_ = false;
  double last_t_ = 0.0;
  kernel::Quaternion q_;
  double yaw_unwrapped_ = 0.0;
  ImuState state_;
};

class Sapp final : public Object {
 public:
  Sapp(const ParamSet& params, const MobilityGeometry& geometry, const kernel::Pose2& start)
      : params_(params), geometry_(geometry), heading_(start.heading_rad) {
    estimate_.pose = start;
    estimate_.valid = true;
  }
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  const PoseEstimate& estimate() const noexcept { return estimate_; }

 private:
  ParamSet params_;
  MobilityGeometry geometry_;
  ImuState imu_;
  MotorStatus motors_;
  bool have_motors_ = false;
  bool started_ = false;
  double last_t_ = 0.0;
  std::array<double, kWheelCount> last_wheels_{};
  double heading_ = 0.0;  // unwrapped
  double outage_s_ = 0.0;
  bool attitude_known_ = false;
  PoseEstimate estimate_;
};

class Drive final : public Object {
 public:
  Drive(const ParamSet& params, const MobilityGeometry& geometry, TelemetryLog& log)
      : params_(params), geometry_(geometry), tables_(make_default_tables(geometry)), log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  void corrupt_tables() noexcept;

 private:
  enum class Phase : std::uint8_t { idle, steering, driving, calibrating };
  void start(const kernel::MotionGrant& grant, Bus& bus);
  void command_steering(const CornerAngles& target, Bus& bus);
  void start_wheels(Bus& bus);
  void progress(double t_s, Bus& bus);
  void finish(Bus& bus);
  void stop(Bus& bus, bool nominal);
  void fail(Bus& bus, const char* why);
  bool steering_reached() const noexcept;
  bool sapp_attitude_valid() const noexcept;
  std::uint16_t wheel_group(std::uint16_t& free_mask) const;
  static CornerAngles cal_target(std::size_t i) noexcept;

  ParamSet params_;
  MobilityGeometry geometry_;
  DriveTables tables_;
  TelemetryLog& log_;
  bool tables_reported_ = false;
  kernel::Report last_tables_ = kernel::Report::tables_ok;
  MotorStatus motors_;
  PoseEstimate pose_;
  ImuState imu_;
  kernel::Quaternion last_attitude_;
  std::optional<kernel::MotionGrant> grant_;
  Phase phase_ = Phase::idle;
  double phase_started_s_ = 0.0;
  ArcPlan arc_;
  TurnPlan turn_;
  CornerAngles steer_target_{};
  std::array<double, kWheelCount> wheel_start_{};
  double yaw_at_start_ = 0.0;
  double odometry_at_start_ = 0.0;
  std::size_t cal_index_ = 0;
  bool cal_bad_ = false;
};

class Krn final : public Object {
 public:
  Krn(kernel::KernelState s, kernel::SolTimeMs sol_start_ms, TelemetryLog& log)
      : state_(s), sol_start_ms_(sol_start_ms), log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  const kernel::KernelState& state() const noexcept { return state_; }

 private:
  void step(const kernel::EventBody& body, Bus& bus);
  kernel::KernelState state_;
  kernel::SolTimeMs sol_start_ms_;
  TelemetryLog& log_;
};

// ARB and ACM: the owners of the resources the kernel's command limits consult.
class Resources final : public Object {
 public:
  Resources(ObjectId self, std::vector<kernel::Resource> owned) : self_(self), owned_(std::move(owned)) {}
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  void set(kernel::Resource r, bool value) noexcept;

 private:
  ObjectId self_;
  std::vector<kernel::Resource> owned_;
  std::array<bool, 4> value_{true, true, true, true};
  std::array<bool, 4> sent_{};
  std::array<bool, 4> announced_{};
};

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

class Nav final : public Object {
 public:
  explicit Nav(Navigator& navigator) : navigator_(navigator) {}
  void receive(const Envelope& e, Bus& bus) override;

 private:
  Navigator& navigator_;
  std::vector<int> blocked_;
  int last_candidate_ = -1;
};

class Mobm final : public Object {
 public:
  Mobm(const ParamSet& params, TelemetryLog& log) : params_(params), log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;

 private:
  struct Active {
    std::uint32_t index = 0;
    kernel::CommandId id = 0;
    bool realtime = false;
    bool goal = false;             // GO_TO_WAYPOINT
    bool turn_to_rock = false;
    bool stepped_arc = false;      // a directed arc driven in imaging steps
    kernel::DrivingMode mode = kernel::DrivingMode::directed;
    kernel::GoToWaypointCmd waypoint;
    double curvature_per_m = 0.0;
    double remaining_m = 0.0;
    bool first_step = true;
    std::uint32_t attempt = 0;
    kernel::Primitive proposed;
    bool awaiting_kernel = false;
  };
  static constexpr std::uint32_t kMaxPlanAttempts = 32;
  void on_command(const MobilityCommand& m, Bus& bus);
  void on_kernel(const kernel::Action& a, Bus& bus);
  void next_step(Bus& bus);
  void plan(Bus& bus);
  void report(kernel::Report r, Bus& bus);
  Active* find(kernel::CommandId id) noexcept;

  ParamSet params_;
  TelemetryLog& log_;
  PoseEstimate pose_;
  std::vector<Active> commands_;   // every command the kernel has not completed yet
  std::optional<kernel::CommandId> driving_;  // the mobility command that holds the kernel
  std::uint32_t image_serial_ = 0;
  bool visodom_noted_ = false;
};

class Cmd final : public Object {
 public:
  Cmd(const ParamSet& params, std::optional<kernel::SolTimeMs> tod_limit, TelemetryLog& log)
      : params_(params), tod_limit_(tod_limit), log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  void load(std::vector<Uplink> sequence) { sequence_ = std::move(sequence); }
  void realtime(const Uplink& u) { realtime_queue_.push_back(u); }
  bool done() const noexcept { return started_ && next_ >= sequence_.size() && !waiting_; }

 private:
  void dispatch(const Uplink& u, Bus& bus);
  void complete_local(const Uplink& u, kernel::Outcome outcome, Bus& bus);
  ParamSet params_;
  std::optional<kernel::SolTimeMs> tod_limit_;
  TelemetryLog& log_;
  std::vector<Uplink> sequence_;
  std::vector<Uplink> realtime_queue_;
  std::size_t next_ = 0;
  bool started_ = false;
  std::optional<kernel::CommandId> waiting_;  // the sequence command in progress
  std::optional<double> wait_until_s_;
  kernel::CommandId next_id_ = 1;
};

}  // namespace mer::platform
