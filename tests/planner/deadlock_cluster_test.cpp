// The clusters of robots in each other's way (planner/deadlock_cluster.hpp): closed under "on my
// route" and "too close to pass between", bounded, disjoint, and each with an unarrived robot.
#include "certnav/planner/deadlock_cluster.hpp"

#include <gtest/gtest.h>

#include <map>

namespace certnav {
namespace {

ClusterQuery query(std::vector<Vec2> positions, std::vector<bool> arrived,
                   std::map<std::size_t, std::vector<int>> routes = {}) {
  ClusterQuery q;
  q.positions = positions;
  q.goals = positions;
  for (std::size_t i = 0; i < positions.size(); ++i) q.goals[i] += Vec2(10.0 + static_cast<double>(i), 0.0);
  q.radii.assign(positions.size(), 0.2);
  q.arrived = std::move(arrived);
  q.route_passes = [routes](std::size_t i) {
    const auto it = routes.find(i);
    return it == routes.end() ? std::vector<int>{} : it->second;
  };
  return q;
}

TEST(DeadlockClusters, RobotsOnARouteJoinAcrossAnyDistanceAndNearOnesJoinWithoutARoute) {
  // Robot 0's route passes robot 2 (far away, arrived); robot 1 stands 0.1 m from robot 0 (a gap no
  // robot of 0.4 m passes); robot 3 stands alone, 5 m away, on nobody's route.
  ClusterQuery q = query({{0, 0}, {0.5, 0}, {3, 0}, {0, 5}}, {false, false, true, false}, {{0, {2}}});
  const auto clusters = deadlock_clusters(q, 6, 3);
  ASSERT_EQ(clusters.size(), 1U);
  EXPECT_EQ(clusters[0], (std::vector<int>{0, 1, 2}));
}

TEST(DeadlockClusters, ARouteThroughARouteIsFollowedTransitively) {
  // 0's route passes 1 and 1's passes 2 (a queue in a corridor); 3 is in no one's way.
  ClusterQuery q = query({{0, 0}, {2, 0}, {4, 0}, {0, 6}}, {false, false, false, false}, {{0, {1}}, {1, {2}}});
  // The seeds go nearest their goals first: every robot's goal lies 10 + i m east, so robot 0 seeds.
  EXPECT_EQ(deadlock_clusters(q, 6, 3), (std::vector<std::vector<int>>{{0, 1, 2}}));
}

TEST(DeadlockClusters, ClustersAreBoundedDisjointAndNeverOfArrivedRobotsAlone) {
  // Two groups of three touching robots; the second group's robots have all arrived.
  ClusterQuery q =
      query({{0, 0}, {0.5, 0}, {1.0, 0}, {0, 8}, {0.5, 8}, {1.0, 8}}, {false, false, false, true, true, true});
  EXPECT_EQ(deadlock_clusters(q, 6, 3), (std::vector<std::vector<int>>{{0, 1, 2}}));
  // At most two robots: the seed and its nearest neighbour; the third robot (unarrived) seeds no
  // cluster of its own, its only neighbour being taken.
  EXPECT_EQ(deadlock_clusters(q, 2, 3), (std::vector<std::vector<int>>{{0, 1}}));
}

TEST(DeadlockClusters, ALoneRobotIsNoCluster) {
  ClusterQuery q = query({{0, 0}, {5, 0}}, {false, false});
  EXPECT_TRUE(deadlock_clusters(q, 6, 3).empty());
  q.route_passes = nullptr;  // no routes at all: nearness alone
  EXPECT_TRUE(deadlock_clusters(q, 6, 3).empty());
}

TEST(DeadlockClusters, AtMostTheAskedNumberOfClusters) {
  ClusterQuery q = query({{0, 0}, {0.5, 0}, {0, 5}, {0.5, 5}, {0, 10}, {0.5, 10}}, std::vector<bool>(6, false));
  EXPECT_EQ(deadlock_clusters(q, 6, 2).size(), 2U);
  EXPECT_EQ(deadlock_clusters(q, 6, 5).size(), 3U);
}

}  // namespace
}  // namespace certnav
