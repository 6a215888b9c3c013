#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "c2c/neigh/neighborhoods.h"

namespace c2c {
namespace {

// A w x h lattice with 4-neighbours, row-major.
Neighborhoods lattice(int w, int h) {
  Neighborhoods g;
  g.offsets.assign(1, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x > 0) g.ids.push_back(y * w + x - 1);
      if (x + 1 < w) g.ids.push_back(y * w + x + 1);
      if (y > 0) g.ids.push_back((y - 1) * w + x);
      if (y + 1 < h) g.ids.push_back((y + 1) * w + x);
      g.offsets.push_back(static_cast<std::int64_t>(g.ids.size()));
    }
  return g;
}

TEST(Coarsen, CellsPartitionThePointsAroundEveryKthAndTouchWhereEdgesJoinThem) {
  const Neighborhoods g = lattice(40, 30);
  const CoarseGraph c = coarsen(g, 7);
  ASSERT_EQ(c.points.size(), (40u * 30u + 6) / 7);
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    EXPECT_EQ(c.points[k], static_cast<PointId>(7 * k));
    EXPECT_EQ(c.cell[c.points[k]], static_cast<PointId>(k));  // each point is in its own cell
  }
  // Every point has a cell, and each cell is connected through the graph within itself.
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    std::vector<PointId> reached{c.points[k]};
    std::set<PointId> seen{c.points[k]};
    for (std::size_t h = 0; h < reached.size(); ++h)
      for (PointId q : g.of(reached[h]))
        if (c.cell[q] == static_cast<PointId>(k) && seen.insert(q).second) reached.push_back(q);
    EXPECT_EQ(std::count(c.cell.begin(), c.cell.end(), static_cast<PointId>(k)),
              static_cast<long>(reached.size()));
  }
  // Adjacent exactly when an edge joins the two cells; both ways, sorted, without itself.
  std::set<std::pair<PointId, PointId>> joined;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (PointId q : g.of(i))
      if (c.cell[i] != c.cell[q]) joined.insert({c.cell[i], c.cell[q]});
  std::set<std::pair<PointId, PointId>> listed;
  for (std::size_t k = 0; k < c.graph.size(); ++k) {
    const auto row = c.graph.of(k);
    EXPECT_TRUE(std::is_sorted(row.begin(), row.end()));
    for (PointId d : row) listed.insert({static_cast<PointId>(k), d});
  }
  EXPECT_EQ(listed, joined);
  for (const auto& [a, b] : listed) EXPECT_TRUE(listed.count({b, a}));
}

TEST(Coarsen, AComponentNoChosenPointReachesGetsACellOfItsOwn) {
  // Points 0-9 a path, 10-12 a separate path: with stride 20 only point 0 is chosen.
  Neighborhoods g;
  g.offsets.assign(1, 0);
  for (int i = 0; i < 13; ++i) {
    const int first = i < 10 ? 0 : 10, last = i < 10 ? 9 : 12;
    if (i > first) g.ids.push_back(i - 1);
    if (i < last) g.ids.push_back(i + 1);
    g.offsets.push_back(static_cast<std::int64_t>(g.ids.size()));
  }
  const CoarseGraph c = coarsen(g, 20);
  ASSERT_EQ(c.points, (std::vector<PointId>{0, 10}));
  for (int i = 0; i < 13; ++i) EXPECT_EQ(c.cell[i], i < 10 ? 0 : 1);
  EXPECT_TRUE(c.graph.of(0).empty());
  EXPECT_TRUE(c.graph.of(1).empty());
}

}  // namespace
}  // namespace c2c
