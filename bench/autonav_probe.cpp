// autonav_probe — one Spirit front-HAZCAM assessment taken apart, for tuning the perception
// chain: the pair rendered at the start of a 40 × 40 m VL-I field (Golombek–Rapp k = 0.07), the
// stereo points against the renderer's true range (height and disparity error by range, where in
// the image the bad matches sit, whether they are on rocks or rock edges), then GESTALT from the
// stereo points beside GESTALT from the true points of the same pixels (an ASCII map of each, the
// obstacle cells both find, the false and the missed ones, the cells whose elevation differs
// most). Prints; never fails; not a test.
//
//   build/default/bench/autonav_probe [SEED] [MAX_RANGE_M] [SIGMA_K] [STEP_MAX_M]
//   PROBE_PARAMS=nav.stereo_prefilter=1,nav.stereo_uniqueness_pct=10 …   registry overrides
//   PROBE_MODE=clean    render without sensor noise
//   PROBE_MODE=linear   render straight through the linearized (rectified) models, no rectification
//   PROBE_MODE=shift    the rectified eyes against those renders: the best sub-pixel shift per block
//   PROBE_ROCKS=1       print the rocks (x y diameter height) of the default drive's field for SEED
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mer/autonomy/gestalt.hpp"
#include "mer/autonomy/stereo.hpp"
#include "mer/platform/camera_model.hpp"
#include "mer/platform/camera_rig.hpp"
#include "mer/platform/math.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/renderer.hpp"
#include "mer/sim/scenario.hpp"
#include "mer/sim/terrain.hpp"
#include "mer/sim/world_index.hpp"

using namespace mer;
using math::Vec3;

int main(int argc, char** argv) {
  const unsigned seed = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 7U;
  const double max_range = argc > 2 ? std::atof(argv[2]) : 5.0;
  if (const char* rocks = std::getenv("PROBE_ROCKS")) {  // dump the default drive's rocks (x y d h)
    (void)rocks;
    auto sc = sim::default_scenario();
    if (!sc) return 1;
    sim::TerrainSpec ds = sc->terrain;
    ds.resolution_m = 0.1;
    ds.clear_zones.push_back(sim::ClearZone{sc->rover.x_m, sc->rover.y_m, 1.5});
    auto t = sim::generate_terrain(ds, seed);
    if (!t) return 1;
    for (const auto& rk : t->rocks()) std::printf("%.3f %.3f %.3f %.3f\n", rk.x_m, rk.y_m, rk.diameter_m, rk.height_m);
    return 0;
  }
  sim::TerrainSpec spec;
  spec.origin_x_m = -5.0;
  spec.origin_y_m = -20.0;
  spec.size_x_m = 40.0;
  spec.size_y_m = 40.0;
  spec.resolution_m = 0.1;
  spec.rocks = sim::GolombekRapp::from_k(0.07);
  spec.clear_zones.push_back(sim::ClearZone{0.0, 0.0, 1.3});
  if (std::getenv("PROBE_FIELD") != nullptr) {  // the default drive's field for SEED
    auto sc = sim::default_scenario();
    if (!sc) return 1;
    spec = sc->terrain;
    spec.resolution_m = 0.1;
    spec.clear_zones.push_back(sim::ClearZone{sc->rover.x_m, sc->rover.y_m, 1.5});
  }
  auto terrain = sim::generate_terrain(spec, seed);
  if (!terrain) return 1;
  const sim::WorldIndex world(*terrain);
  sim::RenderSettings rs;
  const char* mode = std::getenv("PROBE_MODE");  // "clean": no noise; "linear": render through the rectified models
  const std::string m = mode ? mode : "";
  if (m == "clean") rs.noise = false;
  sim::Renderer renderer(world, seed, rs);
  auto params = platform::ParamSet::for_profile(platform::Profile::spirit);
  if (const char* env = std::getenv("PROBE_PARAMS")) {  // name=value,name=value
    std::string all = env;
    std::size_t at = 0;
    while (at < all.size()) {
      const std::size_t end = std::min(all.find(',', at), all.size());
      const std::string kv = all.substr(at, end - at);
      const std::size_t eq = kv.find('=');
      if (eq != std::string::npos && params.set(kv.substr(0, eq), std::atof(kv.c_str() + eq + 1))) {
        std::printf("bad param %s\n", kv.c_str());
      }
      at = end + 1;
    }
  }
  auto gp = autonomy::GestaltParams::from(params);
  if (!gp) return 1;
  if (argc > 3) gp->step_sigma_k = std::atof(argv[3]);
  if (argc > 4) gp->step_max_m = std::atof(argv[4]);
  const auto rig = platform::rover_stereo_rig(platform::CameraId::front_hazcam, params);
  const int ss = std::getenv("PROBE_SS") ? std::atoi(std::getenv("PROBE_SS")) : 1;  // render ss× finer, box down
  const auto left = platform::downsample(rig->left, 4 / ss);
  const auto right = platform::downsample(rig->right, 4 / ss);
  math::Pose3 X_WR = math::Pose3::Identity();
  const double px = std::getenv("PROBE_X") ? std::atof(std::getenv("PROBE_X")) : 0.0;  // the rover's place
  const double py = std::getenv("PROBE_Y") ? std::atof(std::getenv("PROBE_Y")) : 0.0;
  X_WR.translation() = Vec3(px, py, terrain->height_at(px, py));
  const auto scene = sim::rover_scene_at_rest(X_WR);
  const Vec3 sun = sim::sun_direction_W(11.0);
  sim::RenderedImage il, ir;
  (void)renderer.render(*left, scene, sun, 1, il);
  (void)renderer.render(*right, scene, sun, 2, ir);
  autonomy::StereoParams sp = autonomy::StereoParams::from(params);
  sp.downsample = ss;
  autonomy::StereoSetup setup;
  setup.cameras = autonomy::StereoCameras{*left, *right};
  setup.fixed_mask = platform::fixed_vehicle_mask(platform::CameraId::front_hazcam, left->width_px / ss, left->height_px / ss);
  auto pipe = autonomy::StereoPipeline::create(sp, std::move(setup));
  if (!pipe) { std::printf("pipeline: %s\n", pipe.error().message.c_str()); return 1; }
  if (m == "shift") {
    // The rectified eyes against renders straight through the linearized models: the best
    // vertical and horizontal sub-pixel shift per 32x32 block (SAD over shifts of 0.25 px).
    auto r0 = pipe->run(il.image.view(), ir.image.view());
    const auto& lp = *pipe->linear_pair();
    for (int eye = 0; eye < 2; ++eye) {
      const auto model = platform::as_model(eye == 0 ? lp.left : lp.right, lp.width_px, lp.height_px);
      sim::RenderSettings c2 = rs;
      c2.noise = false;
      sim::Renderer rr(world, seed, c2);
      sim::RenderedImage direct;
      (void)rr.render(model, scene, sun, 0, direct);
      const auto& rect_img = eye == 0 ? r0->rectified_left : r0->rectified_right;
      std::printf("eye %d (rectified %dx%d): block (dx, dy) of the best match\n", eye, rect_img.width(), rect_img.height());
      for (int by = 0; by < 8; ++by) {
        std::string line;
        for (int bx = 0; bx < 8; ++bx) {
          double best = 1e18; double bdx = 0, bdy = 0;
          for (double dy = -2.0; dy <= 2.0; dy += 0.25) {
            for (double dx = -2.0; dx <= 2.0; dx += 0.25) {
              double sad = 0; int n = 0;
              double ma = 0, mb = 0; int nm = 0;
              for (int pass = 0; pass < 2; ++pass) {
              if (pass == 1) { ma /= std::max(1, nm); mb /= std::max(1, nm); sad = 0; n = 0; }
              for (int y = by * 32 + 3; y < by * 32 + 29; ++y) {
                for (int x = bx * 32 + 3; x < bx * 32 + 29; ++x) {
                  const double sx = x + dx, sy = y + dy;
                  const int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
                  if (x0 < 0 || y0 < 0 || x0 + 1 >= direct.image.width() || y0 + 1 >= direct.image.height()) continue;
                  const double fx = sx - x0, fy = sy - y0;
                  const auto at = [&](int xx, int yy) { return static_cast<double>(direct.image.at(xx, yy)); };
                  const double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
                  const double r = static_cast<double>(rect_img.at(x, y));
                  if (r == 0.0 || sim::is_rover(direct.surface[direct.pixel(x, y)]) || direct.surface[direct.pixel(x, y)] == sim::Surface::sky) continue;
                  if (pass == 0) { ma += v; mb += r; ++nm; } else { sad += std::fabs((v - ma) - (r - mb)); ++n; }
                }
              }
              }
              if (n > 200 && sad / n < best) { best = sad / n; bdx = dx; bdy = dy; }
            }
          }
          char buf[32];
          if (best > 1e17) std::snprintf(buf, sizeof buf, "      --      "); else std::snprintf(buf, sizeof buf, " %+.2f,%+.2f/%2.0f", bdx, bdy, best);
          line += buf;
        }
        std::printf("  %s\n", line.c_str());
      }
    }
    return 0;
  }
  if (m == "linear") {
    const auto& lp = *pipe->linear_pair();
    const auto rl = platform::as_model(lp.left, lp.width_px, lp.height_px);
    const auto rr = platform::as_model(lp.right, lp.width_px, lp.height_px);
    (void)renderer.render(rl, scene, sun, 1, il);
    (void)renderer.render(rr, scene, sun, 2, ir);
    autonomy::StereoParams sp2 = sp;
    sp2.rectify = false;
    autonomy::StereoSetup setup2;
    setup2.cameras = autonomy::StereoCameras{rl, rr};
    auto pipe2 = autonomy::StereoPipeline::create(sp2, std::move(setup2));
    if (!pipe2) { std::printf("linear pipeline: %s\n", pipe2.error().message.c_str()); return 1; }
    pipe = std::move(pipe2);
  }
  auto res = pipe->run(il.image.view(), ir.image.view());
  if (!res) { std::printf("stereo: %s\n", res.error().message.c_str()); return 1; }
  const auto& pair = *pipe->linear_pair();
  const auto rect = platform::as_model(pair.left, pair.width_px, pair.height_px);
  sim::RenderSettings clean = renderer.settings();
  clean.noise = false;
  sim::Renderer truth_r(world, seed, clean);
  sim::RenderedImage truth;
  (void)truth_r.render(rect, scene, sun, 0, truth);
  const Vec3 cam = pair.left.c;
  std::vector<Vec3> pts, tpts;
  // z error percentiles per range bin
  std::vector<std::vector<double>> dz(12);
  std::vector<std::vector<double>> dd(12);
  int on_rover = 0;
  for (int y = 0; y < res->height; ++y) {
    for (int x = 0; x < res->width; ++x) {
      const std::size_t i = res->pixel(x, y);
      if (!res->valid(i)) continue;
      const auto& q = res->xyz_R[i];
      const Vec3 p(q[0], q[1], q[2]);
      const double r = (p - cam).norm();
      if (r > max_range) continue;
      if (truth.surface[i] == sim::Surface::sky) continue;
      if (sim::is_rover(truth.surface[i])) ++on_rover;
      const auto ray = platform::unproject(rect, math::Vec2(x, y));
      const Vec3 t = ray->origin + static_cast<double>(truth.range_m[i]) * ray->direction;
      pts.push_back(p);
      tpts.push_back(t);
      const auto bin = static_cast<std::size_t>(std::min(11.0, 2.0 * r));
      dz[bin].push_back(p.z() - t.z());
      const double depth = static_cast<double>(truth.range_m[i]) * ray->direction.dot(pair.left.a);
      dd[bin].push_back(static_cast<double>(res->disparity[i]) - pair.focal_px * pair.baseline_m / depth);
    }
  }
  for (const auto& rk : terrain->rocks()) {
    if (rk.x_m - px > -1.0 && rk.x_m - px < 6.0 && std::fabs(rk.y_m - py) < 5.0 && rk.height_m > 0.08)
      std::printf("  rock at (%.2f, %.2f) d %.2f h %.2f\n", rk.x_m, rk.y_m, rk.diameter_m, rk.height_m);
  }
  std::printf("seed %u: %zu points within %.1f m (%d on the rover)\n", seed, pts.size(), max_range, on_rover);
  for (std::size_t b = 0; b < dz.size(); ++b) {
    auto& v = dz[b];
    if (v.size() < 20) continue;
    std::sort(v.begin(), v.end());
    const auto pc = [&](double f) { return v[static_cast<std::size_t>(f * static_cast<double>(v.size() - 1))]; };
    std::printf("  range %.1f-%.1f m: %6zu pts  dz p1 %+.3f p10 %+.3f p50 %+.3f p90 %+.3f p99 %+.3f\n", 0.5 * static_cast<double>(b),
                0.5 * static_cast<double>(b) + 0.5, v.size(), pc(0.01), pc(0.1), pc(0.5), pc(0.9), pc(0.99));
  }
  for (std::size_t b = 0; b < dd.size(); ++b) {
    auto& v = dd[b];
    if (v.size() < 20) continue;
    std::sort(v.begin(), v.end());
    const auto pc = [&](double f) { return v[static_cast<std::size_t>(f * static_cast<double>(v.size() - 1))]; };
    std::printf("  range %.1f m: disparity error px p1 %+.2f p10 %+.2f p50 %+.2f p90 %+.2f p99 %+.2f\n",
                0.5 * static_cast<double>(b), pc(0.01), pc(0.1), pc(0.5), pc(0.9), pc(0.99));
  }
  {
    // Where the large disparity errors sit in the image (8x8-pixel blocks: '#' > 3 bad pixels,
    // '+' some, '.' valid and fine, ' ' nothing valid).
    std::vector<int> bad(32 * 32, 0), good(32 * 32, 0);
    int bad_total = 0, bad_rock = 0, bad_edge = 0;
    for (int y = 0; y < res->height; ++y) {
      for (int x = 0; x < res->width; ++x) {
        const std::size_t i = res->pixel(x, y);
        if (!res->valid(i) || truth.surface[i] == sim::Surface::sky) continue;
        const auto ray = platform::unproject(rect, math::Vec2(x, y));
        const double depth = static_cast<double>(truth.range_m[i]) * ray->direction.dot(pair.left.a);
        const double e = static_cast<double>(res->disparity[i]) - pair.focal_px * pair.baseline_m / depth;
        const auto b = static_cast<std::size_t>((y / 8) * 32 + (x / 8));
        if (std::fabs(e) > 1.5) {
          ++bad[b];
          ++bad_total;
          if (truth.surface[i] == sim::Surface::rock) ++bad_rock;
          // near a range discontinuity (a rock edge) within 4 px in the row?
          bool edge = false;
          for (int dx = -4; dx <= 4 && !edge; ++dx) {
            const int xx = std::clamp(x + dx, 0, res->width - 1);
            const std::size_t j = res->pixel(xx, y);
            if (truth.surface[j] != truth.surface[i] || std::fabs(truth.range_m[j] - truth.range_m[i]) > 0.1F * truth.range_m[i]) edge = true;
          }
          if (edge) ++bad_edge;
        } else {
          ++good[b];
        }
      }
    }
    std::printf("  bad pixels (>1.5 px): %d, on rocks %d, within 4 px of a range edge %d\n", bad_total, bad_rock, bad_edge);
    for (int by = 0; by < 32; ++by) {
      std::string line;
      for (int bx = 0; bx < 32; ++bx) {
        const auto b = static_cast<std::size_t>(by * 32 + bx);
        line += bad[b] > 3 ? '#' : bad[b] > 0 ? '+' : good[b] > 0 ? '.' : ' ';
      }
      std::printf("  [%s]\n", line.c_str());
    }
  }
  std::printf("  focal %.1f px, baseline %.3f m\n", pair.focal_px, pair.baseline_m);
  const auto show = [&](const std::vector<Vec3>& p, const char* title) {
    auto map = autonomy::GestaltMap::create(*gp);
    (void)map->update(autonomy::TerrainUpdate{math::Pose3::Identity(), p, {}});
    std::printf("%s (rows: y from +5 to -5, cols: x from -5 to +5; . good, s/t/r obstacle-ish <128 by reason, "
                "digits goodness/26, space unknown)\n", title);
    const int n = map->side();
    int obstacles = 0;
    for (int row = n - 1; row >= 0; --row) {
      std::string line;
      for (int col = 0; col < n; ++col) {
        if (!map->known(row, col)) { line += ' '; continue; }
        const int g = map->goodness(row, col);
        const auto why = map->reason(row, col);
        if (g < 128) {
          ++obstacles;
          line += why == autonomy::Reason::step ? 's' : why == autonomy::Reason::tilt ? 't' : why == autonomy::Reason::rough ? 'r' : '?';
        } else {
          line += g >= 255 ? '.' : static_cast<char>('0' + g / 26);
        }
      }
      std::printf("  |%s|\n", line.c_str());
    }
    std::printf("  %d cells below 128\n", obstacles);
    return map;
  };
  auto ms = show(pts, "stereo");
  auto mt = show(tpts, "truth");
  // The worst disagreements: cells that stereo calls step obstacles and truth does not.
  const int n = ms->side();
  int shown = 0;
  int false_obst = 0, missed = 0, both = 0;
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      if (!ms->known(row, col) || !mt->known(row, col)) continue;
      const bool so = ms->goodness(row, col) < 128, to = mt->goodness(row, col) < 128;
      false_obst += so && !to; missed += !so && to; both += so && to;
    }
  }
  {
    struct Bad { double d; int r, c; };
    std::vector<Bad> bad;
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < n; ++col) {
        const auto a = ms->cell_stats(row, col);
        const auto b = mt->cell_stats(row, col);
        if (a.points < 3 || b.points < 3) continue;
        const double ha = std::min(a.mean_z_m + 2 * a.sigma_m, a.max_z_m), hb = std::min(b.mean_z_m + 2 * b.sigma_m, b.max_z_m);
        bad.push_back({ha - hb, row, col});
      }
    }
    std::sort(bad.begin(), bad.end(), [](const Bad& x, const Bad& y) { return std::fabs(x.d) > std::fabs(y.d); });
    for (std::size_t k = 0; k < std::min<std::size_t>(8, bad.size()); ++k) {
      const auto a = ms->cell_stats(bad[k].r, bad[k].c);
      const auto b = mt->cell_stats(bad[k].r, bad[k].c);
      const auto cc = ms->cell_centre(bad[k].r, bad[k].c);
      std::printf("  cell (%.1f, %.1f) hi diff %+.3f: stereo n %d mean %.3f sd %.3f max %.3f | truth n %d mean %.3f sd %.3f max %.3f\n", cc.x(), cc.y(), bad[k].d,
                  a.points, a.mean_z_m, a.sigma_m, a.max_z_m, b.points, b.mean_z_m, b.sigma_m, b.max_z_m);
    }
  }
  std::printf("SUMMARY seed %u range %.1f: obstacles both %d, false %d, missed %d\n", seed, max_range, both, false_obst, missed);
  for (int row = 0; row < n && shown < 12; ++row) {
    for (int col = 0; col < n && shown < 12; ++col) {
      const auto a = ms->assessment(row, col);
      const auto b = mt->assessment(row, col);
      if (!a.assessed || !b.assessed) continue;
      if (a.goodness < 128 && b.goodness >= 128) {
        const auto cs = ms->cell_stats(row, col);
        const auto ct = mt->cell_stats(row, col);
        const auto c = ms->cell_centre(row, col);
        std::printf("  false at (%.1f, %.1f): step %.3f vs %.3f  rough %.3f vs %.3f  cell n %d/%d mean %.3f/%.3f sigma %.3f/%.3f max %.3f/%.3f\n",
                    c.x(), c.y(), a.step_m, b.step_m, a.rough_m, b.rough_m, cs.points, ct.points, cs.mean_z_m,
                    ct.mean_z_m, cs.sigma_m, ct.sigma_m, cs.max_z_m, ct.max_z_m);
        ++shown;
      }
    }
  }
  return 0;
}
