// The parameter server's view of a namespace as a ParamValue tree (param_tree.hpp): one
// getParam of the whole namespace at start-up, so that the readers can list what they did
// not use. Header-only, for the ROS nodes (move_base, the localizer).
#pragma once

#include <ros/ros.h>

#include <string>

#include "coverage_nav/navigation/param_tree.hpp"

namespace coverage_nav {

inline ParamValue fromXmlRpc(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return ParamValue(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt: return ParamValue(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: return ParamValue(static_cast<double>(v));
    case XmlRpc::XmlRpcValue::TypeString: return ParamValue(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      std::vector<ParamValue> items;
      for (int k = 0; k < v.size(); ++k) items.push_back(fromXmlRpc(v[k]));
      return ParamValue::makeList(std::move(items));
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      ParamValue m = ParamValue::makeMap();
      for (auto it = v.begin(); it != v.end(); ++it) m.map[it->first] = fromXmlRpc(it->second);
      return m;
    }
    default: {
      ParamValue other;  // dates and binary blobs: not a parameter any reader takes
      other.type = ParamValue::Type::String;
      other.s = "<unsupported XmlRpc value>";
      return other;
    }
  }
}

/** Everything under `ns` ("/move_base"); an empty map when nothing is set there. */
inline ParamValue snapshotParams(const std::string& ns) {
  XmlRpc::XmlRpcValue v;
  if (!ros::param::get(ns, v)) return ParamValue::makeMap();
  return fromXmlRpc(v);
}

}  // namespace coverage_nav
