// The report's scene labels: labels of points side by side ("g0g1g2" on a big map) are placed apart and
// off the other robots' discs, each on its own point when that is free.
#include "svg_writer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace certnav {
namespace {

using Box4 = std::array<double, 4>;

bool overlap(const Box4& a, const Box4& b) {
  return a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3];
}

TEST(SvgLabels, LabelsOfNearbyPointsArePlacedApartAndAFreeOneStaysOnItsPoint) {
  // A 50 m map 1000 px wide (20 px/m): three goals 0.5 m apart (10 px: their labels would overlap), one far.
  SvgWriter svg(Box{{0.0, 0.0}, {50.0, 50.0}}, 1000.0);
  const std::vector<SvgWriter::PointLabel> labels{{{{20.0, 40.0}, 0.25}, "g0", "#1f77b4"},
                                                  {{{20.5, 40.0}, 0.25}, "g1", "#d62728"},
                                                  {{{21.0, 40.0}, 0.25}, "g2", "#2ca02c"},
                                                  {{{5.0, 5.0}, 0.25}, "g3", "#9467bd"}};
  std::vector<Disc> discs;
  for (const auto& l : labels) discs.push_back(l.own);
  const std::vector<Box4> boxes = svg.labels(labels, discs);
  ASSERT_EQ(boxes.size(), 4U);
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    for (std::size_t b = a + 1; b < boxes.size(); ++b) EXPECT_FALSE(overlap(boxes[a], boxes[b])) << a << " " << b;
  }
  // The first and the far one on their points (5 m, 5 m is at 100 px, 48 + 900 px); the others moved.
  EXPECT_NEAR(boxes[3][0] + boxes[3][2] / 2.0, 100.0, 1e-9);
  EXPECT_NEAR(boxes[3][1] + boxes[3][3] / 2.0, 48.0 + 900.0, 1e-9);
  EXPECT_NEAR(boxes[0][0] + boxes[0][2] / 2.0, 400.0, 1e-9);
  const std::string out = svg.finish();
  for (const char* text : {">g0</text>", ">g1</text>", ">g2</text>", ">g3</text>"})
    EXPECT_NE(out.find(text), std::string::npos) << text;
}

TEST(SvgLabels, ALabelLeavesAnotherRobotsDiscWithALeaderLine) {
  SvgWriter svg(Box{{0.0, 0.0}, {10.0, 10.0}}, 1000.0);  // 100 px/m
  // Robot 0's start under robot 1's disc (0.3 m: 30 px), which its label must not cover.
  const std::vector<Disc> discs{{{5.0, 5.0}, 0.1}, {{5.1, 5.0}, 0.3}};
  const std::vector<Box4> boxes = svg.labels({{discs[0], "0", "#1f77b4"}}, discs);
  ASSERT_EQ(boxes.size(), 1U);
  const double cx = 500.0 + 10.0, cy = 48.0 + 500.0;  // robot 1's centre on screen
  const double dx = std::max({boxes[0][0] - cx, 0.0, cx - (boxes[0][0] + boxes[0][2])});
  const double dy = std::max({boxes[0][1] - cy, 0.0, cy - (boxes[0][1] + boxes[0][3])});
  EXPECT_GE(dx * dx + dy * dy, 30.0 * 30.0);
  EXPECT_NE(svg.finish().find("<line "), std::string::npos);  // the leader line to its point
}

}  // namespace
}  // namespace certnav
