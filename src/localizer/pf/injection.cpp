#include "coverage_nav/localizer/pf/injection.hpp"

#include <algorithm>
#include <cmath>

#include "coverage_nav/localizer/pf/particle_filter.hpp"

namespace coverage_nav {
namespace localizer {

void InjectionPool::build(int candidates, double min_ess, const PoseSampler& uniform,
                          const PoseScore& score, Rng& rng) {
  poses_.clear();
  weights_.clear();
  cumulative_.clear();
  if (candidates <= 0) return;
  poses_.reserve(candidates);
  std::vector<double> ll;
  ll.reserve(candidates);
  for (int i = 0; i < candidates; ++i) {
    const Pose2D p = uniform(rng);
    const double s = score(p);
    if (!std::isfinite(s)) continue;
    poses_.push_back(p);
    ll.push_back(s);
  }
  if (poses_.empty()) return;
  const std::vector<double> flat(poses_.size(), 0.0);  // the candidates' prior is uniform
  const double b = temperForEss(flat, ll, std::min<double>(min_ess, poses_.size()));
  const double best = *std::max_element(ll.begin(), ll.end());
  weights_.resize(poses_.size());
  double total = 0.0;
  for (size_t i = 0; i < ll.size(); ++i) total += (weights_[i] = std::exp(b * (ll[i] - best)));
  cumulative_.resize(poses_.size());
  double c = 0.0;
  for (size_t i = 0; i < weights_.size(); ++i) {
    weights_[i] /= total;
    cumulative_[i] = (c += weights_[i]);
  }
}

Pose2D InjectionPool::draw(Rng& rng) const {
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  const size_t i = std::lower_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin();
  return poses_[std::min(i, poses_.size() - 1)];
}

}  // namespace localizer
}  // namespace coverage_nav
