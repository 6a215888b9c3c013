// Deadline: an option's 0 is no limit, a limit passes, and a later stage gets what is left.
#include "c2c/core/deadline.h"

#include <gtest/gtest.h>

#include <cmath>

namespace c2c {
namespace {

TEST(Deadline, NoneLimitAndWhatIsLeft) {
  const Deadline none = Deadline::limit(0);
  EXPECT_FALSE(none.limited());
  EXPECT_FALSE(none.passed());
  EXPECT_TRUE(std::isinf(none.seconds_left()));
  EXPECT_EQ(none.option_left(0.1), 0);  // a later stage is not limited either
  const Deadline spent = Deadline::after(-5);
  EXPECT_TRUE(spent.limited());
  EXPECT_TRUE(spent.passed());
  EXPECT_EQ(spent.option_left(0.1), 0.1);  // past it, a later stage still gets a moment
  const Deadline hour = Deadline::limit(3600);
  EXPECT_FALSE(hour.passed());
  EXPECT_GT(hour.seconds_left(), 3590);
  EXPECT_LE(hour.seconds_left(), 3600);
  EXPECT_NEAR(hour.option_left(0.1), hour.seconds_left(), 1);
}

}  // namespace
}  // namespace c2c
