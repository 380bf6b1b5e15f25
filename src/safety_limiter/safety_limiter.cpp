// Safety limiter core: protective fields, braking model, priority mux, decision.
// See include/coverage_nav/safety_limiter.h for the model.
#include "coverage_nav/safety_limiter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

namespace coverage_nav {
namespace safety {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
// A turn of radius above this is driven as a straight line (over the fields' few metres
// the heading change is < 1e-3 rad, the lateral error < 1 mm).
constexpr double kStraightRadius = 1e4;

double sgn(double x) { return x < 0.0 ? -1.0 : 1.0; }

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

double polygonArea(const Polygon& poly) {
  double a = 0.0;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    a += poly[j].x() * poly[i].y() - poly[i].x() * poly[j].y();
  return 0.5 * a;
}

double segmentDistance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

}  // namespace

bool Twist2::finite() const { return std::isfinite(v) && std::isfinite(w); }

bool validate(const FieldParams& p, std::string& why) {
  if (p.footprint.size() < 3) {
    why = "footprint: needs >= 3 points";
    return false;
  }
  for (const Vec2& q : p.footprint)
    if (!q.allFinite()) {
      why = "footprint: a point is not finite";
      return false;
    }
  if (!(std::abs(polygonArea(p.footprint)) > 1e-6)) {
    why = "footprint: zero area";
    return false;
  }
  const std::pair<const char*, double> positive[] = {{"acc_lim_x", p.acc_lim_x}, {"acc_lim_theta", p.acc_lim_theta},
                                                     {"max_vel_x", p.max_vel_x}, {"max_vel_theta", p.max_vel_theta}};
  for (const auto& [name, value] : positive)
    if (!(value > 0.0 && std::isfinite(value))) {
      why = std::string(name) + ": must be > 0";
      return false;
    }
  const std::pair<const char*, double> nonneg[] = {
      {"footprint_padding", p.footprint_padding}, {"brake_decel", p.brake_decel},
      {"brake_decel_theta", p.brake_decel_theta}, {"latency", p.latency}, {"stop_margin", p.stop_margin},
      {"slow_margin", p.slow_margin}, {"trans_stopped_vel", p.trans_stopped_vel},
      {"rot_stopped_vel", p.rot_stopped_vel}};
  for (const auto& [name, value] : nonneg)
    if (!(value >= 0.0 && std::isfinite(value))) {
      why = std::string(name) + ": must be >= 0";
      return false;
    }
  if (!(p.slow_min_scale >= 0.0 && p.slow_min_scale <= 1.0)) {
    why = "slow_min_scale: must be in [0, 1]";
    return false;
  }
  return true;
}

bool pointInPolygon(const Polygon& poly, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

double distanceToPolygon(const Polygon& poly, const Vec2& p) {
  if (pointInPolygon(poly, p)) return 0.0;
  double d = kInf;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) d = std::min(d, segmentDistance(poly[j], poly[i], p));
  return d;
}

// ---------------------------------------------------------------------------------------
// Protective fields

ProtectiveFields::ProtectiveFields(const FieldParams& p) : p_(p) {
  const double pad = p.footprint_padding;
  for (const Vec2& q : p.footprint) {
    const Vec2 padded(q.x() + (q.x() > 0 ? pad : q.x() < 0 ? -pad : 0.0),
                      q.y() + (q.y() > 0 ? pad : q.y() < 0 ? -pad : 0.0));
    fp_.push_back(padded);
    rc_ = std::max(rc_, padded.norm());
  }
}

double ProtectiveFields::brakeDecel() const { return p_.brake_decel > 0.0 ? p_.brake_decel : p_.acc_lim_x; }
double ProtectiveFields::brakeDecelTheta() const {
  return p_.brake_decel_theta > 0.0 ? p_.brake_decel_theta : p_.acc_lim_theta;
}

bool ProtectiveFields::moving(const Twist2& u) const {
  return std::abs(u.v) >= std::max(p_.trans_stopped_vel, 1e-9) || std::abs(u.w) >= std::max(p_.rot_stopped_vel, 1e-9);
}

double ProtectiveFields::brakingTime(const Twist2& u) const {
  return std::max(std::abs(u.v) / brakeDecel(), std::abs(u.w) / brakeDecelTheta());
}

double ProtectiveFields::brakingDistance(const Twist2& u) const {
  const double sigma = std::abs(u.v) + rc_ * std::abs(u.w);
  return sigma * (p_.latency + 0.5 * brakingTime(u));
}

double ProtectiveFields::stopDistance(const Twist2& u) const {
  return moving(u) ? brakingDistance(u) + p_.stop_margin : 0.0;
}

double ProtectiveFields::slowDistance(const Twist2& u) const {
  return moving(u) ? stopDistance(u) + p_.slow_margin : 0.0;
}

double ProtectiveFields::contactDistance(const Twist2& u, const Vec2& p) const {
  if (!moving(u)) return kInf;
  if (pointInPolygon(fp_, p)) return 0.0;
  const double av = std::abs(u.v), aw = std::abs(u.w);
  const double sigma = av + rc_ * aw;
  const std::size_t n = fp_.size();
  if (aw * kStraightRadius <= av) {
    // Straight: in the robot's frame the return slides along -x (forward) or +x (reverse);
    // contact where that line first crosses an edge.
    const double s = sgn(u.v);
    double best = kInf;
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vec2& a = fp_[j];
      const Vec2& b = fp_[i];
      if ((a.y() - p.y()) * (b.y() - p.y()) > 0.0 || a.y() == b.y()) continue;
      const double t = (p.y() - a.y()) / (b.y() - a.y());
      const double m = s * (p.x() - (a.x() + t * (b.x() - a.x())));
      if (m >= 0.0) best = std::min(best, m);
    }
    return best * sigma / av;  // distance driven -> sweep length
  }
  // Arc about the instantaneous centre of rotation c = (0, v / w): the return circles c by
  // -theta; contact where that circle first meets an edge.
  const Vec2 c(0.0, u.v / u.w);
  const Vec2 q = p - c;
  const double rho2 = q.squaredNorm();
  const double beta = std::atan2(q.y(), q.x());
  const double s = sgn(u.w);
  double best = kInf;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = fp_[j] - c;
    const Vec2 d = fp_[i] - fp_[j];
    const double A = d.squaredNorm();
    if (A <= 0.0) continue;
    const double B = 2.0 * a.dot(d);
    const double C = a.squaredNorm() - rho2;
    const double disc = B * B - 4.0 * A * C;
    if (disc < 0.0) continue;
    const double sq = std::sqrt(disc);
    for (const double t : {(-B - sq) / (2.0 * A), (-B + sq) / (2.0 * A)}) {
      if (t < 0.0 || t > 1.0) continue;
      const Vec2 e = a + t * d;
      double phi = std::fmod(s * (beta - std::atan2(e.y(), e.x())), kTwoPi);
      if (phi < 0.0) phi += kTwoPi;
      best = std::min(best, phi);
    }
  }
  return best * sigma / aw;  // heading change -> sweep length
}

bool ProtectiveFields::inStopField(const Twist2& u, const Vec2& p) const {
  return moving(u) && contactDistance(u, p) <= stopDistance(u);
}

bool ProtectiveFields::inSlowField(const Twist2& u, const Vec2& p) const {
  return moving(u) && contactDistance(u, p) <= slowDistance(u);
}

double ProtectiveFields::slowScale(const Twist2& u, double contact) const {
  if (!moving(u)) return 1.0;
  const double ds = stopDistance(u), dw = slowDistance(u);
  if (!(contact <= dw)) return 1.0;
  if (contact <= ds || dw <= ds) return p_.slow_min_scale;
  return p_.slow_min_scale + (1.0 - p_.slow_min_scale) * (contact - ds) / (dw - ds);
}

Twist2 ProtectiveFields::clampToLimits(const Twist2& u) const {
  const double k = std::max({1.0, std::abs(u.v) / p_.max_vel_x, std::abs(u.w) / p_.max_vel_theta});
  return {u.v / k, u.w / k};
}

std::string ProtectiveFields::fieldName(const Twist2& u) const {
  if (!moving(u)) return "none";
  if (std::abs(u.v) < p_.trans_stopped_vel) return u.w > 0.0 ? "rotate_left" : "rotate_right";
  std::string name = u.v > 0.0 ? "front" : "rear";
  if (std::abs(u.w) >= p_.rot_stopped_vel) name += u.w > 0.0 ? "_left" : "_right";
  return name;
}

// ---------------------------------------------------------------------------------------
// Mux

bool TwistMux::validate(const std::vector<MuxInput>& inputs, std::string& why) {
  if (inputs.empty()) {
    why = "topics: no input";
    return false;
  }
  std::set<std::string> names, topics;
  for (const MuxInput& in : inputs) {
    if (in.name.empty() || in.topic.empty()) {
      why = "topics: every input needs a name and a topic";
      return false;
    }
    if (!names.insert(in.name).second || !topics.insert(in.topic).second) {
      why = "topics: input '" + in.name + "' (" + in.topic + ") repeats a name or a topic";
      return false;
    }
    if (!(in.timeout > 0.0) || !std::isfinite(in.timeout)) {
      why = "topics: input '" + in.name + "' needs a timeout > 0";
      return false;
    }
  }
  return true;
}

TwistMux::TwistMux(std::vector<MuxInput> inputs) : inputs_(std::move(inputs)), slots_(inputs_.size()) {}

bool TwistMux::push(std::size_t index, const Twist2& cmd, double now) {
  if (index >= slots_.size()) return false;
  if (!cmd.finite()) {
    ++rejected_;
    return false;
  }
  slots_[index] = {cmd, now};
  return true;
}

int TwistMux::select(double now) const {
  int best = -1;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const double age = now - slots_[i].stamp;
    if (!(age >= 0.0 && age < inputs_[i].timeout)) continue;  // a stamp from the future: a clock jump, not live
    if (best < 0 || inputs_[i].priority > inputs_[best].priority ||
        (inputs_[i].priority == inputs_[best].priority && slots_[i].stamp > slots_[best].stamp))
      best = static_cast<int>(i);
  }
  return best;
}

// ---------------------------------------------------------------------------------------
// Scans

void scanReturns(const ScanGeometry& g, const std::vector<float>& ranges, std::vector<Vec2>& out) {
  out.clear();
  out.reserve(ranges.size());
  const double c0 = std::cos(g.mount_yaw), s0 = std::sin(g.mount_yaw);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double r = ranges[i];
    if (!std::isfinite(r) || r < g.range_min || r > g.range_max) continue;
    const double a = g.angle_min + static_cast<double>(i) * g.angle_increment;
    const double x = r * std::cos(a), y = r * std::sin(a);
    out.emplace_back(g.mount_x + c0 * x - s0 * y, g.mount_y + s0 * x + c0 * y);
  }
}

// ---------------------------------------------------------------------------------------
// Decision

const char* stateName(State s) {
  switch (s) {
    case State::kClear: return "clear";
    case State::kSlow: return "slow";
    case State::kStop: return "stop";
    case State::kStale: return "stale";
    case State::kBlind: return "blind";
    case State::kNoInput: return "no_input";
  }
  return "?";
}

SafetyLimiter::SafetyLimiter(const FieldParams& fields, const LimiterParams& params) : fields_(fields), p_(params) {}

void SafetyLimiter::setScan(const std::vector<Vec2>& returns, double stamp, bool valid, const std::string& why) {
  returns_ = returns;
  scan_stamp_ = stamp;
  scan_valid_ = valid;
  scan_why_ = why;
  have_scan_ = true;
}

void SafetyLimiter::setOdom(const Twist2& current, double stamp) {
  current_ = current.finite() ? current : Twist2{};
  odom_stamp_ = current.finite() ? stamp : -kInf;  // non-finite odometry: as if none came
  have_odom_ = true;
}

Decision SafetyLimiter::evaluate(double now, const Twist2* cmd) {
  Decision d;
  const ProtectiveFields& f = fields_;
  if (cmd) d.cmd_in = f.clampToLimits(*cmd);
  d.field = f.fieldName(d.cmd_in);
  d.scan_age = have_scan_ ? now - scan_stamp_ : kInf;
  d.odom_age = have_odom_ ? now - odom_stamp_ : kInf;

  // The return nearest the footprint, for the state (whatever the decision).
  if (have_scan_ && scan_valid_) {
    for (const Vec2& p : returns_) {
      const double c = distanceToPolygon(f.footprint(), p);
      if (c < d.nearest_clearance) {
        d.nearest_clearance = c;
        d.nearest_range = p.norm();
        d.nearest_bearing = std::atan2(p.y(), p.x());
      }
    }
  }

  auto halt = [&](State s, std::string why) {
    d.state = s;
    d.reason = std::move(why);
    d.scale = 0.0;
    d.cmd_out = Twist2{};
  };

  if (!have_scan_) {
    halt(State::kStale, "no scan yet");
  } else if (!(std::abs(d.scan_age) <= p_.scan_timeout)) {
    halt(State::kStale, fmt("scan %.2f s old (scan_timeout %.2f s)", d.scan_age, p_.scan_timeout));
  } else if (!have_odom_ || !std::isfinite(d.odom_age)) {
    halt(State::kStale, "no odometry yet");
  } else if (!(std::abs(d.odom_age) <= p_.odom_timeout)) {
    halt(State::kStale, fmt("odometry %.2f s old (odom_timeout %.2f s)", d.odom_age, p_.odom_timeout));
  } else if (!scan_valid_) {
    halt(State::kBlind, "scan unusable: " + scan_why_);
  } else if (static_cast<int>(returns_.size()) < std::max(1, p_.min_valid_returns)) {
    halt(State::kBlind, fmt("scan has %.0f valid returns (min_valid_returns %.0f)", static_cast<double>(returns_.size()),
                            static_cast<double>(std::max(1, p_.min_valid_returns))));
  } else if (!cmd) {
    halt(State::kNoInput, "no live input");
  } else {
    const Twist2& uc = d.cmd_in;
    const Twist2& uo = current_;
    const bool mc = f.moving(uc), mo = f.moving(uo);
    const double ds_c = f.stopDistance(uc), dw_c = f.slowDistance(uc);
    const double ds_o = f.stopDistance(uo), dw_o = f.slowDistance(uo);
    // Returns farther than the footprint's reach plus the longer slow field cannot be touched.
    const double reach = f.circumscribedRadius() + std::max(dw_c, dw_o);
    double contact_c = kInf, contact_o = kInf;
    if (mc || mo) {
      for (const Vec2& p : returns_) {
        if (p.squaredNorm() > reach * reach) continue;
        if (mc) contact_c = std::min(contact_c, f.contactDistance(uc, p));
        if (mo) contact_o = std::min(contact_o, f.contactDistance(uo, p));
      }
    }
    auto decidedBy = [&](bool current) {
      d.field = f.fieldName(current ? uo : uc);
      d.field_source = current ? "current" : "command";
      d.stop_distance = current ? ds_o : ds_c;
      d.slow_distance = current ? dw_o : dw_c;
      d.free_distance = current ? contact_o : contact_c;
    };
    const bool stop_o = mo && contact_o <= ds_o, stop_c = mc && contact_c <= ds_c;
    if (stop_o || stop_c) {
      decidedBy(stop_o);
      halt(State::kStop, fmt("return at %.2f m of sweep in the stop field (%.2f m) of the ", d.free_distance,
                             d.stop_distance) + d.field_source + " twist (" + d.field + ")");
    } else {
      const double sc_c = f.slowScale(uc, contact_c), sc_o = f.slowScale(uo, contact_o);
      d.scale = std::min(sc_c, sc_o);
      decidedBy(sc_o < sc_c);
      if (d.scale < 1.0) {
        d.state = State::kSlow;
        d.reason = fmt("return at %.2f m of sweep in the slow field (%.2f..%.2f m) of the ", d.free_distance,
                       d.stop_distance, d.slow_distance) + d.field_source + " twist (" + d.field + ")";
      } else {
        d.state = State::kClear;
        d.reason = "clear";
      }
      d.cmd_out = {d.scale * uc.v, d.scale * uc.w};
    }
  }
  account(d, now);
  return d;
}

void SafetyLimiter::account(const Decision& d, double now) {
  const bool limiting = d.state == State::kStop || d.state == State::kSlow || d.state == State::kStale ||
                        d.state == State::kBlind;
  const State kind = limiting && fields_.moving(d.cmd_in) ? d.state : State::kClear;
  const double dt = std::isfinite(last_eval_) ? std::clamp(now - last_eval_, 0.0, 1.0) : 0.0;
  if (last_intervention_ == State::kSlow) counters_.slow_time += dt;
  else if (last_intervention_ != State::kClear) counters_.stop_time += dt;
  if (kind != last_intervention_) {
    if (kind == State::kStop) ++counters_.stops;
    else if (kind == State::kSlow) ++counters_.slowdowns;
    else if (kind == State::kStale) ++counters_.stale_stops;
    else if (kind == State::kBlind) ++counters_.blind_stops;
  }
  last_intervention_ = kind;
  last_eval_ = now;
}

}  // namespace safety
}  // namespace coverage_nav
