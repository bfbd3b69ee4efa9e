// The initialiser's warm-up (tracking/init_warm_up.h): its synthetic set is
// one the initialiser accepts (so every step runs once), for the default
// marker and another dictionary; a marker it cannot draw is a plain false.
#include <gtest/gtest.h>

#include "tracking/init_warm_up.h"

namespace stickies {
namespace {

TEST(InitWarmUp, TheSyntheticSetInitialises) {
  EXPECT_TRUE(warmUpInitialiser(InitConfig{}));
  InitConfig other;
  other.marker.dictionary = "DICT_5X5_100";
  other.marker.marker_id = 7;
  EXPECT_TRUE(warmUpInitialiser(other, 320, 240));
}

TEST(InitWarmUp, AnUnknownMarkerOrATinyImageIsFalse) {
  InitConfig bad;
  bad.marker.dictionary = "DICT_NOPE";
  EXPECT_FALSE(warmUpInitialiser(bad));
  EXPECT_FALSE(warmUpInitialiser(InitConfig{}, 32, 32));
}

}  // namespace
}  // namespace stickies
