// Costmap layers as costmap_2d stacks them: static (the map), obstacle (sensor marking and
// raytrace clearing) and inflation (cost falling off with distance to lethal cells).
// A LayeredCostmap owns the master grid, asks each layer which cells it changed, resets
// those cells (plus the inflation margin) and lets the layers repaint them in order.
#pragma once

#include <memory>
#include <vector>

#include "coverage_nav/navigation/costmap.hpp"

namespace coverage_nav {
namespace nav {

class Layer {
 public:
  virtual ~Layer() = default;
  /** Master geometry changed (resize): reallocate own grids. */
  virtual void matchSize(const Costmap2D& master) { (void)master; }
  /** Rolling window moved: keep what stays inside. */
  virtual void shiftOrigin(const Costmap2D& master) { matchSize(master); }
  /** Adds to `bounds` (master cells) what changed since the last update. */
  virtual void updateBounds(const Costmap2D& master, CellBounds& bounds) = 0;
  /** Repaints master cells inside `bounds`. */
  virtual void updateCosts(Costmap2D& master, const CellBounds& bounds) = 0;
  /** Forgets all data (clear costmaps); marks everything dirty. */
  virtual void reset() {}
  /** Cells this layer needs repainted around a change (the inflation margin). */
  virtual int boundsPadding() const { return 0; }
};

/** Static layer parameters (costmap_2d names). */
struct StaticLayerParams {
  bool track_unknown_space = true;  // unknown map cells stay 255 (else free)
  int lethal_cost_threshold = 100;  // occupancy >= this is lethal
  int unknown_cost_value = -1;      // occupancy value that means unknown
  bool trinary_costmap = true;      // only free / lethal / unknown (else scaled)
};

class StaticLayer : public Layer {
 public:
  explicit StaticLayer(const StaticLayerParams& p) : params_(p) {}
  /**
   * The map (OccupancyGrid data, row-major from the origin cell) and the pose of the map
   * frame in the costmap's global frame (identity when they are the same frame).
   */
  void setMap(int nx, int ny, double resolution, double ox, double oy,
              const std::vector<int8_t>& occupancy, const Pose2D& map_in_global = {});
  /** Updates where the map frame lies in the global frame (moving map->odom). */
  void setMapPose(const Pose2D& map_in_global);
  bool hasMap() const { return has_map_; }
  const StaticLayerParams& params() const { return params_; }
  const Costmap2D& grid() const { return map_; }
  void matchSize(const Costmap2D& master) override;
  void updateBounds(const Costmap2D& master, CellBounds& bounds) override;
  void updateCosts(Costmap2D& master, const CellBounds& bounds) override;

 private:
  uint8_t translate(int8_t occupancy) const;
  bool sameGeometry(const Costmap2D& master) const;
  StaticLayerParams params_;
  Costmap2D map_;
  Pose2D map_pose_;
  bool has_map_ = false;
  bool dirty_ = false;
};

/** One sensor reading in the costmap's global frame. */
struct Observation {
  Point2D origin;                 // sensor position
  std::vector<Point2D> hits;      // returns: clear up to them, mark them
  std::vector<Point2D> free_ends; // rays that returned nothing (inf_is_valid): clear only
  double obstacle_range = 2.5;    // m, hits farther than this are not marked
  double raytrace_range = 3.0;    // m, rays are cleared up to this distance
  bool marking = true;
  bool clearing = true;
};

class ObstacleLayer : public Layer {
 public:
  explicit ObstacleLayer(bool track_unknown_space) : track_unknown_(track_unknown_space) {}
  void addObservation(Observation obs) { pending_.push_back(std::move(obs)); }
  /** Clears what lies outside the square of side `window` around (x, y) (clear_costmaps). */
  void resetOutside(double x, double y, double window);
  const Costmap2D& grid() const { return grid_; }
  bool trackUnknown() const { return track_unknown_; }
  void matchSize(const Costmap2D& master) override;
  void shiftOrigin(const Costmap2D& master) override;
  void updateBounds(const Costmap2D& master, CellBounds& bounds) override;
  void updateCosts(Costmap2D& master, const CellBounds& bounds) override;
  void reset() override;

 private:
  uint8_t defaultValue() const { return track_unknown_ ? kNoInformation : kFreeSpace; }
  void raytrace(const Observation& obs, const Point2D& end);
  void mark(const Observation& obs);
  /** Sets a cell, remembering its value before this update (first write only). */
  void write(int x, int y, uint8_t value);
  bool track_unknown_;
  Costmap2D grid_;
  struct Change {
    int index;
    uint8_t before;
  };
  std::vector<Change> changes_;  // cells written during this update, with their old value
  std::vector<uint8_t> written_; // per cell: already in changes_
  std::vector<Observation> pending_;
  bool dirty_all_ = false;
};

/** Inflation parameters (costmap_2d names) and the footprint radii they depend on. */
struct InflationParams {
  double inflation_radius = 0.55;    // m
  double cost_scaling_factor = 10.0; // 1/m
  double inscribed_radius = 0.4;     // m, from the footprint
  bool inflate_unknown = false;
};

class InflationLayer : public Layer {
 public:
  explicit InflationLayer(const InflationParams& p) : params_(p) {}
  /**
   * Cost at distance d (m) from the nearest lethal cell: 254 at 0, 253 within the
   * inscribed radius, 252 exp(-k (d - r_inscribed)) up to the inflation radius, then 0.
   */
  uint8_t costAt(double distance) const;
  const InflationParams& params() const { return params_; }
  void matchSize(const Costmap2D& master) override;
  void updateBounds(const Costmap2D& master, CellBounds& bounds) override;
  void updateCosts(Costmap2D& master, const CellBounds& bounds) override;
  void reset() override { dirty_all_ = true; }
  int boundsPadding() const override { return radius_cells_; }

 private:
  void buildTable(double resolution);
  /** Squared distances (cells^2) to the nearest lethal cell for the cells of `b`, into dist2_. */
  void distanceTransform(const Costmap2D& master, const CellBounds& b);
  InflationParams params_;
  std::vector<uint8_t> cost_by_d2_;  // cost at squared cell distance 0 .. radius_cells_^2 * 2
  double table_resolution_ = 0.0;
  int radius_cells_ = 0;
  // Scratch buffers of the distance transform, kept between updates (no reallocation).
  std::vector<uint16_t> up_, down_, column_;
  std::vector<int> dist2_, sites_;
  std::vector<double> breaks_;
  bool dirty_all_ = true;
};

class LayeredCostmap {
 public:
  /**
   * @param rolling_window the grid follows the robot (local costmap)
   * @param track_unknown_space cells no layer knows stay unknown (255) instead of free
   */
  LayeredCostmap(bool rolling_window, bool track_unknown_space)
      : rolling_(rolling_window), track_unknown_(track_unknown_space) {}
  void addLayer(std::shared_ptr<Layer> layer) { layers_.push_back(std::move(layer)); }
  void resize(int nx, int ny, double resolution, double origin_x, double origin_y);
  /** Re-centres a rolling window on the robot, then repaints what changed. */
  void update(double robot_x, double robot_y);
  /** Marks everything dirty and lets every layer forget its data. */
  void resetLayers();
  bool rollingWindow() const { return rolling_; }
  bool trackUnknown() const { return track_unknown_; }
  const Costmap2D& costmap() const { return master_; }
  /** Cells repainted by the last update. */
  const CellBounds& lastBounds() const { return last_bounds_; }

 private:
  bool rolling_;
  bool track_unknown_;
  bool dirty_all_ = true;
  Costmap2D master_;
  std::vector<std::shared_ptr<Layer>> layers_;
  CellBounds last_bounds_;
};

}  // namespace nav
}  // namespace coverage_nav
