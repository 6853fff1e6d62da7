#include "certnav/planner/deadlock_cluster.hpp"

#include <algorithm>
#include <deque>

namespace certnav {

std::vector<std::vector<int>> deadlock_clusters(const ClusterQuery& q, std::size_t max_size, std::size_t max_clusters) {
  const std::size_t n = q.positions.size();
  std::vector<int> seeds;
  for (std::size_t i = 0; i < n; ++i) {
    if (!q.arrived[i]) seeds.push_back(static_cast<int>(i));
  }
  const auto goal_distance = [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    return (q.positions[k] - q.goals[k]).norm();
  };
  std::stable_sort(seeds.begin(), seeds.end(), [&](int a, int b) { return goal_distance(a) < goal_distance(b); });

  std::vector<bool> taken(n, false);
  std::vector<std::vector<int>> clusters;
  for (int seed : seeds) {
    if (clusters.size() >= max_clusters) break;
    if (taken[static_cast<std::size_t>(seed)]) continue;
    std::vector<int> members{seed};
    std::vector<bool> in(n, false);
    in[static_cast<std::size_t>(seed)] = true;
    std::deque<int> open{seed};
    const auto join = [&](int j) {
      const auto k = static_cast<std::size_t>(j);
      if (in[k] || taken[k] || members.size() >= max_size) return;
      in[k] = true;
      members.push_back(j);
      open.push_back(j);
    };
    while (!open.empty() && members.size() < max_size) {
      const auto i = static_cast<std::size_t>(open.front());
      open.pop_front();
      // Robots on its way first (the route knows who holds the door), then its close neighbours.
      if (!q.arrived[i] && q.route_passes) {
        for (int j : q.route_passes(i)) join(j);
      }
      std::vector<int> near;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        const double gap = (q.positions[i] - q.positions[j]).norm() - q.radii[i] - q.radii[j];
        if (gap < q.radii[i] + q.radii[j]) near.push_back(static_cast<int>(j));
      }
      std::stable_sort(near.begin(), near.end(), [&](int a, int b) {
        return (q.positions[i] - q.positions[static_cast<std::size_t>(a)]).norm() <
               (q.positions[i] - q.positions[static_cast<std::size_t>(b)]).norm();
      });
      for (int j : near) join(j);
    }
    if (members.size() < 2) continue;  // a robot alone is Alg. 2's first subset anyway
    for (int j : members) taken[static_cast<std::size_t>(j)] = true;
    std::sort(members.begin(), members.end());
    clusters.push_back(std::move(members));
  }
  return clusters;
}

}  // namespace certnav
