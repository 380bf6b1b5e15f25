#include "costmap_ros.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "coverage_nav/navigation/footprint.hpp"

namespace coverage_nav {
namespace nav {

CostmapROS::CostmapROS(const CostmapConfig& config, ros::NodeHandle& private_nh, tf2_ros::Buffer& tf)
    : config_(config), tf_(tf), layered_(config.rolling_window, config.track_unknown_space) {
  ros::NodeHandle nh(private_nh, config_.name);
  for (const LayerConfig& l : config_.layers) {
    switch (l.kind) {
      case LayerConfig::Kind::Static:
        static_ = std::make_shared<StaticLayer>(l.static_params);
        layered_.addLayer(static_);
        map_sub_ = ros::NodeHandle().subscribe(l.map_topic, 1, &CostmapROS::onMap, this);
        break;
      case LayerConfig::Kind::Obstacle:
        addObstacleLayer(l);
        break;
      case LayerConfig::Kind::KeepOut:
        keepout_ = std::make_shared<KeepOutLayer>();
        layered_.addLayer(keepout_);
        area_topic_ = l.area_topic;
        area_sub_ = ros::NodeHandle().subscribe(area_topic_, 1, &CostmapROS::onArea, this);
        break;
      case LayerConfig::Kind::People:
        people_ = std::make_shared<PeopleLayer>(l.people);
        layered_.addLayer(people_);
        tracks_topic_ = ros::NodeHandle().resolveName(l.tracks_topic);
        tracks_sub_ = ros::NodeHandle().subscribe(tracks_topic_, 5, &CostmapROS::onTracks, this);
        break;
      case LayerConfig::Kind::Inflation:
        inflation_ = std::make_shared<InflationLayer>(l.inflation);
        layered_.addLayer(inflation_);
        break;
    }
  }
  if (config_.pre_hydro) ROS_INFO("%s: layers made from pre-Hydro parameters", config_.name.c_str());
  if (layered_.rollingWindow() || !static_) {
    const int nx = static_cast<int>(std::lround(config_.width / config_.resolution));
    const int ny = static_cast<int>(std::lround(config_.height / config_.resolution));
    layered_.resize(nx, ny, config_.resolution, config_.origin_x, config_.origin_y);
  }
  grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("costmap", 1, true);
}

void CostmapROS::addObstacleLayer(const LayerConfig& l) {
  auto layer = std::make_shared<ObstacleLayer>(l.track_unknown_space);
  obstacles_.push_back(layer);
  obstacle_max_height_.push_back(l.max_obstacle_height);
  layered_.addLayer(layer);
  for (const SourceConfig& sc : l.sources) {
    auto src = std::make_unique<Source>();
    src->config = sc;
    src->layer = obstacles_.size() - 1;
    subscribe(*src);
    sources_.push_back(std::move(src));
  }
  if (l.sources.empty()) ROS_WARN("%s: obstacle layer %s without observation_sources", config_.name.c_str(), l.name.c_str());
}

void CostmapROS::subscribe(Source& src) {
  Source* raw = &src;
  ros::NodeHandle g;
  const std::string& type = src.config.data_type;
  if (type == "LaserScan")
    src.sub = g.subscribe<sensor_msgs::LaserScan>(src.config.topic, 5, [this, raw](const sensor_msgs::LaserScanConstPtr& m) { onScan(*raw, m); });
  else if (type == "PointCloud")
    src.sub = g.subscribe<sensor_msgs::PointCloud>(src.config.topic, 5, [this, raw](const sensor_msgs::PointCloudConstPtr& m) { onCloud(*raw, m); });
  else
    src.sub = g.subscribe<sensor_msgs::PointCloud2>(src.config.topic, 5, [this, raw](const sensor_msgs::PointCloud2ConstPtr& m) { onCloud2(*raw, m); });
}

void CostmapROS::onMap(const nav_msgs::OccupancyGridConstPtr& msg) {
  const auto& info = msg->info;
  map_frame_ = msg->header.frame_id.empty() ? config_.global_frame : msg->header.frame_id;
  Pose2D map_pose;  // where the map lies in our frame (identity when the frames match)
  if (map_frame_ != config_.global_frame && !lookup(config_.global_frame, map_frame_, ros::Time(0), map_pose))
    ROS_WARN("%s: no transform %s -> %s yet; map placed at the origin", config_.name.c_str(),
             map_frame_.c_str(), config_.global_frame.c_str());
  const double ox = info.origin.position.x, oy = info.origin.position.y;
  if (!layered_.rollingWindow()) layered_.resize(info.width, info.height, info.resolution, ox, oy);
  static_->setMap(info.width, info.height, info.resolution, ox, oy, msg->data, map_pose);
  ROS_INFO("%s: map %ux%u at %.3f m", config_.name.c_str(), info.width, info.height, info.resolution);
}

void CostmapROS::onArea(const geometry_msgs::PolygonStampedConstPtr& msg) {
  if (msg->polygon.points.empty()) {  // no area: the layer is off
    if (!area_.empty()) ROS_INFO("%s: %s is empty: keep-out layer off", config_.name.c_str(), area_topic_.c_str());
    area_.clear();
    keepout_->clearArea();
    return;
  }
  Polygon poly;
  for (const auto& p : msg->polygon.points) poly.push_back({p.x, p.y});
  const std::string why = checkKeepOutArea(poly);
  if (!why.empty()) {
    ROS_ERROR("%s: %s ignored: %s; %s", config_.name.c_str(), area_topic_.c_str(), why.c_str(),
              keepout_->active() ? "keeping the previous area" : "keep-out layer stays off");
    return;
  }
  area_ = poly;
  area_frame_ = msg->header.frame_id.empty() ? "map" : msg->header.frame_id;
  ROS_INFO("%s: keep-out area of %zu vertices in '%s'", config_.name.c_str(), area_.size(), area_frame_.c_str());
  placeArea();
}

void CostmapROS::onTracks(const coverage_nav::TrackArrayConstPtr& msg) {
  const std::string frame = msg->header.frame_id.empty() ? "map" : msg->header.frame_id;
  Pose2D t;  // the tracks' frame in ours; the latest: map -> odom moves slowly
  if (frame != config_.global_frame && !lookup(config_.global_frame, frame, ros::Time(0), t)) {
    const ros::WallTime now = ros::WallTime::now();
    if (frame != untransformable_frame_ || (now - untransformable_warned_).toSec() >= 5.0) {
      ROS_WARN("%s: %s: header.frame_id '%s': no transform to %s; tracks ignored", config_.name.c_str(),
               tracks_topic_.c_str(), frame.c_str(), config_.global_frame.c_str());
      untransformable_frame_ = frame;
      untransformable_warned_ = now;
    }
    return;
  }
  const double stamp = msg->header.stamp.toSec();
  std::vector<MovingTrack> tracks;
  tracks.reserve(msg->tracks.size());
  for (const auto& k : msg->tracks)
    tracks.push_back({k.id, k.position.x, k.position.y, k.velocity.x, k.velocity.y, k.radius, stamp});
  const std::vector<std::string> refused = people_->setTracks(tracks, ros::Time::now().toSec(), t);
  if (!refused.empty())
    ROS_WARN_THROTTLE(5.0, "%s: %s: %zu of %zu tracks ignored: %s", config_.name.c_str(), tracks_topic_.c_str(),
                      refused.size(), tracks.size(), refused.front().c_str());
}

void CostmapROS::placeArea() {
  if (!keepout_ || area_.empty()) return;
  Pose2D t;
  if (area_frame_ != config_.global_frame && !lookup(config_.global_frame, area_frame_, ros::Time(0), t)) {
    ROS_ERROR_THROTTLE(5.0, "%s: %s: no transform %s -> %s; %s", config_.name.c_str(), area_topic_.c_str(),
                       area_frame_.c_str(), config_.global_frame.c_str(),
                       keepout_->active() ? "keeping the last placed area" : "keep-out layer stays off");
    return;
  }
  Polygon placed;
  placed.reserve(area_.size());
  for (const auto& p : area_) {
    const Pose2D q = compose(t, {p.x, p.y, 0.0});
    placed.push_back({q.x, q.y});
  }
  std::string why;
  if (!keepout_->setArea(placed, &why))  // cannot happen for a checked polygon; never crash
    ROS_ERROR_THROTTLE(5.0, "%s: keep-out area refused after transform: %s", config_.name.c_str(), why.c_str());
}

void CostmapROS::queue(Source& src, Pending&& p) {
  src.last_msg = ros::Time::now();
  src.pending.push_back(std::move(p));
  while (src.pending.size() > 5) src.pending.pop_front();
}

void CostmapROS::onScan(Source& src, const sensor_msgs::LaserScanConstPtr& msg) {
  Pending p{msg->header.frame_id, msg->header.stamp, {}, {}};
  const double inf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < msg->ranges.size(); ++i) {
    const double r = msg->ranges[i], a = msg->angle_min + i * msg->angle_increment;
    if (std::isfinite(r) && r >= msg->range_min && r <= msg->range_max)
      p.hits.push_back({r * std::cos(a), r * std::sin(a), 0.0});
    else if (src.config.inf_is_valid && (r == inf || r > msg->range_max))  // nothing there: clear the ray
      p.free_ends.push_back({src.config.raytrace_range * std::cos(a), src.config.raytrace_range * std::sin(a), 0.0});
    // NaN (no reading) and -inf (REP-117: too close, e.g. inside the body filter's padding)
    // neither mark nor clear.
  }
  queue(src, std::move(p));
}

void CostmapROS::onCloud(Source& src, const sensor_msgs::PointCloudConstPtr& msg) {
  Pending p{msg->header.frame_id, msg->header.stamp, {}, {}};
  p.hits.reserve(msg->points.size());
  for (const auto& q : msg->points)
    if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) p.hits.push_back({q.x, q.y, q.z});
  queue(src, std::move(p));
}

void CostmapROS::onCloud2(Source& src, const sensor_msgs::PointCloud2ConstPtr& msg) {
  bool xyz[3] = {false, false, false};
  for (const auto& f : msg->fields)
    for (int k = 0; k < 3; ++k)
      if (f.name == std::string(1, "xyz"[k]) && f.datatype == sensor_msgs::PointField::FLOAT32) xyz[k] = true;
  if (!xyz[0] || !xyz[1] || !xyz[2]) {
    ROS_ERROR_THROTTLE(5.0, "%s: %s: a PointCloud2 without float32 x, y and z fields is dropped",
                       config_.name.c_str(), src.config.topic.c_str());
    return;
  }
  Pending p{msg->header.frame_id, msg->header.stamp, {}, {}};
  p.hits.reserve(static_cast<size_t>(msg->width) * msg->height);
  sensor_msgs::PointCloud2ConstIterator<float> x(*msg, "x"), y(*msg, "y"), z(*msg, "z");
  for (; x != x.end(); ++x, ++y, ++z)
    if (std::isfinite(*x) && std::isfinite(*y) && std::isfinite(*z)) p.hits.push_back({*x, *y, *z});
  queue(src, std::move(p));
}

bool CostmapROS::lookup(const std::string& target, const std::string& source, const ros::Time& t,
                        Pose2D& out) const {
  try {
    const auto tr = tf_.lookupTransform(target, source, t);
    out = {tr.transform.translation.x, tr.transform.translation.y, tf2::getYaw(tr.transform.rotation)};
    return true;
  } catch (const tf2::TransformException&) {
    return false;
  }
}

bool CostmapROS::lookup3d(const std::string& target, const std::string& source, const ros::Time& t,
                          geometry_msgs::Transform& out) const {
  try {
    out = tf_.lookupTransform(target, source, t).transform;
    return true;
  } catch (const tf2::TransformException&) {
    return false;
  }
}

bool CostmapROS::toObservation(const Source& src, const Pending& msg, Observation& obs) const {
  const SourceConfig& sc = src.config;
  geometry_msgs::Transform tm;
  if (!lookup3d(config_.global_frame, msg.frame, msg.stamp, tm)) return false;
  tf2::Transform t;
  tf2::fromMsg(tm, t);
  tf2::Vector3 origin(tm.translation.x, tm.translation.y, tm.translation.z);  // the message's frame, or sensor_frame
  if (!sc.sensor_frame.empty() && sc.sensor_frame != msg.frame) {
    geometry_msgs::Transform sm;
    if (!lookup3d(config_.global_frame, sc.sensor_frame, msg.stamp, sm)) return false;
    origin = tf2::Vector3(sm.translation.x, sm.translation.y, sm.translation.z);
  }
  obs = Observation{};
  obs.origin = {origin.x(), origin.y()};
  obs.obstacle_range = sc.obstacle_range;
  obs.raytrace_range = sc.raytrace_range;
  obs.marking = sc.marking;
  obs.clearing = sc.clearing;
  // A frame turned about z alone (a level sensor, the usual case) is placed in the plane with
  // the yaw, as before points were 3-D; any other with the full rotation.
  const bool level = tm.rotation.x == 0.0 && tm.rotation.y == 0.0;
  const double yaw = level ? tf2::getYaw(tm.rotation) : 0.0, c = std::cos(yaw), s = std::sin(yaw);
  const double tx = tm.translation.x, ty = tm.translation.y, tz = tm.translation.z;
  const double max_mark = obstacle_max_height_[src.layer];
  const auto place = [&](const Point3& p) {
    if (level) return tf2::Vector3(tx + c * p[0] - s * p[1], ty + s * p[0] + c * p[1], tz + p[2]);
    return t * tf2::Vector3(p[0], p[1], p[2]);
  };
  const double r2 = sc.obstacle_range * sc.obstacle_range;
  for (const Point3& p : msg.hits) {
    const tf2::Vector3 g = place(p);
    if (g.z() < sc.min_obstacle_height || g.z() > sc.max_obstacle_height) continue;  // not an obstacle height
    // Too high for the layer, or farther than obstacle_range (3-D): it clears, it does not mark.
    const bool mark = g.z() <= max_mark && (g - origin).length2() <= r2;
    (mark ? obs.hits : obs.free_ends).push_back({g.x(), g.y()});
  }
  for (const Point3& p : msg.free_ends) {
    const tf2::Vector3 g = place(p);
    obs.free_ends.push_back({g.x(), g.y()});
  }
  return true;
}

void CostmapROS::update() {
  const auto t0 = std::chrono::steady_clock::now();
  if (!ready()) return;
  const ros::Time now = ros::Time::now();
  for (auto& src : sources_) {
    while (!src->pending.empty()) {
      Observation obs;
      const Pending& msg = src->pending.front();
      if (!toObservation(*src, msg, obs)) {
        // TF may lag a little behind the message; give it up to transform_tolerance.
        if ((now - msg.stamp).toSec() < config_.transform_tolerance) break;
        ROS_WARN_THROTTLE(5.0, "%s: dropping a message of %s in '%s' (no transform)", config_.name.c_str(),
                          src->config.topic.c_str(), msg.frame.c_str());
      } else {
        obstacles_[src->layer]->addObservation(obs);
      }
      src->pending.pop_front();
    }
  }
  Pose2D robot;
  if (static_ && static_->hasMap() && map_frame_ != config_.global_frame) {
    Pose2D map_pose;
    if (lookup(config_.global_frame, map_frame_, ros::Time(0), map_pose)) static_->setMapPose(map_pose);
  }
  placeArea();  // map -> odom moves with localization: the area moves in a local costmap
  if (people_) people_->setTime(now.toSec());
  if (robotPose(robot) || !layered_.rollingWindow()) layered_.update(robot.x, robot.y);
  last_update_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void CostmapROS::publish() {
  if (!ready() || grid_pub_.getNumSubscribers() == 0) return;
  const Costmap2D& cm = costmap();
  nav_msgs::OccupancyGrid g;
  g.header.stamp = ros::Time::now();
  g.header.frame_id = config_.global_frame;
  g.info.resolution = cm.resolution();
  g.info.width = cm.sizeX();
  g.info.height = cm.sizeY();
  g.info.origin.position.x = cm.originX();
  g.info.origin.position.y = cm.originY();
  g.info.origin.orientation.w = 1.0;
  g.data.resize(cm.data().size());
  for (size_t i = 0; i < g.data.size(); ++i) g.data[i] = costToOccupancy(cm.data()[i]);
  grid_pub_.publish(g);
}

bool CostmapROS::current(std::string& why) const {
  const ros::Time now = ros::Time::now();
  for (const auto& src : sources_) {
    if (src->config.expected_update_rate <= 0.0) continue;
    if (src->last_msg.isZero() || (now - src->last_msg).toSec() > src->config.expected_update_rate) {
      why = config_.name + ": sensor data on " + src->config.topic + " is out of date";
      return false;
    }
  }
  if (!ready()) {
    why = config_.name + ": no map yet";
    return false;
  }
  Pose2D p;
  return robotPose(p, &why);
}

bool CostmapROS::robotPose(Pose2D& pose, std::string* why) const {
  try {
    const auto tr = tf_.lookupTransform(config_.global_frame, config_.robot_base_frame, ros::Time(0));
    if ((ros::Time::now() - tr.header.stamp).toSec() > config_.transform_tolerance) {
      if (why) *why = config_.name + ": transform " + config_.global_frame + " -> " + config_.robot_base_frame + " is too old";
      return false;
    }
    pose = {tr.transform.translation.x, tr.transform.translation.y, tf2::getYaw(tr.transform.rotation)};
    return true;
  } catch (const tf2::TransformException& e) {
    if (why) *why = config_.name + ": no robot pose: " + e.what();
    return false;
  }
}

void CostmapROS::clearOutside(double window) {
  Pose2D p;
  if (!robotPose(p)) return;
  for (auto& layer : obstacles_) layer->resetOutside(p.x, p.y, window);
}

bool CostmapROS::mapBlocked(double x, double y, double radius) const {
  if (!static_ || !static_->hasMap()) return false;
  const Costmap2D& m = static_->grid();
  const int r = static_cast<int>(std::ceil(radius / m.resolution()));
  int cx, cy;
  m.worldToMap(x, y, cx, cy);
  for (int yy = cy - r; yy <= cy + r; ++yy)
    for (int xx = cx - r; xx <= cx + r; ++xx) {
      double wx, wy;
      m.mapToWorld(xx, yy, wx, wy);
      if (m.inside(xx, yy) && m.cost(xx, yy) == kLethal && std::hypot(wx - x, wy - y) <= radius) return true;
    }
  return false;
}

uint8_t CostmapROS::footprintCheckCost() const {
  return inflation_ ? inflation_->costAt(circumscribedRadius(config_.footprint)) : 0;
}

}  // namespace nav
}  // namespace coverage_nav
