#include "core/error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bagflow::core {
namespace {

TEST(InputError, MessageNamesWhereAndWhat) {
  const InputError e("scenarios/x.yaml", "track 'T12': length -3 m must be > 0");
  EXPECT_STREQ(e.what(), "scenarios/x.yaml: track 'T12': length -3 m must be > 0");
  EXPECT_EQ(e.where(), "scenarios/x.yaml");
}

TEST(Assert, ThrowsInternalErrorWithConditionAndMessage) {
  try {
    BAGFLOW_ASSERT(1 + 1 == 3, "arithmetic is {}", "broken");
    FAIL() << "no throw";
  } catch (const InternalError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("1 + 1 == 3"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("arithmetic is broken"));
  }
  EXPECT_NO_THROW(BAGFLOW_ASSERT(true));
}

}  // namespace
}  // namespace bagflow::core
