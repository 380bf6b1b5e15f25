// Per-cloud latency of the perception pipeline, as the nodes run it: PointCloud2 (ouster-ros
// layout) read, filtered, binned into a scan and written back; then the virtual boundary
// on that scan. Prints medians in ms; with --json one JSON object on the last line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "coverage_nav/cloud_filter.h"
#include "coverage_nav/cloud_io.h"
#include "coverage_nav/scan_binner.h"
#include "coverage_nav/synthetic_lidar.h"
#include "coverage_nav/virtual_boundary.h"

using namespace coverage_nav;
using Clock = std::chrono::steady_clock;

namespace {

// The ouster-ros point layout: x y z (pad) intensity t reflectivity ring ambient range.
sensor_msgs::PointCloud2 ousterMessage(const Cloud& cloud) {
  sensor_msgs::PointCloud2 msg;
  msg.header.frame_id = "os_sensor";
  msg.height = cloud.height;
  msg.width = cloud.width;
  struct F { const char* name; uint32_t off; uint8_t type; };
  using PF = sensor_msgs::PointField;
  const F fields[] = {{"x", 0, PF::FLOAT32}, {"y", 4, PF::FLOAT32}, {"z", 8, PF::FLOAT32},
                      {"intensity", 16, PF::FLOAT32}, {"t", 20, PF::UINT32}, {"reflectivity", 24, PF::UINT16},
                      {"ring", 26, PF::UINT16}, {"ambient", 28, PF::UINT16}, {"range", 32, PF::UINT32}};
  for (const auto& f : fields) {
    PF pf;
    pf.name = f.name;
    pf.offset = f.off;
    pf.datatype = f.type;
    pf.count = 1;
    msg.fields.push_back(pf);
  }
  msg.point_step = 48;
  msg.row_step = 48 * msg.width;
  msg.data.assign(static_cast<std::size_t>(msg.row_step) * msg.height, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& q = cloud.points[i];
    uint8_t* p = &msg.data[48 * i];
    const bool ret = std::isfinite(q.x);
    const float xyz[3] = {ret ? q.x : 0.f, ret ? q.y : 0.f, ret ? q.z : 0.f};
    const uint32_t range_mm = ret ? static_cast<uint32_t>(1000.f * std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z)) : 0;
    std::memcpy(p, xyz, 12);
    std::memcpy(p + 32, &range_mm, 4);
  }
  return msg;
}

// CPU time of this thread (ms): unlike wall time, not inflated when a loaded machine
// preempts the benchmark.
double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct FilterResult {
  double ms = 0.0, cpu_ms = 0.0;
  std::vector<float> ranges;
  ScanParams scan;
};

FilterResult benchFilter(int channels, int columns, int iterations) {
  synthetic::Scan scan = synthetic::render(synthetic::defaultScene(channels, columns));
  const sensor_msgs::PointCloud2 msg = ousterMessage(scan.cloud);
  Eigen::Isometry3f mount = Eigen::Isometry3f::Identity();
  mount.translation().z() = 0.5f;
  CloudFilter filter;
  FilterResult res;
  Cloud cloud, obstacles, flat;
  sensor_msgs::PointCloud2 out2d, out3d;
  std::string why;
  std::vector<double> times, cpu;
  for (int it = 0; it < iterations + 5; ++it) {  // 5 warm-up runs fill the reused buffers
    const double c0 = threadCpuMs();
    const auto t0 = Clock::now();
    readCloud(msg, cloud, why);
    filter.filter(cloud, mount, obstacles, flat);
    binScan(filter.band(), res.scan, res.ranges);
    writeCloud(flat, msg.header, out2d);
    writeCloud(obstacles, msg.header, out3d);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (it >= 5) {
      times.push_back(ms);
      cpu.push_back(threadCpuMs() - c0);
    }
  }
  res.ms = median(times);
  res.cpu_ms = median(cpu);
  return res;
}

double benchBoundary(const FilterResult& f, int iterations) {
  VirtualBoundary vb;
  Polygon2 square = {{-8.0, -6.0}, {9.0, -6.0}, {9.0, 7.0}, {-8.0, 7.0}};
  std::string why;
  validatePolygon(square, why);
  vb.setPolygon(square);
  const Pose2 robot{0.5, -0.3, 0.4};
  pcl::PointCloud<pcl::PointXYZ> walls;
  sensor_msgs::PointCloud2 msg;
  std_msgs::Header header;
  std::vector<double> times;
  for (int it = 0; it < iterations + 5; ++it) {
    std::vector<float> ranges = f.ranges;
    const auto t0 = Clock::now();
    vb.boundScan(f.scan, robot, ranges);
    vb.wallPoints(f.scan, robot, ranges, 0.05, walls);
    writeCloud(walls, header, msg);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (it >= 5) times.push_back(ms);
  }
  return median(times);
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  int iterations = 200;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc) iterations = std::max(1, std::atoi(argv[++i]));
  }
  const FilterResult small = benchFilter(32, 512, iterations);
  const FilterResult large = benchFilter(64, 1024, std::max(1, iterations / 2));
  const double boundary = benchBoundary(small, iterations);
  std::printf("cloud_filter 32x512:  %.3f ms median wall, %.3f ms CPU (%d clouds)\n", small.ms, small.cpu_ms, iterations);
  std::printf("cloud_filter 64x1024: %.3f ms median wall, %.3f ms CPU (%d clouds)\n", large.ms, large.cpu_ms,
              std::max(1, iterations / 2));
  std::printf("virtual_boundary:     %.3f ms median per %d-bin scan\n", boundary, small.scan.size());
  if (json)
    std::printf("{\"filter_ms_32x512\": %.4f, \"filter_ms_64x1024\": %.4f, \"boundary_ms\": %.4f, "
                "\"filter_cpu_ms_32x512\": %.4f, \"filter_cpu_ms_64x1024\": %.4f}\n",
                small.ms, large.ms, boundary, small.cpu_ms, large.cpu_ms);
  return 0;
}
