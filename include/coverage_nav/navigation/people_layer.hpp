// People layer: the predicted paths of tracked moving people and machines (people/tracks,
// coverage_nav/TrackArray) painted lethal, so that the local plans keep out of them, as
// social_navigation_layers' layers keep plans off people (ours: a swept disc, not a Gaussian).
//
// Each track, while younger than `stale_after`, is predicted to now at constant velocity and
// swept on for `horizon` s: every cell whose centre lies within the track's radius + `margin`
// (plus half a cell, so that a thin path still marks the cells it crosses) of that segment is
// lethal. Listed before the inflation layer, the path is inflated like a wall: the robot's
// centre keeps its inscribed radius off it (253) and the cost falls off beyond. Lethal rather
// than a decaying cost along the path: DWA weighs costs lightly (occdist_scale 0.01) and would
// drive through a merely expensive path; only lethal and inscribed cells keep the footprint out.
// A track that leaves (not in the next message) or goes stale is cleared at the next update.
// ROS-free: the ROS side transforms the tracks into the costmap's frame and sets the time.
#pragma once

#include <string>
#include <vector>

#include "coverage_nav/navigation/layers.hpp"

namespace coverage_nav {
namespace nav {

/** People layer parameters (our names; units in the comments). */
struct PeopleLayerParams {
  double horizon = 2.0;      // s, each path is predicted this far ahead of now
  double stale_after = 0.5;  // s, a track older than this is cleared (no message since)
  double margin = 0.1;       // m, added to each track's radius (the lidar sees half a body)
  double max_speed = 3.0;    // m/s, faster velocities are cut to this (a bogus one paints no wall)
};

/** Why the parameters cannot be used: "" when they can (names the parameter at fault). */
std::string checkPeopleLayerParams(const PeopleLayerParams& p);

/** One tracked mover (fields named as in coverage_nav/Track). */
struct MovingTrack {
  unsigned id = 0;
  double x = 0.0, y = 0.0;    // m, position at `stamp`
  double vx = 0.0, vy = 0.0;  // m/s
  double radius = 0.0;        // m
  double stamp = 0.0;         // s
};

/** Why a track cannot be used: "" when it can; else names the field ("vx is nan"). */
std::string checkTrack(const MovingTrack& t);

class PeopleLayer : public Layer {
 public:
  explicit PeopleLayer(const PeopleLayerParams& p) : params_(p) {}
  /**
   * Replaces the tracks with one message's (all moving tracks at once: a track not in it has
   * left), given in a frame whose pose in the costmap's global frame is `frame`. Tracks that
   * checkTrack refuses, or stamped more than stale_after before or after `now`, are left out;
   * their reasons come back, one per track ("track 3: velocity.x is nan").
   */
  std::vector<std::string> setTracks(const std::vector<MovingTrack>& tracks, double now,
                                     const Pose2D& frame = {});
  /** The time (s) the next update predicts the paths for; older tracks go stale then. */
  void setTime(double now) { now_ = now; }
  const PeopleLayerParams& params() const { return params_; }
  /** Tracks painted by the last update (stale and off-grid ones are not). */
  size_t paintedTracks() const { return capsules_.size(); }

  void matchSize(const Costmap2D& master) override;
  void updateBounds(const Costmap2D& master, CellBounds& bounds) override;
  void updateCosts(Costmap2D& master, const CellBounds& bounds) override;
  /** Forgets the tracks (clear costmaps: they are sensor data; the next message brings them back). */
  void reset() override;

 private:
  /** A track's predicted path: the segment a -> b, swept by a disc of `radius`; its cells. */
  struct Capsule {
    Point2D a, b;
    double radius = 0.0;
    CellBounds cells;
  };
  /** The track's path from now to now + horizon; false when it is stale. */
  bool predict(const MovingTrack& t, Capsule& out) const;
  /** Cells of the grid that the capsule may touch (clipped; empty when it lies off the grid). */
  static CellBounds cellsOf(const Costmap2D& master, const Capsule& c);
  static void paint(Costmap2D& master, const Capsule& c, const CellBounds& bounds);

  PeopleLayerParams params_;
  std::vector<MovingTrack> tracks_;
  std::vector<Capsule> capsules_;  // what the last updateBounds predicted (painted in updateCosts)
  CellBounds painted_;             // their cells, cleared by the next update
  double now_ = 0.0;
};

}  // namespace nav
}  // namespace coverage_nav
