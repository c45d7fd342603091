// The progress line's time-left estimate: the rate is the one seen in this process, so a phase
// resumed from a checkpoint part-way is not taken to have done its earlier part in no time.
#include <gtest/gtest.h>

#include "common/progress.h"

TEST(Progress, TimeLeftOfAFreshPhase) {
  // 100 s for the first quarter: 300 s for the other three.
  EXPECT_DOUBLE_EQ(cs::Progress::time_left(100, 0.0, 0.25), 300);
  EXPECT_DOUBLE_EQ(cs::Progress::time_left(100, 0.0, 1.0), 0);
}

TEST(Progress, TimeLeftOfAResumedPhaseUsesOnlyThisProcesssProgress) {
  // Resumed at 50 %, 100 s for the next 10 %: 400 s for the remaining 40 % (not 100 * 0.4 / 0.6).
  EXPECT_NEAR(cs::Progress::time_left(100, 0.5, 0.6), 400, 1e-9);
}

TEST(Progress, TimeLeftUnknownWithTooLittleToGoOn) {
  EXPECT_LT(cs::Progress::time_left(10, 0.0, 0.0), 0);
  EXPECT_LT(cs::Progress::time_left(10, 0.5, 0.5), 0);  // just resumed
  EXPECT_LT(cs::Progress::time_left(10, 0.0, -1.0), 0);  // fraction unknown
  EXPECT_LT(cs::Progress::time_left(10, 0.0, 1.5), 0);
}

TEST(Progress, ALabelStartsEveryLine) {
  cs::Progress labelled(true, 0.0, "[run 7]");
  testing::internal::CaptureStderr();
  labelled.event("[fill] start");
  labelled.update("fill", 1.5, 10, 2.0, 0.5, true);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "[run 7] [fill] start\n"
            "[run 7] [fill] t = 1.500 s  particles = 10  KE = 2 J  phase 50%  left <= ?\n");
  cs::Progress plain(true, 0.0);
  testing::internal::CaptureStderr();
  plain.event("[fill] start");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "[fill] start\n");
  cs::Progress off(false, 0.0, "[run 7]");
  testing::internal::CaptureStderr();
  off.event("x");
  off.update("fill", 1.5, 10, 2.0, 0.5, true);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}
