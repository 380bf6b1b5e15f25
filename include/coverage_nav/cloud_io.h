// Conversions between sensor_msgs/PointCloud2 and the filter's PCL clouds. Reads the
// fields by name and offset (no pcl::fromROSMsg field matching per cloud: cheaper, and a
// missing field becomes an error message instead of an exception).
#pragma once

#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <sensor_msgs/PointCloud2.h>

namespace coverage_nav {

/// Reads x, y, z (FLOAT32, required) and range (any unsigned or float type, optional: 0
/// marks "no return", as in ouster-ros) into `out`, keeping width x height (organized).
/// Points without a return become NaN.
/// @param why  out: the reason when the message cannot be read
/// @return false when a required field is missing or the buffer is inconsistent
bool readCloud(const sensor_msgs::PointCloud2& msg, pcl::PointCloud<pcl::PointXYZ>& out, std::string& why);

/// Writes x, y, z as FLOAT32 (unorganized) with the given header.
void writeCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std_msgs::Header& header,
                sensor_msgs::PointCloud2& msg);

}  // namespace coverage_nav
