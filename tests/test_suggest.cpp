// "Did you mean" (src/sim/suggest.hpp): the edit distance against values worked by hand, and
// which candidate is offered, and when none is.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/suggest.hpp"

namespace enmpc::sim {
namespace {

TEST(Suggest, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);     // k->s, e->i, +g
  EXPECT_EQ(edit_distance("--sped", "--speed"), 1u);     // one insertion
  EXPECT_EQ(edit_distance("duraiton", "duration"), 1u);  // one swap of neighbours
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);  // optimal string alignment, not full Damerau (2)
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
}

TEST(Suggest, OffersTheClosestNameOnlyWhenItIsALikelyTypo) {
  const std::vector<std::string> flags = {"--speed", "--duration", "--seed", "--set", "--out"};
  EXPECT_EQ(closest_name("--sped", flags), "--speed");  // 1 edit: --speed before --seed
  EXPECT_EQ(closest_name("--duraton", flags), "--duration");
  EXPECT_EQ(closest_name("--ot", flags), "--out");
  EXPECT_EQ(closest_name("--temperature", flags), "");  // nothing near
  EXPECT_EQ(closest_name("--speed", flags), "--seed");  // itself skipped: the next closest
  EXPECT_EQ(closest_name("x", {std::vector<std::string>{"y"}}), "");  // 1 edit of 1 letter: no
  EXPECT_EQ(did_you_mean("--sped", flags), " (did you mean --speed?)");
  EXPECT_EQ(did_you_mean("--temperature", flags), "");
  EXPECT_EQ(closest_name("reference.sped",
                         {std::vector<std::string>{"reference.speed", "reference.ramp_time"}}),
            "reference.speed");
}

}  // namespace
}  // namespace enmpc::sim
