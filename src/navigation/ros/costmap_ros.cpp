#include "costmap_ros.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <tf2/utils.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "coverage_nav/navigation/footprint.hpp"
#include "params.hpp"

namespace coverage_nav {
namespace nav {
namespace {

std::shared_ptr<InflationLayer> makeInflation(const ros::NodeHandle& nh, const Polygon& fp) {
  InflationParams p;
  p.inflation_radius = param(nh, "inflation_radius", p.inflation_radius);
  p.cost_scaling_factor = param(nh, "cost_scaling_factor", p.cost_scaling_factor);
  p.inflate_unknown = param(nh, "inflate_unknown", p.inflate_unknown);
  p.inscribed_radius = inscribedRadius(fp);
  return std::make_shared<InflationLayer>(p);
}

}  // namespace

CostmapROS::CostmapROS(const std::string& name, ros::NodeHandle& private_nh, tf2_ros::Buffer& tf)
    : name_(name),
      tf_(tf),
      layered_(param(ros::NodeHandle(private_nh, name), "rolling_window", false),
               param(ros::NodeHandle(private_nh, name), "track_unknown_space", false)) {
  ros::NodeHandle nh(private_nh, name);
  global_frame_ = param<std::string>(nh, "global_frame", "map");
  robot_base_frame_ = param<std::string>(nh, "robot_base_frame", "base_link");
  transform_tolerance_ = param(nh, "transform_tolerance", 0.5);
  const double rate = param(nh, "update_frequency", 5.0);
  if (rate <= 0.0) throw ConfigError(nh.getNamespace() + "/update_frequency: must be > 0");
  update_period_ = 1.0 / rate;
  footprint_ = readFootprint(nh);
  const double res = param(nh, "resolution", 0.05);
  if (res <= 0.0) throw ConfigError(nh.getNamespace() + "/resolution: must be > 0");
  addLayers(nh);
  resolution_ = res;
  width_ = param(nh, "width", 6.0);
  height_ = param(nh, "height", 6.0);
  origin_x_ = param(nh, "origin_x", 0.0);
  origin_y_ = param(nh, "origin_y", 0.0);
  // move_base publishes both costmaps at the global costmap's publish_frequency.
  publish_frequency_ = std::max(param(ros::NodeHandle(private_nh, "global_costmap"), "publish_frequency", 1.0), 0.1);
  if (layered_.rollingWindow() || !static_) {
    const int nx = static_cast<int>(std::lround(param(nh, "width", 6.0) / res));
    const int ny = static_cast<int>(std::lround(param(nh, "height", 6.0) / res));
    layered_.resize(nx, ny, res, param(nh, "origin_x", 0.0), param(nh, "origin_y", 0.0));
  }
  grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("costmap", 1, true);
}

void CostmapROS::addLayers(ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue plugins;
  if (!nh.getParam("plugins", plugins) || plugins.getType() != XmlRpc::XmlRpcValue::TypeArray)
    throw ConfigError(nh.getNamespace() + "/plugins: a list of {name, type} is needed");
  for (int i = 0; i < plugins.size(); ++i) {
    if (!plugins[i].hasMember("name") || !plugins[i].hasMember("type"))
      throw ConfigError(nh.getNamespace() + "/plugins[" + std::to_string(i) + "]: needs name and type");
    const std::string lname = plugins[i]["name"], type = plugins[i]["type"];
    layer_names_.emplace_back(lname, type);
    ros::NodeHandle lnh(nh, lname);
    if (type == "costmap_2d::StaticLayer") {
      StaticLayerParams p;
      p.track_unknown_space = param(lnh, "track_unknown_space", p.track_unknown_space);
      p.lethal_cost_threshold = param(lnh, "lethal_cost_threshold", p.lethal_cost_threshold);
      p.unknown_cost_value = param(lnh, "unknown_cost_value", p.unknown_cost_value);
      p.trinary_costmap = param(lnh, "trinary_costmap", p.trinary_costmap);
      static_ = std::make_shared<StaticLayer>(p);
      layered_.addLayer(static_);
      map_topic_ = param<std::string>(lnh, "map_topic", "map");
      map_sub_ = ros::NodeHandle().subscribe(map_topic_, 1, &CostmapROS::onMap, this);
    } else if (type == "costmap_2d::ObstacleLayer" || type == "costmap_2d::VoxelLayer") {
      addObstacleLayer(lnh);
    } else if (type == "coverage_nav::KeepOutLayer") {
      if (keepout_) throw ConfigError(nh.getNamespace() + "/plugins: only one coverage_nav::KeepOutLayer");
      keepout_ = std::make_shared<KeepOutLayer>();
      layered_.addLayer(keepout_);
      area_topic_ = param<std::string>(lnh, "topic", "/coverage_area");
      area_sub_ = ros::NodeHandle().subscribe(area_topic_, 1, &CostmapROS::onArea, this);
    } else if (type == "costmap_2d::InflationLayer") {
      inflation_ = makeInflation(lnh, footprint_);
      layered_.addLayer(inflation_);
    } else {
      throw ConfigError(nh.getNamespace() + "/plugins: unknown layer type '" + type + "'");
    }
  }
}

void CostmapROS::addObstacleLayer(ros::NodeHandle& lnh) {
  auto layer = std::make_shared<ObstacleLayer>(param(lnh, "track_unknown_space", false));
  obstacles_.push_back(layer);
  layered_.addLayer(layer);
  std::istringstream names(param<std::string>(lnh, "observation_sources", ""));
  std::string sname;
  while (names >> sname) {
    ros::NodeHandle snh(lnh, sname);
    auto src = std::make_unique<Source>();
    src->name = sname;
    src->topic = param<std::string>(snh, "topic", sname);
    const std::string type = param<std::string>(snh, "data_type", "LaserScan");
    if (type != "LaserScan")
      throw ConfigError(snh.getNamespace() + "/data_type: only LaserScan is supported, got '" + type + "'");
    src->obstacle_range = param(snh, "obstacle_range", param(lnh, "obstacle_range", src->obstacle_range));
    src->raytrace_range = param(snh, "raytrace_range", param(lnh, "raytrace_range", src->raytrace_range));
    src->inf_is_valid = param(snh, "inf_is_valid", src->inf_is_valid);
    src->marking = param(snh, "marking", src->marking);
    src->clearing = param(snh, "clearing", src->clearing);
    src->expected_update_rate = param(snh, "expected_update_rate", src->expected_update_rate);
    Source* raw = src.get();
    raw->sub = ros::NodeHandle().subscribe<sensor_msgs::LaserScan>(
        src->topic, 5, [this, raw](const sensor_msgs::LaserScanConstPtr& m) { onScan(*raw, m); });
    sources_.push_back(std::move(src));
  }
  if (sources_.empty()) ROS_WARN("%s: obstacle layer without observation_sources", name_.c_str());
}

void CostmapROS::onMap(const nav_msgs::OccupancyGridConstPtr& msg) {
  const auto& info = msg->info;
  map_frame_ = msg->header.frame_id.empty() ? global_frame_ : msg->header.frame_id;
  Pose2D map_pose;  // where the map lies in our frame (identity when the frames match)
  if (map_frame_ != global_frame_ && !lookup(global_frame_, map_frame_, ros::Time(0), map_pose))
    ROS_WARN("%s: no transform %s -> %s yet; map placed at the origin", name_.c_str(),
             map_frame_.c_str(), global_frame_.c_str());
  const double ox = info.origin.position.x, oy = info.origin.position.y;
  if (!layered_.rollingWindow()) layered_.resize(info.width, info.height, info.resolution, ox, oy);
  static_->setMap(info.width, info.height, info.resolution, ox, oy, msg->data, map_pose);
  ROS_INFO("%s: map %ux%u at %.3f m", name_.c_str(), info.width, info.height, info.resolution);
}

void CostmapROS::onArea(const geometry_msgs::PolygonStampedConstPtr& msg) {
  if (msg->polygon.points.empty()) {  // no area: the layer is off
    if (!area_.empty()) ROS_INFO("%s: %s is empty: keep-out layer off", name_.c_str(), area_topic_.c_str());
    area_.clear();
    keepout_->clearArea();
    return;
  }
  Polygon poly;
  for (const auto& p : msg->polygon.points) poly.push_back({p.x, p.y});
  const std::string why = checkKeepOutArea(poly);
  if (!why.empty()) {
    ROS_ERROR("%s: %s ignored: %s; %s", name_.c_str(), area_topic_.c_str(), why.c_str(),
              keepout_->active() ? "keeping the previous area" : "keep-out layer stays off");
    return;
  }
  area_ = poly;
  area_frame_ = msg->header.frame_id.empty() ? "map" : msg->header.frame_id;
  ROS_INFO("%s: keep-out area of %zu vertices in '%s'", name_.c_str(), area_.size(), area_frame_.c_str());
  placeArea();
}

void CostmapROS::placeArea() {
  if (!keepout_ || area_.empty()) return;
  Pose2D t;
  if (area_frame_ != global_frame_ && !lookup(global_frame_, area_frame_, ros::Time(0), t)) {
    ROS_ERROR_THROTTLE(5.0, "%s: %s: no transform %s -> %s; %s", name_.c_str(), area_topic_.c_str(),
                       area_frame_.c_str(), global_frame_.c_str(),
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
    ROS_ERROR_THROTTLE(5.0, "%s: keep-out area refused after transform: %s", name_.c_str(), why.c_str());
}

void CostmapROS::onScan(Source& src, const sensor_msgs::LaserScanConstPtr& msg) {
  src.last_msg = ros::Time::now();
  src.pending.push_back(msg);
  while (src.pending.size() > 5) src.pending.pop_front();
}

bool CostmapROS::lookup(const std::string& target, const std::string& source, const ros::Time& t,
                        Pose2D& out, Point2D* origin) const {
  try {
    const auto tr = tf_.lookupTransform(target, source, t);
    out = {tr.transform.translation.x, tr.transform.translation.y, tf2::getYaw(tr.transform.rotation)};
    if (origin) *origin = {out.x, out.y};
    return true;
  } catch (const tf2::TransformException&) {
    return false;
  }
}

bool CostmapROS::toObservation(const Source& src, const sensor_msgs::LaserScan& scan, Observation& obs) const {
  Pose2D sensor;
  if (!lookup(global_frame_, scan.header.frame_id, scan.header.stamp, sensor)) return false;
  obs = Observation{};
  obs.origin = {sensor.x, sensor.y};
  obs.obstacle_range = src.obstacle_range;
  obs.raytrace_range = src.raytrace_range;
  obs.marking = src.marking;
  obs.clearing = src.clearing;
  const double c = std::cos(sensor.yaw), s = std::sin(sensor.yaw);
  const auto place = [&](double r, double a) {
    const double lx = r * std::cos(a), ly = r * std::sin(a);
    return Point2D{sensor.x + c * lx - s * ly, sensor.y + s * lx + c * ly};
  };
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i], a = scan.angle_min + i * scan.angle_increment;
    if (std::isfinite(r) && r >= scan.range_min && r <= scan.range_max) obs.hits.push_back(place(r, a));
    else if (src.inf_is_valid && (r == std::numeric_limits<double>::infinity() || r > scan.range_max))
      obs.free_ends.push_back(place(src.raytrace_range, a));  // nothing there: clear the ray
    // NaN (no reading) and -inf (REP-117: too close, e.g. inside the body filter's padding)
    // neither mark nor clear.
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
      const auto& scan = *src->pending.front();
      if (!toObservation(*src, scan, obs)) {
        // TF may lag a little behind the scan; give it up to transform_tolerance.
        if ((now - scan.header.stamp).toSec() < transform_tolerance_) break;
        ROS_WARN_THROTTLE(5.0, "%s: dropping a scan in '%s' (no transform)", name_.c_str(), scan.header.frame_id.c_str());
      } else {
        for (auto& layer : obstacles_) layer->addObservation(obs);
      }
      src->pending.pop_front();
    }
  }
  Pose2D robot;
  if (static_ && static_->hasMap() && map_frame_ != global_frame_) {
    Pose2D map_pose;
    if (lookup(global_frame_, map_frame_, ros::Time(0), map_pose)) static_->setMapPose(map_pose);
  }
  placeArea();  // map -> odom moves with localization: the area moves in a local costmap
  if (robotPose(robot) || !layered_.rollingWindow()) layered_.update(robot.x, robot.y);
  last_update_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void CostmapROS::publish() {
  if (!ready() || grid_pub_.getNumSubscribers() == 0) return;
  const Costmap2D& cm = costmap();
  nav_msgs::OccupancyGrid g;
  g.header.stamp = ros::Time::now();
  g.header.frame_id = global_frame_;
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
    if (src->expected_update_rate <= 0.0) continue;
    if (src->last_msg.isZero() || (now - src->last_msg).toSec() > src->expected_update_rate) {
      why = name_ + ": sensor data on " + src->topic + " is out of date";
      return false;
    }
  }
  if (!ready()) {
    why = name_ + ": no map yet";
    return false;
  }
  Pose2D p;
  return robotPose(p, &why);
}

bool CostmapROS::robotPose(Pose2D& pose, std::string* why) const {
  try {
    const auto tr = tf_.lookupTransform(global_frame_, robot_base_frame_, ros::Time(0));
    if ((ros::Time::now() - tr.header.stamp).toSec() > transform_tolerance_) {
      if (why) *why = name_ + ": transform " + global_frame_ + " -> " + robot_base_frame_ + " is too old";
      return false;
    }
    pose = {tr.transform.translation.x, tr.transform.translation.y, tf2::getYaw(tr.transform.rotation)};
    return true;
  } catch (const tf2::TransformException& e) {
    if (why) *why = name_ + ": no robot pose: " + e.what();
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

void CostmapROS::describe(std::ostream& os) const {
  const std::string n = name_ + "/";
  os << n << "global_frame: " << global_frame_ << "\n" << n << "robot_base_frame: " << robot_base_frame_ << "\n"
     << n << "transform_tolerance: " << transform_tolerance_ << "\n" << n << "update_frequency: " << 1.0 / update_period_
     << "\n" << n << "publish_frequency: " << publish_frequency_ << "\n" << n << "rolling_window: " << layered_.rollingWindow()
     << "\n" << n << "track_unknown_space: " << layered_.trackUnknown() << "\n" << n << "resolution: " << resolution_ << "\n";
  if (layered_.rollingWindow() || !static_)
    os << n << "width: " << width_ << "\n" << n << "height: " << height_ << "\n" << n << "origin_x: " << origin_x_ << "\n"
       << n << "origin_y: " << origin_y_ << "\n";
  os << n << "footprint:";
  for (const auto& p : footprint_) os << " [" << p.x << ", " << p.y << "]";
  os << "\n";
  size_t obstacle = 0;
  std::string layers;
  for (const auto& l : layer_names_) layers += (layers.empty() ? "" : ", ") + l.first + " " + l.second;
  os << n << "plugins: " << layers << "\n";
  for (const auto& l : layer_names_) {
    const std::string m = n + l.first + "/";
    if (l.second == "costmap_2d::StaticLayer") {
      const auto& p = static_->params();
      os << m << "map_topic: " << map_topic_ << "\n" << m << "track_unknown_space: " << p.track_unknown_space << "\n"
         << m << "lethal_cost_threshold: " << p.lethal_cost_threshold << "\n" << m << "unknown_cost_value: "
         << p.unknown_cost_value << "\n" << m << "trinary_costmap: " << p.trinary_costmap << "\n";
    } else if (l.second == "costmap_2d::ObstacleLayer" || l.second == "costmap_2d::VoxelLayer") {
      os << m << "track_unknown_space: " << obstacles_[obstacle++]->trackUnknown() << "\n";
      std::string names;
      for (const auto& s : sources_) names += (names.empty() ? "" : " ") + s->name;
      os << m << "observation_sources: " << names << "\n";
      for (const auto& s : sources_) {
        const std::string q = m + s->name + "/";
        os << q << "topic: " << s->topic << "\n" << q << "data_type: LaserScan\n" << q << "obstacle_range: "
           << s->obstacle_range << "\n" << q << "raytrace_range: " << s->raytrace_range << "\n" << q
           << "inf_is_valid: " << s->inf_is_valid << "\n" << q << "marking: " << s->marking << "\n" << q
           << "clearing: " << s->clearing << "\n" << q << "expected_update_rate: " << s->expected_update_rate << "\n";
      }
    } else if (l.second == "coverage_nav::KeepOutLayer") {
      os << m << "topic: " << area_topic_ << "\n";
    } else if (l.second == "costmap_2d::InflationLayer") {
      const auto& p = inflation_->params();
      os << m << "inflation_radius: " << p.inflation_radius << "\n" << m << "cost_scaling_factor: "
         << p.cost_scaling_factor << "\n" << m << "inflate_unknown: " << p.inflate_unknown << "\n" << m
         << "inscribed_radius: " << p.inscribed_radius << "\n";
    }
  }
}

uint8_t CostmapROS::footprintCheckCost() const {
  return inflation_ ? inflation_->costAt(circumscribedRadius(footprint_)) : 0;
}

}  // namespace nav
}  // namespace coverage_nav
