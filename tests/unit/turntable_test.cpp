// The one definition of a turntable's frames that the CLI and the server share.
#include <gtest/gtest.h>

#include <string>

#include "atelier/core/error.hpp"
#include "atelier/core/turntable.hpp"

namespace atelier {
namespace {

TEST(Turntable, FrameCountsOutsideTheRangeAreRefusedNamingIt) {
  for (long long frames : {-1LL, 0LL, 1LL, 3601LL, 1LL << 40}) {
    try {
      checkTurntableFrames(frames);
      ADD_FAILURE() << frames << " frames accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_EQ(std::string(e.what()),
                "frames must be in [2, 3600], got " + std::to_string(frames));
    }
  }
  EXPECT_NO_THROW(checkTurntableFrames(kMinTurntableFrames));
  EXPECT_NO_THROW(checkTurntableFrames(kMaxTurntableFrames));
}

TEST(Turntable, FramesAreEvenlySpacedAndStopOneStepShortOfTheStart) {
  EXPECT_DOUBLE_EQ(turntableAzimuth(30, 0, 4), 30);
  EXPECT_DOUBLE_EQ(turntableAzimuth(30, 1, 4), 120);
  EXPECT_DOUBLE_EQ(turntableAzimuth(30, 3, 4), 300);
}

}  // namespace
}  // namespace atelier
