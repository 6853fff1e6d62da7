// Tube certificates: hand-computed margins, the right witness for a path that enters a wall by 1 mm,
// crossing robots with an analytic closest approach, and the independent re-check of a certificate file.
#include "certnav/certificates/tube_certificate.hpp"
#include "certnav/lib/input_error.hpp"
#include "test_utilities/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace certnav {
namespace {

ObstacleGeometry unit_square() {
  return ObstacleGeometry({Polygon{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}}}, {}, std::nullopt);
}

EscapeRequest one_robot(const Vec2& a, const Vec2& b) {
  EscapeRequest r;
  r.moving = {0};
  r.path = {{a}, {b}};
  r.radii = {0.2};
  r.rho_m = 0.05 / std::sqrt(2.0);
  r.tau_m = 0.05;
  r.workspace = {{-5, -5}, {5, 5}};
  return r;
}

TEST(TubeCertificate, StraightPathHasTheHandComputedMargin) {
  const ObstacleGeometry g = unit_square();
  // Parallel to the top edge at height 1.5: clearance 0.5 − r − τ = 0.25.
  const TubeCertificate c = certify_tube(g, one_robot({-1.0, 1.5}, {2.0, 1.5}));
  ASSERT_TRUE(c.certified);
  EXPECT_NEAR(c.min_margin_m, 0.25, 1e-12);
  EXPECT_EQ(c.worst.kind, "obstacle");
  EXPECT_EQ(c.worst.robot, 0);
}

TEST(TubeCertificate, APathIntoTheWallByOneMillimetreIsRejectedWithItsWitness) {
  const ObstacleGeometry g = unit_square();
  // The disc (r 0.2) passes 1 mm into the top edge y = 1.
  const TubeCertificate c = certify_tube(g, one_robot({-1.0, 1.199}, {2.0, 1.199}));
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.worst.kind, "obstacle");
  EXPECT_EQ(c.worst.robot, 0);
  ASSERT_GE(c.worst.other, 0);
  const Segment& s = g.segments()[static_cast<std::size_t>(c.worst.other)];
  // The witness is an edge reaching the top y = 1 (the top edge, or a side edge tied at its corner).
  EXPECT_EQ(std::max(s.a.y(), s.b.y()), 1.0);
  EXPECT_NEAR(c.worst.margin_m, -0.001 - 0.05, 1e-9);
}

TEST(TubeCertificate, CrossingRobotsUseTheClosedFormClosestApproach) {
  const ObstacleGeometry g({}, {}, std::nullopt);
  EscapeRequest r = one_robot({-2.0, 0.0}, {2.0, 0.0});
  r.moving = {0, 1};
  r.radii = {0.2, 0.2};
  r.path = {{{-2.0, 0.0}, {1.0, -2.0}}, {{2.0, 0.0}, {1.0, 2.0}}};
  // d(s) = (4s − 3, 2 − 4s): min ‖d‖ = √0.5 at s = 5/8; margin √0.5 − 0.4 − 2τ.
  const TubeCertificate c = certify_tube(g, r);
  ASSERT_TRUE(c.certified);
  EXPECT_NEAR(c.min_margin_m, std::sqrt(0.5) - 0.5, 1e-12);
  EXPECT_EQ(c.worst.kind, "moving_robot");
  // The same geometry one robot-width closer is rejected.
  r.path = {{{-2.0, 0.0}, {0.6, -2.0}}, {{2.0, 0.0}, {0.6, 2.0}}};
  EXPECT_FALSE(certify_tube(g, r).certified);
}

TEST(TubeCertificate, AStationaryRobotTooCloseIsRejected) {
  const ObstacleGeometry g({}, {}, std::nullopt);
  EscapeRequest r = one_robot({-2.0, 0.0}, {2.0, 0.0});
  r.radii = {0.2, 0.2};
  r.stationary = {1};
  r.stationary_positions = {{0.0, 0.45}};  // needs 0.2 + 0.2 + 2τ = 0.5
  const TubeCertificate c = certify_tube(g, r);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.worst.kind, "stationary_robot");
  EXPECT_EQ(c.worst.other, 1);
  EXPECT_NEAR(c.worst.margin_m, -0.05, 1e-12);
}

TEST(TubeCertificate, LeavingTheWorkspaceIsRejected) {
  const ObstacleGeometry g({}, {}, std::nullopt);
  EXPECT_FALSE(certify_tube(g, one_robot({0.0, 0.0}, {4.8, 0.0})).certified);
  EXPECT_TRUE(certify_tube(g, one_robot({0.0, 0.0}, {4.7, 0.0})).certified);
}

TEST(TubeCertificate, TheFileRoundTripsAndItsRecheckCatchesAnEditedVertex) {
  const ObstacleGeometry g = unit_square();
  const TubeCertificate c = certify_tube(g, one_robot({-1.0, 1.5}, {2.0, 1.5}));
  test::TempDir dir;
  const auto file = dir.write("escape-000.json", certificate_to_json(c).dump(2));
  EXPECT_EQ(recheck_certificate(g, file), "");
  nlohmann::json edited = certificate_to_json(c);
  edited["path"][1][0][1] = "1.1";  // the end vertex now inside the square's reach
  const auto bad = dir.write("escape-001.json", edited.dump(2));
  EXPECT_NE(recheck_certificate(g, bad).find("verdict"), std::string::npos);
  // And the decimal strings give back the very doubles certified.
  const TubeCertificate back = certificate_from_json(certificate_to_json(c), "(memory)");
  EXPECT_EQ(back.request.path[1][0], c.request.path[1][0]);
  EXPECT_EQ(back.request.tau_m, c.request.tau_m);
}

TEST(TubeCertificate, AMissingOrMistypedMemberIsAnInputErrorNamingIt) {
  // Fuzzing found a certificate without "tau_m" escaping as nlohmann's out_of_range (a crash of
  // `certnav check`); every member the reader needs must fail as an InputError that names it.
  const ObstacleGeometry g = unit_square();
  const nlohmann::json good = certificate_to_json(certify_tube(g, one_robot({-1.0, 1.5}, {2.0, 1.5})));
  const auto fails_on = [&](const nlohmann::json& document, const std::string& field) {
    try {
      certificate_from_json(document, "escape-000.json");
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted a certificate with a bad " << field;
  };
  for (const char* key : {"tau_m", "rho_m", "radii_m", "workspace", "stationary", "path", "verdict", "min_margin_m"}) {
    nlohmann::json missing = good;
    missing.erase(key);
    fails_on(missing, key);
  }
  nlohmann::json no_min = good;
  no_min["workspace"].erase("min");
  fails_on(no_min, "workspace.min");
  nlohmann::json text_margin = good;
  text_margin["min_margin_m"] = "small";
  fails_on(text_margin, "min_margin_m");
  nlohmann::json null_margin = good;
  null_margin["min_margin_m"] = nullptr;  // how JSON writes an infinite minimum
  EXPECT_TRUE(std::isinf(certificate_from_json(null_margin, "escape-000.json").min_margin_m));
}

}  // namespace
}  // namespace certnav
