#include "atelier/core/turntable.hpp"

#include "atelier/core/error.hpp"

namespace atelier {

void checkTurntableFrames(long long frames) {
  if (frames < kMinTurntableFrames || frames > kMaxTurntableFrames)
    throw Error(ErrorCode::kInvalidArgument,
                "frames must be in [" + std::to_string(kMinTurntableFrames) + ", " +
                    std::to_string(kMaxTurntableFrames) + "], got " + std::to_string(frames),
                "frames");
}

double turntableAzimuth(double startAzimuth, int index, int frames) {
  return startAzimuth + 360.0 * index / frames;
}

}  // namespace atelier
