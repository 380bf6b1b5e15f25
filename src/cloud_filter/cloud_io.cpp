#include "coverage_nav/cloud_io.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace coverage_nav {

namespace {

const sensor_msgs::PointField* findField(const sensor_msgs::PointCloud2& msg, const char* name) {
  for (const auto& f : msg.fields)
    if (f.name == name) return &f;
  return nullptr;
}

// A range value of 0 means "no return"; only its zero-ness matters here.
bool rangeIsZero(const uint8_t* p, uint8_t datatype) {
  using F = sensor_msgs::PointField;
  switch (datatype) {
    case F::UINT8: case F::INT8: return p[0] == 0;
    case F::UINT16: case F::INT16: { uint16_t v; std::memcpy(&v, p, 2); return v == 0; }
    case F::UINT32: case F::INT32: { uint32_t v; std::memcpy(&v, p, 4); return v == 0; }
    case F::FLOAT32: { float v; std::memcpy(&v, p, 4); return v == 0.f; }
    case F::FLOAT64: { double v; std::memcpy(&v, p, 8); return v == 0.0; }
    default: return false;
  }
}

std::size_t fieldSize(uint8_t datatype) {
  using F = sensor_msgs::PointField;
  switch (datatype) {
    case F::UINT8: case F::INT8: return 1;
    case F::UINT16: case F::INT16: return 2;
    case F::FLOAT64: return 8;
    default: return 4;
  }
}

}  // namespace

bool readCloud(const sensor_msgs::PointCloud2& msg, pcl::PointCloud<pcl::PointXYZ>& out, std::string& why) {
  out.clear();
  const sensor_msgs::PointField* fx = findField(msg, "x");
  const sensor_msgs::PointField* fy = findField(msg, "y");
  const sensor_msgs::PointField* fz = findField(msg, "z");
  using F = sensor_msgs::PointField;
  if (!fx || !fy || !fz || fx->datatype != F::FLOAT32 || fy->datatype != F::FLOAT32 || fz->datatype != F::FLOAT32) {
    why = "cloud lacks FLOAT32 fields x, y, z";
    return false;
  }
  if (msg.is_bigendian) {
    why = "big-endian clouds are not supported";
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  const std::size_t step = msg.point_step;
  const sensor_msgs::PointField* fr = findField(msg, "range");
  std::size_t need = 0;
  for (const auto* f : {fx, fy, fz, fr})
    if (f) need = std::max<std::size_t>(need, f->offset + fieldSize(f->datatype));
  if (need > step || msg.row_step < msg.width * step || msg.data.size() < static_cast<std::size_t>(msg.row_step) * msg.height) {
    why = "cloud buffer is smaller than width x height x point_step";
    return false;
  }
  out.resize(n);
  out.width = msg.width;
  out.height = msg.height;
  out.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t k = 0;
  for (uint32_t row = 0; row < msg.height; ++row) {
    const uint8_t* base = msg.data.data() + static_cast<std::size_t>(row) * msg.row_step;
    for (uint32_t col = 0; col < msg.width; ++col, ++k) {
      const uint8_t* p = base + col * step;
      auto& q = out.points[k];
      if (fr && rangeIsZero(p + fr->offset, fr->datatype)) {
        q.x = q.y = q.z = nan;
        continue;
      }
      std::memcpy(&q.x, p + fx->offset, 4);
      std::memcpy(&q.y, p + fy->offset, 4);
      std::memcpy(&q.z, p + fz->offset, 4);
    }
  }
  return true;
}

void writeCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std_msgs::Header& header,
                sensor_msgs::PointCloud2& msg) {
  msg.header = header;
  msg.height = 1;
  msg.width = static_cast<uint32_t>(cloud.size());
  msg.fields.resize(3);
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    msg.fields[i].name = names[i];
    msg.fields[i].offset = 4 * i;
    msg.fields[i].datatype = sensor_msgs::PointField::FLOAT32;
    msg.fields[i].count = 1;
  }
  msg.is_bigendian = false;
  msg.point_step = 12;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.resize(static_cast<std::size_t>(msg.row_step));
  uint8_t* p = msg.data.data();
  for (const auto& q : cloud.points) {
    std::memcpy(p, &q.x, 4);
    std::memcpy(p + 4, &q.y, 4);
    std::memcpy(p + 8, &q.z, 4);
    p += 12;
  }
}

}  // namespace coverage_nav
