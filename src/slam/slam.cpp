// The front end's order of work per scan: refuse bad input, gate on motion, match against
// the recent submap (odometry only where the match is not trusted), add the keyframe and
// its sequential edge, then look for a loop closure and re-optimise if one is found.
#include "coverage_nav/slam/slam.hpp"

#include <cmath>

namespace coverage_nav {
namespace slam {

Matrix3 odometryCovariance(const Pose2D& motion) {
  // Deliberately loose: a fallback edge must yield to any trusted match or loop closure.
  const double d = std::hypot(motion.x, motion.y), a = std::fabs(motion.yaw);
  const double sxy = 0.02 + 0.1 * d, syaw = 0.01 + 0.1 * a + 0.05 * d;
  return Vector3(sxy * sxy, sxy * sxy, syaw * syaw).asDiagonal();
}

Slam::Slam(const SlamParams& params)
    : params_(params), policy_(params.update), map_to_odom_(params.initial_pose) {
  // Hits that may sit more than half a map cell off their surface weigh less.
  params_.range.max_bearing_offset = 0.5 * params_.map.resolution;
}

AddScanResult Slam::addScan(const Pose2D& odom, const RangeScan& scan, double stamp) {
  AddScanResult result;
  if (!odom.isFinite() || !std::isfinite(stamp)) {
    result.reason = "the odometry pose or the stamp is not finite";
    return result;
  }
  auto prepared = std::make_shared<PreparedScan>();
  result.reason = prepareScan(scan, params_.range, *prepared);
  if (!result.reason.empty()) return result;
  last_odom_ = odom;
  if (!policy_.due(odom, stamp)) {
    result.outcome = ScanOutcome::kNotDue;
    return result;
  }
  Keyframe keyframe{stamp, odom, 0.0, prepared};
  // The first keyframe is wherever odometry says the robot has gone since its start, so
  // the map frame is odometry's at the start (gmapping's), moved to the initial pose.
  Pose2D pose = compose(params_.initial_pose, odom);
  Matrix3 covariance = Vector3(1e-6, 1e-6, 1e-8).asDiagonal();  // the anchor is the map's origin
  if (initialized()) {
    const Keyframe& last = keyframes_.back();
    const Pose2D motion = between(last.odom, odom);
    keyframe.path = last.path + std::hypot(motion.x, motion.y);
    const Pose2D prior = compose(graph_.poses().back(), motion);
    pose = matchSequential(*prepared, prior, result, covariance);
    if (!result.matched)
      covariance = rotateCovariance(odometryCovariance(motion), graph_.poses().back().yaw);
  }
  addKeyframe(keyframe, pose, covariance);
  policy_.accepted(odom, stamp);
  if (params_.loop.enabled) result.loop_closed = closeLoop(*prepared);
  map_to_odom_ = compose(graph_.poses().back(), inverse(odom));
  result.outcome = ScanOutcome::kProcessed;
  return result;
}

Pose2D Slam::matchSequential(const PreparedScan& scan, const Pose2D& prior,
                             AddScanResult& result, Matrix3& covariance) {
  // The submap: the last scan_buffer_size keyframes that are not too far from the prior.
  std::vector<int> recent;
  const std::vector<Pose2D>& poses = graph_.poses();
  for (int k = static_cast<int>(keyframes_.size()) - 1;
       k >= 0 && static_cast<int>(recent.size()) < params_.scan_buffer_size; --k) {
    if (std::hypot(poses[k].x - prior.x, poses[k].y - prior.y) <=
        params_.scan_buffer_maximum_scan_distance)
      recent.push_back(k);
  }
  const SearchWindow& window = params_.match_window;
  // Reference points beyond the scan's reach (plus the window) can never be matched.
  const double crop = params_.range.max_usable_range + window.linear + 3.0 * params_.match_smear;
  const std::vector<Point2> reference = gatherPoints(recent, poses, keyframePoints(), prior, crop);
  submap_matcher_.reset(reference, params_.match_resolution, params_.match_smear, window.linear);
  const MatchResult m = submap_matcher_.match(scan.points, prior, window, params_.minimum_score);
  result.response = m.response;
  result.matched = m.found;
  if (!m.found) return prior;
  covariance = m.covariance;
  return m.pose;
}

void Slam::addKeyframe(const Keyframe& keyframe, const Pose2D& pose, const Matrix3& covariance) {
  const int node = graph_.addNode(pose);
  if (node > 0) {
    const Pose2D& prev = graph_.poses()[node - 1];
    GraphEdge edge;
    edge.from = node - 1;
    edge.to = node;
    edge.measurement = between(prev, pose);
    // The covariance is the map frame's; the edge's measurement lives in prev's frame.
    edge.information = rotateCovariance(covariance, -prev.yaw).inverse();
    edge.kind = EdgeKind::kSequential;
    graph_.addEdge(edge);
  }
  keyframes_.push_back(keyframe);
  pose_covariance_ = covariance;
  ++revision_;
}

bool Slam::closeLoop(const PreparedScan& scan) {
  const int current = static_cast<int>(keyframes_.size()) - 1;
  if (last_closure_path_ >= 0.0 &&
      keyframes_.back().path - last_closure_path_ < params_.loop.search_spacing)
    return false;
  std::vector<double> path;
  path.reserve(keyframes_.size());
  for (const Keyframe& k : keyframes_) path.push_back(k.path);
  const std::vector<Pose2D>& poses = graph_.poses();
  const Pose2D estimate = poses[current];
  const std::vector<LoopCandidate> candidates =
      findLoopCandidates(poses, path, current, estimate, params_.loop);
  const double crop = params_.range.max_usable_range + params_.loop.window.linear +
                      3.0 * params_.loop.smear;
  const std::vector<const std::vector<Point2>*> points = keyframePoints();
  int attempts = 0;
  for (const LoopCandidate& candidate : candidates) {
    if (attempts++ >= params_.loop.max_attempts) break;
    const auto closure =
        matchLoopCandidate(candidate, poses, points, scan.points, estimate, crop, params_.loop,
                           loop_matcher_);
    if (!closure) continue;
    const Pose2D& anchor = poses[closure->anchor];
    GraphEdge edge;
    edge.from = closure->anchor;
    edge.to = current;
    edge.measurement = between(anchor, closure->pose);
    edge.information = rotateCovariance(closure->covariance, -anchor.yaw).inverse();
    edge.kind = EdgeKind::kLoop;
    if (!graph_.addEdge(edge)) continue;
    graph_.optimize(params_.optimizer);
    ++revision_;
    // The optimiser may have switched the new edge off again as an outlier.
    if (!graph_.edges().back().active) return false;
    last_closure_path_ = keyframes_.back().path;
    return true;
  }
  return false;
}

std::vector<const std::vector<Point2>*> Slam::keyframePoints() const {
  std::vector<const std::vector<Point2>*> out;
  out.reserve(keyframes_.size());
  for (const Keyframe& k : keyframes_) out.push_back(&k.scan->points);
  return out;
}

std::vector<TrajectoryPoint> Slam::trajectory() const {
  std::vector<TrajectoryPoint> out;
  out.reserve(keyframes_.size());
  for (size_t k = 0; k < keyframes_.size(); ++k)
    out.push_back({keyframes_[k].stamp, graph_.poses()[k]});
  return out;
}

MapSnapshot Slam::mapSnapshot() const {
  MapSnapshot s;
  s.params = params_.map;
  s.keyframes.reserve(keyframes_.size());
  for (size_t k = 0; k < keyframes_.size(); ++k)
    s.keyframes.push_back({graph_.poses()[k], keyframes_[k].scan});
  return s;
}

OccupancyGridData Slam::occupancyGrid() const {
  const MapSnapshot s = mapSnapshot();
  return buildOccupancyGrid(s.keyframes, s.params);
}

}  // namespace slam
}  // namespace coverage_nav
