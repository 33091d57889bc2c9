// WaypointNavigator (navigator.hpp): path selection in every mode, the autonav step (stereo,
// GESTALT, obstacle votes) in the modes with terrain assessment.
#include "mer/autonomy/navigator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include "mer/autonomy/stereo.hpp"
#include "mer/platform/camera_model.hpp"
#include "mer/platform/camera_rig.hpp"
#include "mer/platform/math.hpp"

namespace mer::autonomy {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr std::size_t kMaxStops = 256;
constexpr double kFootprintHalfLength_m = 0.625;  // paper §1: wheels 1.25 m front to back
constexpr double kFootprintHalfWidth_m = 0.5;     // and 1 m side to side

// The pose a primitive ends at, driven exactly (arc: constant curvature; turn: in place).
kernel::Pose2 pose_after(const kernel::Pose2& X, const kernel::Primitive& p) {
  kernel::Pose2 out = X;
  switch (p.kind) {
    case kernel::PrimitiveKind::turn_in_place:
      out.heading_rad = math::wrap_pi(X.heading_rad + p.turn_rad);
      return out;
    case kernel::PrimitiveKind::steer:
    case kernel::PrimitiveKind::cal_steering: return out;
    case kernel::PrimitiveKind::arc: break;
  }
  const double k = p.curvature_per_m;
  const double s = p.length_m;
  const double dh = k * s;
  if (std::fabs(k) < 1e-9) {
    out.x_m += s * std::cos(X.heading_rad);
    out.y_m += s * std::sin(X.heading_rad);
  } else {
    out.x_m += (std::sin(X.heading_rad + dh) - std::sin(X.heading_rad)) / k;
    out.y_m += (std::cos(X.heading_rad) - std::cos(X.heading_rad + dh)) / k;
  }
  out.heading_rad = math::wrap_pi(X.heading_rad + dh);
  return out;
}

// The rover pose of an acquisition in the site frame: SAPP's position and heading, the IMU's
// pitch and roll (level when the attitude is not valid). z = 0: GESTALT's fits are local to one
// update, so only elevations relative to the rover matter.
math::Pose3 acquisition_pose(const platform::AcquisitionPose& a) {
  double pitch = 0.0;
  double roll = 0.0;
  if (a.attitude_valid) {
    const math::HeadingPitchRoll hpr = math::heading_pitch_roll(a.q_SB);
    pitch = hpr.pitch_rad;
    roll = hpr.roll_rad;
  }
  math::Pose3 X = math::Pose3::Identity();
  X.linear() = math::from_heading_pitch_roll(a.pose.heading_rad, pitch, roll).toRotationMatrix();
  X.translation() = math::Vec3(a.pose.x_m, a.pose.y_m, 0.0);
  return X;
}

// Where on level ground (z = 0, rover frame) the ray of a pixel lands; nullopt above the horizon.
std::optional<math::Vec2> ground_point(const platform::CameraModel& m, double x, double y) {
  const auto ray = platform::unproject(m, math::Vec2(x, y));
  if (!ray || ray->direction.z() > -1e-3) return std::nullopt;
  const double t = -ray->origin.z() / ray->direction.z();
  const math::Vec3 p = ray->origin + t * ray->direction;
  return math::Vec2(p.x(), p.y());
}

}  // namespace

// The rover's perception state: one stereo pipeline per camera pair (built on first use for the
// image size NAV hands over) and the buffers reused between runs.
struct WaypointNavigator::Perception {
  // One camera pair's stereo pipeline and its ground field of view (rover frame).
  struct Pair {
    platform::CameraId camera = platform::CameraId::navcam;
    int width = 0;
    double pan_rad = 0.0;
    double tilt_rad = 0.0;
    std::optional<StereoPipeline> stereo;
    math::Vec2 apex_R = math::Vec2::Zero();  // the left camera over the ground
    double heading_R = 0.0;                   // the sector's centre azimuth, rover frame
    double half_angle = 0.0;
    double r_min = 0.0;
    double r_max = 0.0;
    double gate_m = 0.0;  // nav.assess_max_range_m: points farther from the left camera are dropped
    bool sector = false;
  };
  std::vector<Pair> pairs;
  StereoResult result;
  std::vector<math::Vec3> points_R;
  // The last GESTALT update's input (reused: no per-step allocation once warm).
  math::Pose3 X_SR = math::Pose3::Identity();
  std::vector<math::Vec3> points_S;
  std::vector<math::Vec2> fov_S;
};

namespace {

using CameraPair = WaypointNavigator::Perception::Pair;

// The ground field of view of a left camera: the unmasked columns' rays where they meet level
// ground, at the bottom row and two rows above it; the narrowest azimuth on each side wins.
void ground_sector(const platform::CameraModel& left, const platform::GrayImage& mask, double r_min_m,
                   double r_max_m, CameraPair& pair) {
  int c_lo = 0;
  int c_hi = left.width_px - 1;
  const int mid_row = left.height_px / 2;
  if (!mask.empty()) {
    while (c_lo < c_hi && mask.row(mid_row)[c_lo] != 0) ++c_lo;
    while (c_hi > c_lo && mask.row(mid_row)[c_hi] != 0) --c_hi;
  }
  const auto centre = ground_point(left, 0.5 * (c_lo + c_hi), left.height_px - 1.0);
  if (!centre) return;
  const math::Vec2 apex(left.c().x(), left.c().y());
  pair.apex_R = apex;
  pair.heading_R = std::atan2(centre->y() - apex.y(), centre->x() - apex.x());
  pair.half_angle = math::kPi;
  for (const double frac : {1.0, 0.85, 0.7}) {
    for (const int col : {c_lo + 4, c_hi - 4}) {
      const auto g = ground_point(left, col, frac * (left.height_px - 1.0));
      if (!g) continue;
      const double az = math::wrap_pi(std::atan2(g->y() - apex.y(), g->x() - apex.x()) - pair.heading_R);
      pair.half_angle = std::min(pair.half_angle, std::fabs(az));
    }
  }
  pair.r_min = std::max((*centre - apex).norm(), r_min_m);
  pair.r_max = r_max_m;
  pair.sector = pair.half_angle < math::kHalfPi && pair.r_max > pair.r_min;
}

// The pipeline for one pair as IMG reads it out (the rig's models downsampled to the image
// size; the pipeline box-downsamples the images to the processed size, 1024 /
// nav.stereo_downsample = 256 (Table 3), and applies the camera's stored fixed vehicle mask
// there); without a valid rig or model the pair has no pipeline.
CameraPair make_camera_pair(const platform::StereoPairView& view, const platform::ParamSet& params,
                            double map_radius_m) {
  CameraPair pair;
  pair.camera = view.camera;
  pair.width = view.left.width;
  pair.pan_rad = view.acquired.mast ? view.acquired.mast->pan_rad : 0.0;
  pair.tilt_rad = view.acquired.mast ? view.acquired.mast->tilt_rad : 0.0;
  auto rig = view.camera == platform::CameraId::navcam
                 ? platform::rover_stereo_rig(view.camera, params, platform::MastPointing{pair.pan_rad, pair.tilt_rad})
                 : platform::rover_stereo_rig(view.camera, params);
  if (!rig || view.left.width <= 0 || rig->left.width_px % view.left.width != 0) return pair;
  const int factor = rig->left.width_px / view.left.width;
  const auto left = platform::downsample(rig->left, factor);
  const auto right = platform::downsample(rig->right, factor);
  if (!left || !right) return pair;
  StereoParams sp = StereoParams::from(params);
  // IMG reads the detector out binned by `factor`; the pipeline downsamples the rest of the way
  // to the processed size (at least 1: a readout at or below it is processed as it is).
  sp.downsample = std::max(1, sp.downsample / factor);
  const auto processed = platform::downsample(rig->left, factor * sp.downsample);
  if (!processed) return pair;
  StereoSetup setup;
  setup.cameras = StereoCameras{*left, *right};
  setup.fixed_mask = platform::fixed_vehicle_mask(view.camera, processed->width_px, processed->height_px);
  // The field of view reaches no farther than the points GESTALT is given: a cell beyond the gate
  // counted as seen would be assessed on the near part of its rover disc alone and could override
  // what is known (a rock 2.65 m ahead, unseen, was driven into that way with skipped images).
  pair.gate_m = params.get("nav.assess_max_range_m");
  ground_sector(*processed, setup.fixed_mask, sp.min_range_m, std::min({sp.max_range_m, map_radius_m, pair.gate_m}),
                pair);
  auto stereo = StereoPipeline::create(sp, std::move(setup));
  if (stereo) pair.stereo = std::move(*stereo);
  return pair;
}

// Valid points of a stereo result within gate_m of the camera centre, rover frame.
void gated_points(const StereoResult& result, const math::Vec3& camera_R, double gate_m,
                  std::vector<math::Vec3>& out) {
  out.clear();
  for (std::size_t i = 0; i < result.xyz_R.size(); ++i) {
    if (!result.valid(i)) continue;
    const auto& q = result.xyz_R[i];
    const math::Vec3 p(static_cast<double>(q[0]), static_cast<double>(q[1]), static_cast<double>(q[2]));
    if ((p - camera_R).norm() <= gate_m) out.push_back(p);
  }
}

// Marks every unknown cell the centre path touches (the gate's own test: within reach of the
// path), between a and b, known with goodness g.
void fill_touched(kernel::GoodnessMap& map, const kernel::SweptPath& path, const math::Vec2& a,
                  const math::Vec2& b, double reach, std::uint8_t g) {
  const auto cell_index = [&](double v, double origin) {
    return static_cast<long>(std::floor((v - origin) / map.cell_m));
  };
  const long c0 = std::max(0L, cell_index(std::min(a.x(), b.x()) - reach, map.origin_x_m));
  const long c1 = std::min<long>(cell_index(std::max(a.x(), b.x()) + reach, map.origin_x_m), map.cols - 1);
  const long r0 = std::max(0L, cell_index(std::min(a.y(), b.y()) - reach, map.origin_y_m));
  const long r1 = std::min<long>(cell_index(std::max(a.y(), b.y()) + reach, map.origin_y_m), map.rows - 1);
  for (long r = r0; r <= r1; ++r) {
    for (long c = c0; c <= c1; ++c) {
      const auto ur = static_cast<std::size_t>(r);
      const auto uc = static_cast<std::size_t>(c);
      const double cx = map.origin_x_m + (static_cast<double>(c) + 0.5) * map.cell_m;
      const double cy = map.origin_y_m + (static_cast<double>(r) + 0.5) * map.cell_m;
      if (!map.known(ur, uc) && kernel::distance_lower_bound(path, cx, cy) <= reach) map.set(ur, uc, g);
    }
  }
}

// Marks every unknown cell whose centre lies under the wheel footprint at (p, heading) known with
// goodness g.
void fill_footprint(kernel::GoodnessMap& map, const math::Vec2& p, double heading_rad, std::uint8_t g) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  for (std::size_t r = 0; r < map.rows; ++r) {
    for (std::size_t col = 0; col < map.cols; ++col) {
      const double dx = map.origin_x_m + (static_cast<double>(col) + 0.5) * map.cell_m - p.x();
      const double dy = map.origin_y_m + (static_cast<double>(r) + 0.5) * map.cell_m - p.y();
      const bool under = std::fabs(c * dx + s * dy) <= kFootprintHalfLength_m &&
                         std::fabs(-s * dx + c * dy) <= kFootprintHalfWidth_m;
      if (under && !map.known(r, col)) map.set(r, col, g);
    }
  }
}


// The Figure-3 record of one plan: every candidate's full primitive, its obstacle vote as the map
// gave it (`obstacle`, before the kernel's vetoes are blocked), its waypoint vote and the merged
// vote select_path ranked (`ranked`: the obstacle votes after blocking).
platform::PlanDrawing drawing_of(const kernel::Pose2& pose, const NavParams& nav, const std::vector<double>& obstacle,
                                 const std::vector<double>& ranked, std::span<const int> blocked,
                                 const PathChoice* choice) {
  platform::PlanDrawing d;
  d.pose = pose;
  const int n = candidate_count(nav);
  d.candidates.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    platform::CandidateVote v;
    v.primitive = candidate(nav, i).primitive;
    v.obstacle = ui < obstacle.size() ? obstacle[ui] : 0.0;
    v.waypoint = choice != nullptr && ui < choice->waypoint_votes.size() ? choice->waypoint_votes[ui] : 0.0;
    v.merged = ui < ranked.size() ? ranked[ui] * v.waypoint : 0.0;
    v.vetoed = std::find(blocked.begin(), blocked.end(), i) != blocked.end();
    d.candidates.push_back(v);
  }
  d.chosen = choice != nullptr && !choice->no_path ? choice->candidate : -1;
  return d;
}

// What every goal step checks first, blind or on a map: the goal within tolerance, then (on a
// step's first attempt) the limit-cycle check of paper §5. nullopt: plan the step.
std::optional<platform::PlanVerdict> arrived_or_stuck(const platform::PlanRequest& request, const Point2& goal,
                                                      LimitCycleCheck& limit) {
  if (goal_reached(request.pose, goal, request.tolerance_m)) return platform::PlanVerdict::goal_reached;
  if (request.attempt == 0) {
    const double distance = std::hypot(goal.x_m - request.pose.x_m, goal.y_m - request.pose.y_m);
    if (limit.record(distance) == LimitCycleCheck::Status::no_progress) return platform::PlanVerdict::no_progress;
  }
  return std::nullopt;
}

// The candidates the kernel vetoed for this step get vote 0 (they must not be proposed again).
void block_vetoed(std::vector<double>& votes, std::span<const int> blocked) {
  for (const int b : blocked) {
    if (b >= 0 && static_cast<std::size_t>(b) < votes.size()) votes[static_cast<std::size_t>(b)] = 0.0;
  }
}

}  // namespace


WaypointNavigator::WaypointNavigator(const platform::ParamSet& params)
    : params_set_(params),
      params_(NavParams::from(params)),
      limit_(LimitCycleCheck::from(params)),
      perception_(std::make_unique<Perception>()) {
  configure(params);
}

WaypointNavigator::~WaypointNavigator() = default;

void WaypointNavigator::configure(const platform::ParamSet& params) {
  params_set_ = params;
  params_ = NavParams::from(params);
  terrain_params_ = params_;
  terrain_params_.step_m = std::min(params_.step_m, params.get("max_image_step_m"));
  const LimitCycleCheck limit = LimitCycleCheck::from(params);
  if (limit.steps() != limit_.steps() || limit.min_progress_m() != limit_.min_progress_m()) {
    limit_ = limit;
  }
  auto vp = ObstacleVoteParams::from(params);
  vote_params_ = vp ? std::optional<ObstacleVoteParams>(*vp) : std::nullopt;
  auto gp = GestaltParams::from(params);
  if (!gp) {
    gestalt_params_.reset();
    gestalt_.reset();
  } else {
    const bool same_geometry = gestalt_params_ && gestalt_params_->cell_m == gp->cell_m &&
                               gestalt_params_->grid_size_m == gp->grid_size_m;
    gestalt_params_ = *gp;
    if (!same_geometry || !gestalt_) {
      auto m = GestaltMap::create(*gp);
      gestalt_ = m ? std::optional<GestaltMap>(*std::move(m)) : std::nullopt;
    }
  }
  perception_->pairs.clear();  // stereo parameters or camera geometry may have changed
}

void WaypointNavigator::begin(const kernel::GoToWaypointCmd& /*goal*/) {
  limit_.reset();
  limit_turns_done_ = 0;
}

std::optional<kernel::Primitive> WaypointNavigator::limit_cycle_turn() {
  if (limit_turns_done_ >= static_cast<int>(params_set_.get("nav.limit_cycle_turns"))) return std::nullopt;
  ++limit_turns_done_;
  ++stats_.limit_cycle_turns;
  limit_.reset();
  const double sign = limit_turns_done_ % 2 == 1 ? 1.0 : -1.0;  // left, then right, ...
  const double turn_rad =
      math::wrap_pi(sign * limit_turns_done_ * math::deg_to_rad(params_set_.get("nav.limit_cycle_turn_deg")));
  return kernel::Primitive::turn(turn_rad);
}

TerrainUpdate WaypointNavigator::last_update() const noexcept {
  const Perception& per = *perception_;
  return TerrainUpdate{per.X_SR, per.points_S, per.fov_S};
}

platform::PlanResult WaypointNavigator::plan(const platform::PlanRequest& request,
                                             std::span<const platform::StereoPairView> images,
                                             std::span<const int> blocked) {
  using platform::PlanVerdict;
  drawing_ = platform::PlanDrawing{};
  if (kernel::traits(request.mode).terrain_assessment) return plan_terrain(request, images, blocked);
  snapshot_ = kernel::GoodnessMap{};
  platform::PlanResult out;
  const Point2 goal{request.goal_x_m, request.goal_y_m};
  if (const auto verdict = arrived_or_stuck(request, goal, limit_)) {
    out.verdict = *verdict;
    return out;
  }
  std::vector<double> votes(static_cast<std::size_t>(candidate_count(params_)), 1.0);
  block_vetoed(votes, blocked);
  const auto choice = select_path(PathQuery{request.pose, goal, params_}, votes);
  if (!choice || choice->no_path) {
    out.verdict = PlanVerdict::no_path;
    return out;
  }
  out.verdict = PlanVerdict::propose;
  out.primitive = choice->primitive;
  out.candidate = choice->candidate;
  return out;
}

void WaypointNavigator::note_stop(const kernel::Pose2& pose) {
  const math::Vec2 p(pose.x_m, pose.y_m);
  if (!p.allFinite()) return;
  if (stops_S_.empty() || (stops_S_.back() - p).norm() > 1e-6) stops_S_.push_back(p);
  last_heading_rad_ = pose.heading_rad;
  const double keep = gestalt_params_ ? gestalt_params_->map_radius_m + 2.0 : 7.0;
  std::erase_if(stops_S_, [&](const math::Vec2& q) { return (q - p).norm() > keep; });
  if (stops_S_.size() > kMaxStops) stops_S_.erase(stops_S_.begin());
}

kernel::GoodnessMap WaypointNavigator::driven_over(kernel::GoodnessMap map) const {
  if (!vote_params_ || map.rows == 0 || map.cols == 0 || stops_S_.empty()) return map;
  const kernel::Limits& limits = vote_params_->limits;
  const auto g = static_cast<std::uint8_t>(limits.goodness_threshold);
  const double reach = limits.map_path_radius_m + 0.5 * std::numbers::sqrt2 * map.cell_m;  // + half a cell diagonal
  // The rover's own footprint at its latest stop (wheelbase 1.25 m × track 1 m, paper §1): the
  // ground it stands on now.
  fill_footprint(map, stops_S_.back(), last_heading_rad_, g);
  for (std::size_t i = 0; i < stops_S_.size(); ++i) {
    const math::Vec2 a = stops_S_[i];
    const math::Vec2 b = i + 1 < stops_S_.size() ? stops_S_[i + 1] : a;
    const math::Vec2 d = b - a;
    const kernel::Pose2 start{a.x(), a.y(), std::atan2(d.y(), d.x())};
    // Consecutive stops farther apart than two steps are not one driven segment (a stop was
    // dropped): only the stops themselves count then.
    const bool segment = d.norm() <= 2.0 * std::max(terrain_params_.step_m, params_.backup_m) + 0.1;
    const kernel::Primitive p = kernel::Primitive::arc(0.0, segment ? d.norm() : 0.0);
    fill_touched(map, kernel::swept_path(start, p), a, segment ? b : a, reach, g);
  }
  return map;
}

bool WaypointNavigator::assess(std::span<const platform::StereoPairView> images) {
  if (!gestalt_) return false;
  Perception& per = *perception_;
  bool any = false;
  for (const platform::StereoPairView& view : images) {
    const Clock::time_point t0 = Clock::now();
    const double pan = view.acquired.mast ? view.acquired.mast->pan_rad : 0.0;
    const double tilt = view.acquired.mast ? view.acquired.mast->tilt_rad : 0.0;
    auto it = std::find_if(per.pairs.begin(), per.pairs.end(), [&](const CameraPair& p) {
      return p.camera == view.camera && p.width == view.left.width && p.pan_rad == pan && p.tilt_rad == tilt;
    });
    if (it == per.pairs.end()) {
      per.pairs.push_back(make_camera_pair(view, params_set_, gestalt_params_->map_radius_m));
      it = per.pairs.end() - 1;
    }
    if (!it->stereo || !it->stereo->run(view.left, view.right, per.result)) {
      ++stats_.stereo_failures;
      continue;
    }
    // Only points within nav.assess_max_range_m of the left camera reach GESTALT: farther, the
    // correlation of the simulated HAZCAM pair is not reliable (autonomy/README.md, measured).
    const auto& linear = it->stereo->linear_pair();
    gated_points(per.result, linear ? linear->left.c : math::Vec3::Zero(), it->gate_m, per.points_R);
    ++stats_.pairs_processed;
    stats_.points += static_cast<std::uint64_t>(per.result.valid_count);  // all valid stereo points
    stats_.stereo_wall_s += seconds_since(t0);

    const Clock::time_point t1 = Clock::now();
    per.X_SR = acquisition_pose(view.acquired);
    const math::Pose3& X_SR = per.X_SR;
    to_site_frame(X_SR, per.points_R, per.points_S);
    per.fov_S.clear();
    if (it->sector) {
      const math::Vec3 apex_S = X_SR * math::Vec3(it->apex_R.x(), it->apex_R.y(), 0.0);
      per.fov_S = sector_polygon(math::Vec2(apex_S.x(), apex_S.y()), view.acquired.pose.heading_rad + it->heading_R,
                                 it->half_angle, it->r_min, it->r_max);
    }
    const auto updated = gestalt_->update(TerrainUpdate{X_SR, per.points_S, per.fov_S});
    stats_.gestalt_wall_s += seconds_since(t1);
    if (updated) {
      ++stats_.assessments;
      any = true;
    }
  }
  return any;
}

platform::PlanResult WaypointNavigator::plan_terrain(const platform::PlanRequest& request,
                                                     std::span<const platform::StereoPairView> images,
                                                     std::span<const int> blocked) {
  using platform::PlanVerdict;
  platform::PlanResult out;
  snapshot_ = kernel::GoodnessMap{};
  const Point2 goal{request.goal_x_m, request.goal_y_m};
  // A guarded (directed) step has no goal of its own to reach or to make progress to.
  std::optional<kernel::Primitive> forced_turn;
  if (const auto verdict = request.directed ? std::optional<PlanVerdict>{} : arrived_or_stuck(request, goal, limit_)) {
    // The limit-cycle check (paper §5) either ends the command or forces a turn in place to a
    // new heading, from which a better path may be found: nav.limit_cycle_turns per command.
    if (*verdict == PlanVerdict::no_progress) forced_turn = limit_cycle_turn();
    if (!forced_turn) {
      out.verdict = *verdict;
      return out;
    }
  }
  if (!gestalt_ || !vote_params_) {
    ++stats_.no_path_steps;
    out.verdict = PlanVerdict::no_path;  // inconsistent GESTALT parameters: nothing to vote with
    return out;
  }
  if (request.attempt == 0) {
    note_stop(request.pose);
    if (!images.empty()) {
      (void)assess(images);
    } else if (!request.directed) {
      // No pairs for a first plan: the previous step proved every path safe (assess_next false).
      gestalt_->move_to(math::Vec3(request.pose.x_m, request.pose.y_m, 0.0));
      gestalt_->note_skipped_assessment();
      ++stats_.skipped_assessments;
    }
  }
  const Clock::time_point t0 = Clock::now();
  snapshot_ = driven_over(gestalt_->snapshot());
  if (request.directed) {
    // Guarded motion: the ground's own primitive, with the map; the kernel decides.
    ++stats_.guarded_checks;
    out.verdict = PlanVerdict::propose;
    out.primitive = *request.directed;
    out.candidate = -1;
    out.map = snapshot_;
    drawing_.pose = request.pose;
    drawing_.candidates = {platform::CandidateVote{.primitive = *request.directed}};
    drawing_.chosen = 0;
    drawing_.directed = true;
    stats_.path_selection_wall_s += seconds_since(t0);
    return out;
  }
  ++stats_.terrain_steps;
  if (forced_turn) {
    // Imaged and assessed like any step; the kernel's gate checks the turn against this map.
    out.verdict = PlanVerdict::propose;
    out.primitive = *forced_turn;
    out.candidate = -1;
    out.map = snapshot_;
    stats_.path_selection_wall_s += seconds_since(t0);
    return out;
  }
  auto votes = obstacle_votes(snapshot_, request.pose, terrain_params_, *vote_params_);
  if (!votes) {
    ++stats_.no_path_steps;
    out.verdict = PlanVerdict::no_path;
    stats_.path_selection_wall_s += seconds_since(t0);
    return out;
  }
  const std::vector<double> map_votes = votes->votes;
  block_vetoed(votes->votes, blocked);
  const auto choice = select_path(PathQuery{request.pose, goal, terrain_params_}, votes->votes);
  drawing_ = drawing_of(request.pose, terrain_params_, map_votes, votes->votes, blocked, choice ? &*choice : nullptr);
  if (!choice || choice->no_path) {
    ++stats_.no_path_steps;
    out.verdict = PlanVerdict::no_path;
    stats_.path_selection_wall_s += seconds_since(t0);
    return out;
  }
  out.verdict = PlanVerdict::propose;
  out.primitive = choice->primitive;
  out.candidate = choice->candidate;
  out.map = snapshot_;
  // The skip test for the next step: the same map, from where this step ends.
  const kernel::Pose2 next = pose_after(request.pose, choice->primitive);
  if (!goal_reached(next, goal, request.tolerance_m)) {
    const auto ahead = obstacle_votes(snapshot_, next, terrain_params_, *vote_params_);
    out.assess_next = !(ahead && proves_all_safe(*ahead, terrain_params_, *vote_params_));
  }
  stats_.path_selection_wall_s += seconds_since(t0);
  return out;
}

}  // namespace mer::autonomy
