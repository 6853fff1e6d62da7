// Certified disc covers: the proof holds and is cross-checked by independent dense sampling; the
// certifier rejects covers that are wrong.
#include "certnav/lib/disc_cover.hpp"
#include "certnav/lib/obstacle_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace certnav {
namespace {

ObstacleGeometry unit_square() {
  return ObstacleGeometry({Polygon{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}}}, {}, std::nullopt);
}

// Distance from p to the closed unit square, written independently of the library.
double distance_to_unit_square(const Vec2& p) {
  const double dx = std::max({0.0 - p.x(), 0.0, p.x() - 1.0});
  const double dy = std::max({0.0 - p.y(), 0.0, p.y() - 1.0});
  return std::hypot(dx, dy);
}

bool in_union(const std::vector<Disc>& discs, const Vec2& p) {
  return std::any_of(discs.begin(), discs.end(), [&](const Disc& d) { return (p - d.center).norm() <= d.radius_m; });
}

class UnitSquareCover : public ::testing::TestWithParam<double> {};

TEST_P(UnitSquareCover, IsCertifiedAndSamplingAgrees) {
  const double eps = GetParam();
  const ObstacleGeometry g = unit_square();
  const DiscCover cover = build_disc_cover(g, {eps, 2.0});
  const CoverCertificate cert = certify_disc_cover(g, cover);
  ASSERT_TRUE(cert.coverage_certified) << (cert.failure ? cert.failure->reason : "");
  EXPECT_LE(cert.hausdorff_bound_m, eps);
  EXPECT_GT(cover.discs.size(), 0U);

  // Dense sampling of the boundary: every sample lies in some disc.
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    for (const Vec2& p : {Vec2{t, 0.0}, Vec2{1.0, t}, Vec2{1.0 - t, 1.0}, Vec2{0.0, 1.0 - t}}) {
      ASSERT_TRUE(in_union(cover.discs, p)) << "boundary point " << p.transpose() << " uncovered";
    }
  }
  // Dense sampling of the discs: no sample is farther than the certified bound from the square,
  // and the largest sampled distance comes close to it (the bound is not vacuous).
  double worst = 0.0;
  for (const Disc& d : cover.discs) {
    for (int k = 0; k < 720; ++k) {
      const double a = 2.0 * M_PI * k / 720.0;
      for (double s : {1.0, 0.9, 0.5}) {
        const Vec2 p = d.center + s * d.radius_m * Vec2{std::cos(a), std::sin(a)};
        worst = std::max(worst, distance_to_unit_square(p));
      }
    }
  }
  EXPECT_LE(worst, cert.hausdorff_bound_m + 1e-12);
  EXPECT_GE(worst, 0.5 * eps);
}

INSTANTIATE_TEST_SUITE_P(SeveralEpsilon, UnitSquareCover, ::testing::Values(0.2, 0.1, 0.05, 0.02, 0.01));

TEST(DiscCover, CircleObstaclesAreTheirOwnExactDiscs) {
  const ObstacleGeometry g({}, {Disc{{0, 0}, 0.8}, Disc{{2, 2}, 0.5}}, std::nullopt);
  const DiscCover cover = build_disc_cover(g, {0.05, 2.0});
  EXPECT_EQ(cover.discs.size(), 2U);
  const CoverCertificate cert = certify_disc_cover(g, cover);
  EXPECT_TRUE(cert.coverage_certified);
  EXPECT_EQ(cert.hausdorff_bound_m, 0.0);
}

TEST(CoverCertifier, RejectsADiscShrunkSoThatAPieceEscapes) {
  const ObstacleGeometry g = unit_square();
  DiscCover cover = build_disc_cover(g, {0.05, 2.0});
  ASSERT_TRUE(certify_disc_cover(g, cover).coverage_certified);
  const int victim = cover.piece_disc[0];
  cover.discs[static_cast<std::size_t>(victim)].radius_m *= 0.9;
  const CoverCertificate cert = certify_disc_cover(g, cover);
  EXPECT_FALSE(cert.coverage_certified);
  ASSERT_TRUE(cert.failure.has_value());
  EXPECT_EQ(cert.failure->disc, victim);
  EXPECT_GE(cert.failure->segment, 0);
}

TEST(CoverCertifier, RejectsAPieceNobodyClaims) {
  const ObstacleGeometry g = unit_square();
  DiscCover cover = build_disc_cover(g, {0.05, 2.0});
  cover.piece_disc.back() = -1;
  const CoverCertificate cert = certify_disc_cover(g, cover);
  EXPECT_FALSE(cert.coverage_certified);
  EXPECT_EQ(cert.failure->segment, 3);
}

TEST(CoverCertifier, ReportsTheErrorOfADiscThatBulgesOut) {
  const ObstacleGeometry g = unit_square();
  DiscCover cover = build_disc_cover(g, {0.05, 2.0});
  // A disc centred 0.3 outside the square with radius 0.2 lies wholly in free space: its points are up
  // to 0.5 from the square, and the certified bound must say at least that.
  cover.discs.push_back({{1.3, 0.5}, 0.2});
  const CoverCertificate cert = certify_disc_cover(g, cover);
  EXPECT_TRUE(cert.coverage_certified);
  EXPECT_GE(cert.hausdorff_bound_m, 0.5);
  EXPECT_EQ(cert.worst_disc, static_cast<int>(cover.discs.size()) - 1);
}

TEST(DiscCover, SigmaTildeOFollowsDesign14) {
  DiscCover cover;
  cover.discs = {{{0, 0}, 0.5}, {{3, 0}, 1.0}};
  // min_k sqrt((r + r_k)² + σ_o) − r_k − r, attained by the larger disc.
  const double expected = std::sqrt(1.3 * 1.3 + 0.05) - 1.3;
  EXPECT_NEAR(sigma_tilde_o(cover, 0.3, 0.05), expected, 1e-15);
}

}  // namespace
}  // namespace certnav

namespace certnav {
namespace {

// Two unit squares 2 cm apart: a disc sitting in the gap is far bigger than depth + ε allows, yet
// every point of it is within 1 cm of the obstacles. The subdivision proof must see that; and must
// report a disc that sticks out above the squares.
TEST(CoverCertifier, SubdivisionProvesADiscInANarrowGap) {
  const ObstacleGeometry g(
      {Polygon{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}}, Polygon{{{1.02, 0}, {2, 0}, {2, 1}, {1.02, 1}}, {}}}, {},
      std::nullopt);
  DiscCover cover = build_disc_cover(g, {0.05, 2.0});
  const std::size_t inside = cover.discs.size();
  cover.discs.push_back({{1.01, 0.5}, 0.3});  // within 0.01 of O everywhere
  cover.discs.push_back({{1.01, 1.2}, 0.3});  // its top point (1.01, 1.5) is 0.5 from O
  const CoverCertificate cert = certify_disc_cover(g, cover);
  ASSERT_TRUE(cert.coverage_certified);
  EXPECT_GE(cert.subdivided_discs, 2);
  EXPECT_LE(cert.disc_bound_m[inside], 0.05);
  EXPECT_GE(cert.disc_bound_m[inside], 0.01);
  EXPECT_GE(cert.disc_bound_m[inside + 1], 0.5 - 1e-9);
  EXPECT_EQ(cert.worst_disc, static_cast<int>(inside + 1));
}

}  // namespace
}  // namespace certnav

#include "certnav/lib/map_obstacles.hpp"
#include "certnav/lib/occupancy_map.hpp"
#include "test_utilities/temp_dir.hpp"

namespace certnav {
namespace {

// A wall with one-pixel notches (a comb): discs that swallow the notches are wider than depth + ε
// allows, so only the subdivision proof can certify them — and it must, with fewer discs in all.
TEST(DiscCover, WideDiscsSwallowNotchesAndAreProvenBySubdivision) {
  test::TempDir dir;
  std::vector<std::string> rows(24, std::string(40, '#'));
  for (std::size_t j = 12; j < 23; ++j) rows[j].replace(1, 38, std::string(38, '.'));
  for (std::size_t i = 2; i < 38; i += 2) rows[11][i] = '.';  // notches into the wall above the room
  dir.write("comb.pgm", test::pgm_from_rows(rows));
  const OccupancyMap map = load_ros_map(dir.write("comb.yaml", test::map_yaml("comb.pgm", 0.05)).string());
  const ObstacleGeometry g({}, {}, extract_map_obstacles(map, std::nullopt, {{{1.01, 0.31}, "seed"}}, "test"));
  const DiscCover narrow = build_disc_cover(g, {0.05, 2.0, false});
  const DiscCover wide = build_disc_cover(g, {0.05, 2.0, true});
  const CoverCertificate narrow_cert = certify_disc_cover(g, narrow);
  const CoverCertificate wide_cert = certify_disc_cover(g, wide);
  ASSERT_TRUE(narrow_cert.coverage_certified);
  ASSERT_TRUE(wide_cert.coverage_certified);
  EXPECT_LE(narrow_cert.hausdorff_bound_m, 0.05);
  EXPECT_LE(wide_cert.hausdorff_bound_m, 0.05);
  EXPECT_EQ(narrow_cert.subdivided_discs, 0);
  EXPECT_GT(wide_cert.subdivided_discs, 0);
  EXPECT_LT(wide.discs.size(), narrow.discs.size());
}

// The free-area estimate's lattice spans a metre around the obstacles but is stored only where the discs
// reach: for a square of 10 µm at a spacing of 0.13 µm it once asked for (1.5·10⁷)² bits, a bad_alloc.
// It must count what a plain walk over the lattice points near the square counts.
TEST(DiscCover, FreeAreaEstimateOfAMicrometreObstacle) {
  const double side = 1e-5, spacing = side / 77.7;
  const ObstacleGeometry square({Polygon{{{0, 0}, {side, 0}, {side, side}, {0, side}}, {}}}, {}, std::nullopt);
  const DiscCover cover = build_disc_cover(square, {side / 10, side, true});
  const double lost = free_area_lost_estimate(square, cover, spacing);
  long points = 0;
  const double lo = -1.0;  // the lattice's corner: a metre below the square's bounds
  const auto first = static_cast<long>(std::floor((-side - lo) / spacing));
  for (long j = first; lo + static_cast<double>(j) * spacing < 2 * side; ++j) {
    for (long i = first; lo + static_cast<double>(i) * spacing < 2 * side; ++i) {
      const Vec2 p{lo + static_cast<double>(i) * spacing, lo + static_cast<double>(j) * spacing};
      if (in_union(cover.discs, p) && !square.contains(p)) ++points;
    }
  }
  EXPECT_GT(points, 100);
  EXPECT_NEAR(lost, static_cast<double>(points) * spacing * spacing, 0.01 * lost);
}

}  // namespace
}  // namespace certnav
