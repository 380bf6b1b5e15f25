// Per-scan cost of the safety limiter, as the node runs it on each scan: the ranges turned
// into base_link returns (scanReturns) and one decision (evaluate: nearest return, the
// commanded and the current twist's fields). Scenes: a 10 m x 6 m yard with a person
// 1.2 m ahead (most returns within reach of the fields), for 512- and 2048-beam scans, and
// a worst case where every beam returns from 1 m away. Both twists are arcs (the costlier
// case). Prints one JSON line: medians of wall time and of thread CPU time, ms.
//
//   safety_limiter_bench [--iterations N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <vector>

#include "coverage_nav/safety_limiter.h"

using namespace coverage_nav::safety;
using Clock = std::chrono::steady_clock;

namespace {

double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Range along bearing a from the robot at (0, 0) inside a box [-4, 6] x [-3, 3] with a
// person (disc r 0.3) at (1.6, 0.2); some beams NaN (no return), a few +inf.
std::vector<float> yardScan(int beams, bool worst, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<float> r(beams);
  for (int i = 0; i < beams; ++i) {
    const double a = -M_PI + 2.0 * M_PI * i / beams;
    if (worst) {
      r[i] = static_cast<float>(1.0 + noise(rng));
      continue;
    }
    const double c = std::cos(a), s = std::sin(a);
    double t = 1e9;
    if (c > 1e-9) t = std::min(t, 6.0 / c);
    if (c < -1e-9) t = std::min(t, -4.0 / c);
    if (s > 1e-9) t = std::min(t, 3.0 / s);
    if (s < -1e-9) t = std::min(t, -3.0 / s);
    const double px = 1.6, py = 0.2, pr = 0.3;
    const double b = px * c + py * s, q = px * px + py * py - pr * pr, disc = b * b - q;
    if (disc >= 0.0 && b - std::sqrt(disc) > 0.0) t = std::min(t, b - std::sqrt(disc));
    const double x = u(rng);
    r[i] = x < 0.03 ? NAN : x < 0.05 ? INFINITY : static_cast<float>(t + noise(rng));
  }
  return r;
}

struct Result {
  double ms, cpu_ms;
};

Result bench(int beams, bool worst, int iterations) {
  FieldParams fp;
  fp.footprint = {{0.40, 0.42}, {-0.40, 0.42}, {-0.40, -0.42}, {0.40, -0.42}};
  SafetyLimiter limiter(fp, LimiterParams{});
  std::mt19937 rng(7);
  std::vector<std::vector<float>> scans;
  for (int k = 0; k < 8; ++k) scans.push_back(yardScan(beams, worst, rng));
  ScanGeometry g;
  g.angle_min = -M_PI;
  g.angle_increment = 2.0 * M_PI / beams;
  g.range_min = 0.3;
  g.range_max = 35.0;
  const Twist2 cmd{1.0, 0.3}, cur{0.8, 0.2};
  std::vector<Vec2> returns;
  std::vector<double> wall, cpu;
  int stops = 0;
  for (int it = 0; it < iterations; ++it) {
    const double now = 0.05 * it;
    const auto t0 = Clock::now();
    const double c0 = threadCpuMs();
    scanReturns(g, scans[it % scans.size()], returns);
    limiter.setScan(returns, now);
    limiter.setOdom(cur, now);
    const Decision d = limiter.evaluate(now, &cmd);
    cpu.push_back(threadCpuMs() - c0);
    wall.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    stops += d.state == State::kStop;
  }
  if (stops < 0) std::printf("unreachable\n");  // keeps the decision alive
  return {median(wall), median(cpu)};
}

}  // namespace

int main(int argc, char** argv) {
  int iterations = 2000;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--iterations")) iterations = std::max(1, std::atoi(argv[i + 1]));
  const Result r512 = bench(512, false, iterations), r2048 = bench(2048, false, iterations);
  const Result worst = bench(2048, true, iterations);
  std::printf("{\"eval_ms_512\": %.4f, \"eval_ms_2048\": %.4f, \"eval_ms_2048_worst\": %.4f, "
              "\"eval_cpu_ms_512\": %.4f, \"eval_cpu_ms_2048\": %.4f, \"eval_cpu_ms_2048_worst\": %.4f, "
              "\"iterations\": %d, \"target_ms\": 1.0}\n",
              r512.ms, r2048.ms, worst.ms, r512.cpu_ms, r2048.cpu_ms, worst.cpu_ms, iterations);
  return 0;
}
