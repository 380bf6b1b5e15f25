#include "coverage_nav/navigation/footprint.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace coverage_nav {
namespace nav {
namespace {

// Small recursive-descent reader for nested lists of numbers.
class ListReader {
 public:
  explicit ListReader(const std::string& t) : t_(t) {}

  bool expect(char c) {
    skipSpace();
    if (pos_ < t_.size() && t_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool peek(char c) {
    skipSpace();
    return pos_ < t_.size() && t_[pos_] == c;
  }
  bool number(double& v) {
    skipSpace();
    const char* begin = t_.c_str() + pos_;
    char* end = nullptr;
    v = std::strtod(begin, &end);
    if (end == begin || !std::isfinite(v)) return false;
    pos_ += static_cast<size_t>(end - begin);
    return true;
  }
  bool atEnd() {
    skipSpace();
    return pos_ >= t_.size();
  }
  size_t pos() const { return pos_; }

 private:
  void skipSpace() {
    while (pos_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[pos_]))) ++pos_;
  }
  const std::string& t_;
  size_t pos_ = 0;
};

bool fail(std::string& error, const std::string& why, size_t pos) {
  error = why + " at character " + std::to_string(pos);
  return false;
}

}  // namespace

bool parseFootprint(const std::string& text, Polygon& out, std::string& error) {
  out.clear();
  ListReader r(text);
  if (!r.expect('[')) return fail(error, "footprint must start with '['", r.pos());
  while (true) {
    Point2D p;
    if (!r.expect('[')) return fail(error, "expected '[' opening a point [x, y]", r.pos());
    if (!r.number(p.x)) return fail(error, "expected a number for x", r.pos());
    if (!r.expect(',')) return fail(error, "expected ',' between x and y", r.pos());
    if (!r.number(p.y)) return fail(error, "expected a number for y", r.pos());
    if (!r.expect(']')) return fail(error, "expected ']' closing a point (points are [x, y])", r.pos());
    out.push_back(p);
    if (r.expect(',')) continue;
    if (r.expect(']')) break;
    return fail(error, "expected ',' or ']' after a point", r.pos());
  }
  if (!r.atEnd()) return fail(error, "unexpected text after the footprint", r.pos());
  if (out.size() < 3) {
    error = "footprint needs at least 3 points, got " + std::to_string(out.size());
    return false;
  }
  return true;
}

Polygon circleFootprint(double radius) {
  Polygon p;
  constexpr int kSides = 16;
  for (int i = 0; i < kSides; ++i) {
    const double a = 2.0 * M_PI * i / kSides;
    p.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return p;
}

Polygon padFootprint(const Polygon& footprint, double padding) {
  Polygon out = footprint;
  for (auto& p : out) {
    p.x += (p.x >= 0.0 ? padding : -padding);
    p.y += (p.y >= 0.0 ? padding : -padding);
  }
  return out;
}

double inscribedRadius(const Polygon& fp) {
  double best = INFINITY;
  for (size_t i = 0; i < fp.size(); ++i) {
    const Point2D& a = fp[i];
    const Point2D& b = fp[(i + 1) % fp.size()];
    // Distance from the origin to segment ab.
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? -(a.x * dx + a.y * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, std::hypot(a.x + t * dx, a.y + t * dy));
  }
  return fp.empty() ? 0.0 : best;
}

double circumscribedRadius(const Polygon& fp) {
  double best = 0.0;
  for (const auto& p : fp) best = std::max(best, std::hypot(p.x, p.y));
  return best;
}

Polygon placeFootprint(const Polygon& fp, const Pose2D& pose) {
  Polygon out(fp.size());
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (size_t i = 0; i < fp.size(); ++i)
    out[i] = {pose.x + c * fp[i].x - s * fp[i].y, pose.y + s * fp[i].x + c * fp[i].y};
  return out;
}

}  // namespace nav
}  // namespace coverage_nav
