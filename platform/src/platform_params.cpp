// The platform layer's parameters (registry.hpp): DRIVE, SAPP, NAV path selection and IMG,
// with the Spirit and Opportunity profiles after the paper's Table 3. Where Table 3 gives a fixed
// difference (grid size, stereo search range, autonav camera) the profile values differ;
// everything else is equal in both profiles, and says so in `rover params --profile`.
#include "platform_params.hpp"

namespace mer::platform {

namespace {

using kernel::ParamType;

constexpr ParamRow<ParamLayer::platform> row;

// clang-format off
// DRIVE — the only code that knows the mobility geometry (paper §4).
constexpr std::array kDriveParams = {
  row(ParamGroup::drive, "drive.steer_rate_dps", ParamType::real, "deg/s", {0.5, 60.0}, 8.0, 8.0, 8.0,
      "corner steering actuator speed the steering phase is planned with"),
  row(ParamGroup::drive, "drive.steer_tolerance_deg", ParamType::real, "deg", {0.05, 5.0}, 0.5, 0.5, 0.5,
      "steering is 'at the prescribed angle' within this (termination of the steering phase)"),
  row(ParamGroup::drive, "drive.turn_tolerance_deg", ParamType::real, "deg", {0.05, 10.0}, 0.5, 0.5, 0.5,
      "a turn in place ends when the gyro heading change is within this of the command"),
  row(ParamGroup::drive, "drive.wheel_dragging", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "drive on with a disabled drive motor, dragging that wheel (paper §6, Feb 2005 upgrade)"),
  row(ParamGroup::drive, "drive.disabled_wheel", ParamType::count, "-", {0.0, 6.0}, 0.0, 0.0, 0.0,
      "1..6 = wheel lf lm lr rf rm rr is disabled and dragged; 0 = none"),
};

// SAPP — pose at 8 Hz from wheel odometry and the IMU gyro heading.
constexpr std::array kSappParams = {
  row(ParamGroup::sapp, "sapp.gyro_heading", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "heading from the integrated IMU gyro (1) or from wheel odometry alone (0)"),
  row(ParamGroup::sapp, "sapp.imu_timeout_s", ParamType::real, "s", {0.1, 10.0}, 0.5, 0.5, 0.5,
      "no valid IMU sample for this long is an IMU loss: SAPP reports an error (SAPP)"),
};

// NAV — path selection (paper §5) and the terrain-assessment settings of Table 3.
constexpr std::array kNavParams = {
  row(ParamGroup::nav, "nav.arc_vote_sigma", ParamType::real, "curv-unit", {0.1, 50.0}, 3.2, 3.2, 3.2,
      "spread of the Gaussian waypoint vote over arcs (paper: nominally 3.2 curvature units)"),
  row(ParamGroup::nav, "nav.point_turn_sigma_deg", ParamType::real, "deg", {1.0, 360.0}, 97.0, 97.0, 97.0,
      "spread of the Gaussian waypoint vote over point turns (paper: nominally 97 degrees)"),
  row(ParamGroup::nav, "nav.arc_count", ParamType::count, "-", {3.0, 61.0}, 25.0, 25.0, 25.0,
      "candidate arcs, curvatures evenly spaced over [-1/r_min, 1/r_min] (odd: includes straight)"),
  row(ParamGroup::nav, "nav.point_turns", ParamType::count, "-", {0.0, 46.0}, 16.0, 16.0, 16.0,
      "candidate point turns enabled (Table 3: 0-46 on both rovers)"),
  row(ParamGroup::nav, "nav.step_m", ParamType::real, "m", {0.1, 20.0}, 1.0, 1.0, 1.0,
      "arc length of one path-selection step in a mode that does not image between steps"),
  row(ParamGroup::nav, "nav.limit_cycle_steps", ParamType::count, "-", {2.0, 100.0}, 8.0, 8.0, 8.0,
      "steps over which the limit-cycle check measures progress toward the goal"),
  row(ParamGroup::nav, "nav.limit_cycle_min_progress_m", ParamType::real, "m", {0.0, 50.0}, 0.5, 0.5, 0.5,
      "less progress than this over the window ends the command with NO_PROGRESS"),
  row(ParamGroup::nav, "nav.limit_cycle_turns", ParamType::count, "-", {0.0, 16.0}, 3.0, 3.0, 3.0,
      "limit-cycle turns per command (paper: the check may force a turn in place to get a new heading); once used up, NO_PROGRESS ends the command"),
  row(ParamGroup::nav, "nav.limit_cycle_turn_deg", ParamType::real, "deg", {5.0, 180.0}, 45.0, 45.0, 45.0,
      "the n-th limit-cycle turn of a command turns n times this, alternately left and right"),
  row(ParamGroup::nav, "nav.backup_m", ParamType::real, "m", {0.1, 5.0}, 1.0, 1.0, 1.0,
      "length of the K-turn back-up arc offered for goals inside the tightest turning circle"),
  row(ParamGroup::nav, "nav.grid_size_m", ParamType::real, "m", {4.0, 20.0}, 10.0, 10.0, 12.0,
      "goodness-map extent (Table 3: 10x10 m Spirit, 12x12 m Opportunity)"),
  row(ParamGroup::nav, "nav.grid_cell_m", ParamType::real, "m", {0.05, 1.0}, 0.2, 0.2, 0.2,
      "goodness-map cell size (Table 3: 0.2x0.2 m on both rovers)"),
  row(ParamGroup::nav, "nav.stereo_min_range_m", ParamType::real, "m", {0.1, 20.0}, 0.3, 0.3, 1.2,
      "near end of the stereo search range (Table 3: 0.3 m Spirit, 1.2 m Opportunity)"),
  row(ParamGroup::nav, "nav.stereo_max_range_m", ParamType::real, "m", {1.0, 50.0}, 5.0, 5.0, 10.0,
      "far end of the stereo search range (Table 3: 5 m Spirit, 10 m Opportunity)"),
  row(ParamGroup::nav, "nav.autonav_camera", ParamType::count, "-", {0.0, 1.0}, 0.0, 0.0, 1.0,
      "autonav camera pair: 0 = HAZCAM (Spirit), 1 = NAVCAM (Opportunity) (Table 3)"),
  // NAV — GESTALT terrain assessment and obstacle votes (paper §5 "Terrain Assessment", "Robust
  // Terrain Assessment"; autonomy/README.md "GESTALT" says what each does where the paper is
  // silent). The grid size and cell are nav.grid_* above; the rover disc is the
  // kernel's rover_disc_radius_m.
  row(ParamGroup::nav, "nav.web_disc_radius_m", ParamType::real, "m", {0.1, 1.3}, 0.5, 0.5, 0.5,
      "radius of the WEB-sized disc the Step filter takes max - min local elevation over"),
  row(ParamGroup::nav, "nav.step_min_m", ParamType::real, "m", {0.0, 1.0}, 0.10, 0.10, 0.10,
      "Step filter: steps up to this are perfect (goodness 255), linear to nav.step_max_m"),
  row(ParamGroup::nav, "nav.step_max_m", ParamType::real, "m", {0.02, 1.0}, 0.30, 0.30, 0.30,
      "Step filter: goodness 0 from this step, linear from nav.step_min_m: the gate's threshold (128) falls at 0.20 m, the paper's largest still-traversable step"),
  row(ParamGroup::nav, "nav.step_sigma_k", ParamType::real, "-", {0.0, 5.0}, 2.0, 2.0, 2.0,
      "Step filter: a cell's elevation is its mean + k sigma (max), mean - k sigma (min) (tall thin rocks)"),
  row(ParamGroup::nav, "nav.step_support_points", ParamType::count, "-", {1.0, 3.0}, 2.0, 2.0, 2.0,
      "Step filter: the cell's elevation is capped by its n-th highest (lowest) point, not its extreme, so one stray stereo point is no step (1 = the extremes)"),
  row(ParamGroup::nav, "nav.tilt_min_deg", ParamType::real, "deg", {0.0, 45.0}, 15.0, 15.0, 15.0,
      "Tilt filter: rover-disc plane tilts up to this are perfect (paper: design tilt < 15 deg)"),
  row(ParamGroup::nav, "nav.tilt_max_deg", ParamType::real, "deg", {1.0, 60.0}, 30.0, 30.0, 30.0,
      "Tilt filter: tilts from this are obstacles (paper: > 30 deg not recommended)"),
  row(ParamGroup::nav, "nav.rough_min_m", ParamType::real, "m", {0.0, 0.5}, 0.05, 0.05, 0.05,
      "Roughness filter: RMS plane residual (along the normal) up to this is perfect"),
  row(ParamGroup::nav, "nav.rough_max_m", ParamType::real, "m", {0.01, 1.0}, 0.15, 0.15, 0.15,
      "Roughness filter: residuals from this are obstacles"),
  row(ParamGroup::nav, "nav.cell_min_points", ParamType::count, "-", {1.0, 1000.0}, 3.0, 3.0, 3.0,
      "a cell with fewer XYZ points than this has no data"),
  row(ParamGroup::nav, "nav.disc_min_cells", ParamType::count, "-", {3.0, 500.0}, 12.0, 12.0, 12.0,
      "a rover disc with fewer cells of data is not assessed (partial discs at the FOV edge are)"),
  row(ParamGroup::nav, "nav.goodness_layers", ParamType::count, "-", {1.0, 7.0}, 7.0, 7.0, 7.0,
      "layered goodness maps kept: 7 = layers 0..6 (paper); 1 = layer 6 alone (no layering)"),
  row(ParamGroup::nav, "nav.fov_edge_m", ParamType::real, "m", {0.0, 2.0}, 0.4, 0.4, 0.4,
      "clipping: cells this close to the unseen keep the minimum of old and new goodness"),
  row(ParamGroup::nav, "nav.map_radius_m", ParamType::real, "m", {1.0, 10.0}, 5.0, 5.0, 5.0,
      "goodness information kept only within this radius of the rover (paper: 5 m)"),
  row(ParamGroup::nav, "nav.lookahead_m", ParamType::real, "m", {0.1, 10.0}, 3.0, 3.0, 3.0,
      "obstacle votes: path length evaluated per candidate (beyond the step: preference only)"),
  row(ParamGroup::nav, "nav.unknown_vote", ParamType::real, "-", {0.0, 1.0}, 0.5, 0.5, 0.5,
      "obstacle votes: an unknown cell beyond the step counts as this vote (under the step it blocks)"),
  row(ParamGroup::nav, "nav.obstacle_vote_min", ParamType::real, "-", {0.0, 1.0}, 0.25, 0.25, 0.25,
      "obstacle votes below this block the candidate; all blocked is NO_PATH"),
  row(ParamGroup::nav, "nav.assess_max_range_m", ParamType::real, "m", {0.3, 50.0}, 2.0, 2.0, 10.0,
      "stereo points farther than this from the left camera are not given to GESTALT (measured: the "
      "simulated 256x256 HAZCAM pair is reliable to about 2 m; autonomy/README.md)"),
};

// IMG — image acquisition: the processing resolution (Table 3: 256×256 on both rovers) and the
// buffer pool the images live in (paper §2: buffers are reserved and released, not copied).
// IMG sizes its pool once at start-up, so these are fixed for the sol.
constexpr std::array kImgParams = {
  fixed_for_sol(row(ParamGroup::img, "img.width_px", ParamType::count, "px", {16.0, 1024.0}, 256.0, 512.0, 256.0,
      "width of each acquired image, the detector read out binned; stereo box-downsamples it to 1024 / nav.stereo_downsample (Table 3: 256). Spirit 512: its fish-eye HAZCAM pairs, binned straight to 256, mismatch three times as often beyond 2 m (autonomy/README)")),
  fixed_for_sol(row(ParamGroup::img, "img.height_px", ParamType::count, "px", {16.0, 1024.0}, 256.0, 512.0, 256.0,
      "height of each acquired image (as img.width_px)")),
  fixed_for_sol(row(ParamGroup::img, "img.pool_buffers", ParamType::count, "-", {2.0, 32.0}, 8.0, 8.0, 8.0,
      "image buffers IMG reserves at start-up (two per stereo pair)")),
};
// clang-format on

}  // namespace

std::span<const ParamInfo> drive_params() noexcept { return kDriveParams; }
std::span<const ParamInfo> sapp_params() noexcept { return kSappParams; }
std::span<const ParamInfo> nav_params() noexcept { return kNavParams; }
std::span<const ParamInfo> img_params() noexcept { return kImgParams; }

}  // namespace mer::platform
