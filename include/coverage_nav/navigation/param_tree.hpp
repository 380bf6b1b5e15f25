// A ROS-free snapshot of one node's parameter namespace, read with ROS 1 names and
// bookkeeping: every name a reader takes is marked used, so that what a configuration sets
// and the node does not use can be listed in one start-up warning ("ignored parameters: ..."),
// and a value the node does not implement is refused or listed, never silently replaced.
// Header-only: move_base (navigation) and the localizer share it; the ROS side fills the tree
// from the parameter server (param_tree_ros.hpp), the gtests build trees by hand.
#pragma once

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace coverage_nav {

/** A parameter that cannot be used; the node refuses to start with this message. */
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/** One value of the parameter server: a scalar, a list, or a namespace (map). */
struct ParamValue {
  enum class Type { None, Bool, Int, Double, String, List, Map };
  Type type = Type::None;
  bool b = false;
  long i = 0;
  double d = 0.0;
  std::string s;
  std::vector<ParamValue> list;
  std::map<std::string, ParamValue> map;

  ParamValue() = default;
  ParamValue(bool v) : type(Type::Bool), b(v) {}                     // NOLINT(runtime/explicit)
  ParamValue(int v) : type(Type::Int), i(v) {}                       // NOLINT(runtime/explicit)
  ParamValue(long v) : type(Type::Int), i(v) {}                      // NOLINT(runtime/explicit)
  ParamValue(double v) : type(Type::Double), d(v) {}                 // NOLINT(runtime/explicit)
  ParamValue(const char* v) : type(Type::String), s(v) {}            // NOLINT(runtime/explicit)
  ParamValue(std::string v) : type(Type::String), s(std::move(v)) {}  // NOLINT(runtime/explicit)
  static ParamValue makeList(std::vector<ParamValue> items) {
    ParamValue v;
    v.type = Type::List;
    v.list = std::move(items);
    return v;
  }
  static ParamValue makeMap() {
    ParamValue v;
    v.type = Type::Map;
    return v;
  }

  bool isNumber() const { return type == Type::Int || type == Type::Double; }
  double number() const { return type == Type::Int ? static_cast<double>(i) : d; }

  /** The value at "a/b/c" below this map, or nullptr. */
  const ParamValue* find(const std::string& path) const {
    const ParamValue* v = this;
    std::istringstream parts(path);
    std::string part;
    while (std::getline(parts, part, '/')) {
      if (part.empty()) continue;
      if (v->type != Type::Map) return nullptr;
      const auto it = v->map.find(part);
      if (it == v->map.end()) return nullptr;
      v = &it->second;
    }
    return v;
  }

  /** Sets "a/b/c" (making the namespaces on the way), as `rosparam set` would. */
  ParamValue& set(const std::string& path, ParamValue value) {
    ParamValue* v = this;
    std::istringstream parts(path);
    std::string part;
    while (std::getline(parts, part, '/')) {
      if (part.empty()) continue;
      if (v->type != Type::Map) *v = makeMap();
      v = &v->map[part];
    }
    *v = std::move(value);
    return *v;
  }

  /** YAML-like text of the value (messages, --print-params). */
  std::string text() const {
    std::ostringstream os;
    switch (type) {
      case Type::None: os << "~"; break;
      case Type::Bool: os << (b ? "true" : "false"); break;
      case Type::Int: os << i; break;
      case Type::Double: os << d; break;
      case Type::String: os << s; break;
      case Type::List:
        os << "[";
        for (size_t k = 0; k < list.size(); ++k) os << (k ? ", " : "") << list[k].text();
        os << "]";
        break;
      case Type::Map: {
        os << "{";
        bool first = true;
        for (const auto& kv : map) os << (first ? "" : ", ") << kv.first << ": " << kv.second.text(), first = false;
        os << "}";
        break;
      }
    }
    return os.str();
  }
};

/** Joins namespace parts: join("a/b", "c") == "a/b/c", join("", "c") == "c". */
inline std::string joinName(const std::string& ns, const std::string& name) {
  if (ns.empty()) return name;
  if (name.empty()) return ns;
  return ns + "/" + name;
}

/** The namespace above "a/b/c": "a/b" ("" at the top). */
inline std::string parentName(const std::string& path) {
  const auto k = path.rfind('/');
  return k == std::string::npos ? std::string() : path.substr(0, k);
}

/**
 * Reads a node's namespace (a ParamValue map) and remembers what it read. Paths are relative
 * to the node's namespace ("DWAPlannerROS/max_vel_x"); messages name them in full
 * ("/move_base/DWAPlannerROS/max_vel_x"). Type mismatches are refused (roscpp would silently
 * fall back to the default): an int is a number, a whole double an int, nothing else converts.
 */
class ParamReader {
 public:
  ParamReader(ParamValue root, std::string node_ns) : root_(std::move(root)), ns_(std::move(node_ns)) {
    if (root_.type != ParamValue::Type::Map) root_ = ParamValue::makeMap();
    while (ns_.size() > 1 && ns_.back() == '/') ns_.pop_back();
  }

  const std::string& nodeNamespace() const { return ns_; }
  const ParamValue& root() const { return root_; }
  /** The full name of a relative path, as the parameter server knows it. */
  std::string fullName(const std::string& path) const { return ns_ == "/" ? "/" + path : ns_ + "/" + path; }

  bool has(const std::string& path) const { return root_.find(path) != nullptr; }
  /** The value without marking it used (nullptr when absent). */
  const ParamValue* peek(const std::string& path) const { return root_.find(path); }
  /** The value, marked used (nullptr when absent). */
  const ParamValue* get(const std::string& path) {
    const ParamValue* v = root_.find(path);
    if (v) markUsed(path);
    return v;
  }

  double number(const std::string& path, double fallback) {
    const ParamValue* v = get(path);
    if (!v) return fallback;
    if (!v->isNumber() || !std::isfinite(v->number())) throw ConfigError(fullName(path) + ": must be a finite number, got '" + v->text() + "'");
    return v->number();
  }
  int integer(const std::string& path, int fallback) {
    const ParamValue* v = get(path);
    if (!v) return fallback;
    if (v->type == ParamValue::Type::Int) return static_cast<int>(v->i);
    if (v->type == ParamValue::Type::Double && std::isfinite(v->d) && v->d == std::floor(v->d)) return static_cast<int>(v->d);
    throw ConfigError(fullName(path) + ": must be an integer, got '" + v->text() + "'");
  }
  bool flag(const std::string& path, bool fallback) {
    const ParamValue* v = get(path);
    if (!v) return fallback;
    if (v->type != ParamValue::Type::Bool) throw ConfigError(fullName(path) + ": must be true or false, got '" + v->text() + "'");
    return v->b;
  }
  std::string text(const std::string& path, const std::string& fallback) {
    const ParamValue* v = get(path);
    if (!v) return fallback;
    if (v->type != ParamValue::Type::String) throw ConfigError(fullName(path) + ": must be a string, got '" + v->text() + "'");
    return v->s;
  }

  /**
   * The path a parameter `name` is found at searching upwards from namespace `ns` (roscpp's
   * searchParam within this node's namespace: ns/name, then parent(ns)/name, ..., name);
   * "" when none.
   */
  std::string search(const std::string& ns, const std::string& name) const {
    std::string at = ns;
    while (true) {
      const std::string path = joinName(at, name);
      if (has(path)) return path;
      if (at.empty()) return "";
      at = parentName(at);
    }
  }

  /**
   * A renamed parameter (nav_core::loadParameterWithDeprecation): `current` wins; else the
   * deprecated `old`, with the warning the real node prints. Both are paths in namespace `ns`.
   */
  template <class Read>
  auto renamed(const std::string& ns, const std::string& current, const std::string& old, Read read)
      -> decltype(read(std::string())) {
    const std::string cur = joinName(ns, current), dep = joinName(ns, old);
    if (has(cur)) {
      if (has(dep)) note(dep, "deprecated name; " + current + " is set and wins");
      return read(cur);
    }
    if (has(dep)) warn("Parameter " + old + " is deprecated. Please use the name " + current + " instead.");
    return read(dep);
  }
  double renamedNumber(const std::string& ns, const std::string& current, const std::string& old, double fallback) {
    return renamed(ns, current, old, [&](const std::string& p) { return number(p, fallback); });
  }

  /**
   * A parameter whose only implemented value is `implemented`: absent or equal, it is used;
   * any other value is listed among the ignored parameters with the reason.
   */
  void fixed(const std::string& path, const ParamValue& implemented, const std::string& why = "") {
    const ParamValue* v = peek(path);
    if (!v) return;
    const bool same = (v->isNumber() && implemented.isNumber()) ? v->number() == implemented.number()
                                                                : v->text() == implemented.text() && v->type == implemented.type;
    if (same) markUsed(path);
    else note(path, "only " + implemented.text() + " is implemented" + (why.empty() ? "" : ": " + why));
  }

  /** Marks a path (and all below it) used. */
  void markUsed(const std::string& path) { used_.insert(path); }
  /** Says why a parameter is not used (kept in the ignored list, with the reason). */
  void note(const std::string& path, const std::string& why) {
    if (has(path)) notes_[path] = why;
  }
  /** A start-up warning (printed in order, before the ignored list). */
  void warn(const std::string& text) { warnings_.push_back(text); }
  const std::vector<std::string>& warnings() const { return warnings_; }

  /** Every parameter set under the namespace that no reader used, sorted, each with its reason. */
  std::vector<std::string> ignored() const {
    std::vector<std::string> out;
    collect(root_, "", out);
    return out;
  }
  /** The one start-up warning listing them ("" when there is none). */
  std::string ignoredWarning() const {
    const auto names = ignored();
    if (names.empty()) return "";
    std::string text = ns_ + ": ignored parameters (set, but not used by this node): ";
    for (size_t k = 0; k < names.size(); ++k) text += (k ? ", " : "") + names[k];
    return text;
  }

 private:
  bool isUsed(const std::string& path) const {
    for (std::string p = path;; p = parentName(p)) {
      if (used_.count(p) && !notes_.count(path)) return true;
      if (p.empty()) return false;
    }
  }
  void collect(const ParamValue& v, const std::string& path, std::vector<std::string>& out) const {
    if (v.type == ParamValue::Type::Map && !v.map.empty()) {
      for (const auto& kv : v.map) collect(kv.second, joinName(path, kv.first), out);
      return;
    }
    if (path.empty() || v.type == ParamValue::Type::Map || isUsed(path)) return;
    const auto n = notes_.find(path);
    out.push_back(path + (n == notes_.end() ? "" : " (" + v.text() + ": " + n->second + ")"));
  }

  ParamValue root_;
  std::string ns_;
  std::set<std::string> used_;
  std::map<std::string, std::string> notes_;
  std::vector<std::string> warnings_;
};

}  // namespace coverage_nav
