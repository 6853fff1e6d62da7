#include "sensing_margins.hpp"

namespace certnav {

std::vector<SensingPair> SensingMargins::pairs(const std::vector<Vec2>& a, const std::vector<Vec2>& b) const {
  std::vector<SensingPair> out;
  std::vector<int> discs;
  const std::size_t n = a.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) out.push_back({i, j, -1});
    policy_.discs_near_box(a[i].cwiseMin(b[i]), a[i].cwiseMax(b[i]), discs);
    for (int k : discs) out.push_back({i, 0, k});
  }
  return out;
}

double SensingMargins::margin(const SensingPair& pair, const std::vector<Vec2>& x) const {
  const FieldParameters& p = policy_.parameters();
  const std::vector<double>& r = policy_.radii();
  const std::size_t i = pair.i;
  if (pair.disc < 0) {
    const std::size_t j = pair.j;
    return (x[i] - x[j]).squaredNorm() - (r[i] + r[j]) * (r[i] + r[j]) - p.sigma_m2 - p.sensing_m2;
  }
  const Disc& d = policy_.obstacle_discs()[static_cast<std::size_t>(pair.disc)];
  return (x[i] - d.center).squaredNorm() - (r[i] + d.radius_m) * (r[i] + d.radius_m) - p.sigma_o_m2 -
         p.sensing_obstacle_m2;
}

}  // namespace certnav
