// localizer_bench: time per filter update and accuracy of the localizer core on a
// synthetic drive (ray-cast 512-beam scans, drifting skid-steer odometry).
//   localizer_bench [--map FILE --waypoints "x,y;x,y;..."] [--particles 500] [--beams 60]
//                   [--laps 2] [--seed 1] [--global [--max-particles 5000]]
//                   [--candidates N] [--min-ess F] [--trace SECONDS] [--json]
// FILE: "width height resolution origin_x origin_y\n" then width*height int8 cells
// (scripts/bench_localizer writes it from a map_server YAML). Without --map: a 12 x 10 m room.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "coverage_nav/localizer/localizer.hpp"
#include "coverage_nav/localizer/testing/synthetic.hpp"

using namespace coverage_nav::localizer;
using namespace coverage_nav::localizer::synthetic;

namespace {

struct Options {
  std::string map_file;
  std::string waypoints = "1.5,1.5;10,1.5;10,8;6,4.5;1.5,8";
  int particles = 500;
  int beams = 60;
  int laps = 2;
  int seed = 1;
  bool json = false;
  double trace = 0.0;        // > 0: print the belief every this many seconds
  bool global = false;       // start from a uniform spread (adaptive count up to max_particles)
  int max_particles = 5000;
  double min_ess = -1.0;     // < 0: the default min_effective_fraction
  int candidates = -1;       // < 0: the default recovery_candidates
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--json") o.json = true;
    else if (a == "--global") o.global = true;
    else if (a == "--trace" && has_value) o.trace = std::atof(argv[++i]);
    else if (a == "--max-particles" && has_value) o.max_particles = std::atoi(argv[++i]);
    else if (a == "--min-ess" && has_value) o.min_ess = std::atof(argv[++i]);
    else if (a == "--candidates" && has_value) o.candidates = std::atoi(argv[++i]);
    else if (a == "--map" && has_value) o.map_file = argv[++i];
    else if (a == "--waypoints" && has_value) o.waypoints = argv[++i];
    else if (a == "--particles" && has_value) o.particles = std::atoi(argv[++i]);
    else if (a == "--beams" && has_value) o.beams = std::atoi(argv[++i]);
    else if (a == "--laps" && has_value) o.laps = std::atoi(argv[++i]);
    else if (a == "--seed" && has_value) o.seed = std::atoi(argv[++i]);
    else return false;
  }
  return o.particles > 0 && o.beams > 0 && o.laps > 0;
}

bool readMap(const std::string& path, GridMap& map) {
  std::ifstream in(path, std::ios::binary);
  GridGeometry& g = map.geometry;
  if (!(in >> g.width >> g.height >> g.resolution >> g.origin_x >> g.origin_y)) return false;
  in.get();  // the newline before the cells
  map.occupancy.resize(static_cast<size_t>(g.width) * g.height);
  in.read(reinterpret_cast<char*>(map.occupancy.data()), map.occupancy.size());
  return static_cast<size_t>(in.gcount()) == map.occupancy.size();
}

std::vector<Pose2D> parseWaypoints(const std::string& text) {
  std::vector<Pose2D> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';')) {
    Pose2D p;
    if (std::sscanf(item.c_str(), "%lf,%lf", &p.x, &p.y) == 2) out.push_back(p);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) {
    std::fprintf(stderr, "usage: localizer_bench [--map FILE --waypoints \"x,y;...\"] "
                         "[--particles N] [--beams N] [--laps N] [--seed N] [--json]\n");
    return 2;
  }
  GridMap map = makeRoom(12.0, 10.0, 0.05);
  if (!opt.map_file.empty() && !readMap(opt.map_file, map)) {
    std::fprintf(stderr, "localizer_bench: cannot read map file %s\n", opt.map_file.c_str());
    return 1;
  }
  const std::vector<Pose2D> loop = parseWaypoints(opt.waypoints);
  if (loop.size() < 2) {
    std::fprintf(stderr, "localizer_bench: need at least two waypoints\n");
    return 2;
  }
  std::vector<Pose2D> route;
  for (int lap = 0; lap < opt.laps; ++lap) route.insert(route.end(), loop.begin(), loop.end());
  Drive drive;
  drive.truth = driveWaypoints(route, 1.0, 1.0, drive.dt);
  LocalizerParams params;
  if (opt.global) {
    params.filter.max_particles = opt.max_particles;
  } else {  // a fixed particle count, so the timing is for exactly that many
    params.filter.min_particles = params.filter.max_particles = opt.particles;
  }
  if (opt.min_ess >= 0.0) params.filter.min_effective_fraction = opt.min_ess;
  if (opt.candidates >= 0) params.recovery_candidates = opt.candidates;
  params.laser.max_beams = opt.beams;
  params.seed = opt.seed;
  Localizer loc(params);
  loc.setMap(map.geometry, map.occupancy);
  if (opt.global) loc.globalLocalization();
  else loc.setPose(drive.truth.front(), Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
  double next_trace = 0.0;
  const ScanObserver trace = [&](double t, const Pose2D& truth, const Localizer& l) {
    if (opt.trace <= 0.0 || t < next_trace) return;
    next_trace = t + opt.trace;
    const PoseEstimate& e = l.estimate();
    const ParticleFilter& f = l.filter();
    std::printf("t %6.1f truth %6.2f %6.2f %5.2f est %6.2f %6.2f %5.2f w %.2f n %4zu "
                "temp %.3f p_random %.3f\n", t, truth.x, truth.y, truth.yaw, e.mean.x, e.mean.y,
                e.mean.yaw, e.weight, f.particles().size(), f.lastTemperature(),
                f.recoveryProbability());
  };
  const DriveLog log = replayDrive(loc, map, drive, SensorSetup{}, opt.seed, trace);

  double settled = NAN;  // s after which the error stays within 0.25 m / 0.25 rad
  for (size_t i = log.t.size(); i-- > 0;) {
    if (!(log.pos_error[i] <= 0.25 && log.yaw_error[i] <= 0.25)) break;
    settled = log.t[i];
  }
  double sum_pos = 0, sum_yaw = 0, max_pos = 0;
  for (size_t i = 0; i < log.t.size(); ++i) {
    sum_pos += log.pos_error[i];
    sum_yaw += log.yaw_error[i];
    max_pos = std::max(max_pos, log.pos_error[i]);
  }
  const double n = static_cast<double>(log.t.size());
  if (opt.global) std::printf("global localization: settled after %.1f s\n", settled);
  std::printf("drive: %.0f s, %zu scans, %zu filter updates, %d particles, %d beams\n",
              log.t.back(), log.t.size(), log.update_ms.size(), opt.particles, opt.beams);
  std::printf("update: %.3f ms median\n", median(log.update_ms));
  std::printf("error: mean %.4f m, mean yaw %.3f deg, max %.4f m; odometry at the end %.3f m\n",
              sum_pos / n, sum_yaw / n * 180.0 / M_PI, max_pos, log.odom_error.back());
  char settled_text[32] = "null";  // JSON has no NaN: never settled
  if (std::isfinite(settled)) std::snprintf(settled_text, sizeof settled_text, "%.2f", settled);
  if (opt.json)
    std::printf("{\"update_ms\": %.4f, \"mean_error_m\": %.4f, \"mean_yaw_error_deg\": %.4f, "
                "\"max_error_m\": %.4f, \"final_odom_error_m\": %.4f, \"particles\": %d, "
                "\"beams\": %d, \"updates\": %zu, \"settled_s\": %s}\n",
                median(log.update_ms), sum_pos / n, sum_yaw / n * 180.0 / M_PI, max_pos,
                log.odom_error.back(), opt.particles, opt.beams, log.update_ms.size(),
                settled_text);
  return 0;
}
