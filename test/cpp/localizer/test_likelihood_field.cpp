// Distance map and likelihood-field look-ups on small synthetic grids.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coverage_nav/localizer/map/likelihood_field.hpp"

using namespace coverage_nav::localizer;

namespace {

GridGeometry geometry(int w, int h, double res = 0.1, double ox = 0.0, double oy = 0.0) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution = res;
  g.origin_x = ox;
  g.origin_y = oy;
  return g;
}

}  // namespace

TEST(DistanceTransform, MatchesBruteForceOnRandomGrid) {
  const int w = 37, h = 23;
  std::mt19937 rng(3);
  std::vector<uint8_t> seeds(w * h);
  for (auto& s : seeds) s = (rng() % 17) == 0;
  const std::vector<double> sq = squaredDistanceTransform(seeds, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double best = 1e30;
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
          if (seeds[j * w + i]) best = std::min(best, double((x - i) * (x - i) + (y - j) * (y - j)));
      ASSERT_DOUBLE_EQ(sq[y * w + x], best) << "cell " << x << "," << y;
    }
}

TEST(DistanceTransform, GridWithoutSeedsIsFarEverywhere) {
  const std::vector<double> sq = squaredDistanceTransform(std::vector<uint8_t>(12, 0), 4, 3);
  for (double v : sq) EXPECT_GT(v, 1e10);
}

TEST(LikelihoodField, DistanceToOneWallIsMetricAndClipped) {
  // A wall along column 0 of a 50 x 10 grid at 0.1 m, origin shifted to (-1, 2).
  std::vector<int8_t> occ(50 * 10, 0);
  for (int y = 0; y < 10; ++y) occ[y * 50] = 100;
  LikelihoodField field(geometry(50, 10, 0.1, -1.0, 2.0), occ, 2.0);
  EXPECT_DOUBLE_EQ(field.cellDistance(0, 5), 0.0);
  EXPECT_NEAR(field.cellDistance(7, 5), 0.7, 1e-6);
  EXPECT_NEAR(field.distance(-1.0 + 0.35, 2.5), 0.3, 1e-6);  // cell 3
  EXPECT_DOUBLE_EQ(field.cellDistance(45, 5), 2.0);           // 4.5 m, clipped
  EXPECT_DOUBLE_EQ(field.distance(100.0, 100.0), 2.0);        // outside the map
}

TEST(LikelihoodField, FreeCellsExcludeUnknownAndOccupied) {
  std::vector<int8_t> occ = {0, -1, 100, 10, 50, 0};
  LikelihoodField field(geometry(3, 2, 1.0), occ, 1.0);
  EXPECT_EQ(field.freeCells(), (std::vector<int>{0, 3, 5}));
  EXPECT_TRUE(field.isFree(0.5, 0.5));
  EXPECT_FALSE(field.isFree(1.5, 0.5));   // unknown
  EXPECT_FALSE(field.isFree(2.5, 0.5));   // occupied
  EXPECT_FALSE(field.isFree(1.5, 1.5));   // 50: neither free nor occupied
  EXPECT_FALSE(field.isFree(-0.5, 0.5));  // outside
}

TEST(LikelihoodField, RefusesMismatchedData) {
  EXPECT_THROW(LikelihoodField(geometry(3, 3), std::vector<int8_t>(8, 0), 1.0),
               std::invalid_argument);
}
