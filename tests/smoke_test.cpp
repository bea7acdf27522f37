#include "bsgen/core/error.hpp"
#include <gtest/gtest.h>
TEST(InputError, FormatsFileAndLine) {
  bsgen::InputError e("a.14", 7, "bad");
  EXPECT_STREQ(e.what(), "a.14:7: bad");
}
