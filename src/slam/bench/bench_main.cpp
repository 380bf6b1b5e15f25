// slam_bench: time per update and accuracy of the SLAM core on a synthetic drive round the
// ring yard (360-beam ray-cast scans at 10 Hz, drifting skid-steer odometry).
//   slam_bench [--laps 2] [--seed 1] [--no-loop] [--json]
// Prints ms per keyframe update (median, p95, max), ms per scan, trajectory RMSE, loop
// closures and the map's precision against the true walls.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "coverage_nav/slam/testing/slam_drive.hpp"

using namespace coverage_nav::slam;
using namespace coverage_nav::slam::testing;

int main(int argc, char** argv) {
  DriveSetup setup;
  bool json = false, loop = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--json") json = true;
    else if (a == "--no-loop") loop = false;
    else if (a == "--laps" && has_value) setup.laps = std::atoi(argv[++i]);
    else if (a == "--seed" && has_value) setup.seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: slam_bench [--laps N] [--seed N] [--no-loop] [--json]\n");
      return 2;
    }
  }
  if (setup.laps < 1) {
    std::fprintf(stderr, "slam_bench: --laps must be >= 1\n");
    return 2;
  }
  const GridMap world = makeRingYard(0.05);
  SlamParams params;
  params.initial_pose = ringYardLoop().front();
  params.loop.enabled = loop;
  Slam slam(params);
  const DriveReport drive = runDrive(slam, world, ringYardLoop(), setup);
  const double rmse = trajectoryRmse(slam.trajectory(), drive);
  const auto t0 = std::chrono::steady_clock::now();
  const OccupancyGridData grid = slam.occupancyGrid();
  const double map_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double precision = occupiedPrecision(grid, world, 1);
  const double med = quantile(drive.update_ms, 0.5), p95 = quantile(drive.update_ms, 0.95);
  const double max = quantile(drive.update_ms, 1.0), scan_med = quantile(drive.all_ms, 0.5);
  std::printf("drive: %d laps, %zu scans, %zu keyframes, %zu loop closures\n", setup.laps,
              drive.scans, drive.processed, slam.loopClosureCount());
  std::printf("keyframe update: %.2f ms median, %.2f ms p95, %.2f ms max; any scan %.3f ms median\n",
              med, p95, max, scan_med);
  std::printf("trajectory RMSE %.4f m (odometry alone ends %.3f m off); map %dx%d in %.1f ms, "
              "precision %.3f\n", rmse, drive.final_odom_error, grid.geometry.width,
              grid.geometry.height, map_ms, precision);
  if (json)
    std::printf("{\"update_ms_median\": %.4f, \"update_ms_p95\": %.4f, \"update_ms_max\": %.4f, "
                "\"scan_ms_median\": %.4f, \"keyframes\": %zu, \"scans\": %zu, "
                "\"loop_closures\": %zu, \"rmse_m\": %.4f, \"odom_final_error_m\": %.4f, "
                "\"map_ms\": %.2f, \"map_precision\": %.4f}\n",
                med, p95, max, scan_med, drive.processed, drive.scans, slam.loopClosureCount(),
                rmse, drive.final_odom_error, map_ms, precision);
  return 0;
}
