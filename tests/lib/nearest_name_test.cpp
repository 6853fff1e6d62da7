// "Did you mean": the edit distance on known answers, and which names count as near enough to suggest.
#include "certnav/lib/nearest_name.hpp"

#include <gtest/gtest.h>

namespace certnav {
namespace {

TEST(NearestName, EditDistanceCountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(edit_distance("", ""), 0U);
  EXPECT_EQ(edit_distance("abc", ""), 3U);
  EXPECT_EQ(edit_distance("", "abc"), 3U);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3U);
  EXPECT_EQ(edit_distance("raduis_m", "radius_m"), 2U);  // a swap is two substitutions
  EXPECT_EQ(edit_distance("timeout_sec", "timeout_s"), 2U);
}

TEST(NearestName, SuggestsATypoOrAPrefixAndNothingFar) {
  const std::vector<std::string> keys{"radius_m", "start", "goal", "label"};
  EXPECT_EQ(nearest_name("raduis_m", keys), "radius_m");
  EXPECT_EQ(nearest_name("goall", keys), "goal");
  EXPECT_EQ(nearest_name("lab", keys), "label");                               // a prefix of a name
  EXPECT_EQ(nearest_name("timeout_sec", {"timeout_s", "seed"}), "timeout_s");  // begins with a name
  EXPECT_EQ(nearest_name("colour", keys), std::nullopt);
  EXPECT_EQ(nearest_name("x", {}), std::nullopt);
}

}  // namespace
}  // namespace certnav
