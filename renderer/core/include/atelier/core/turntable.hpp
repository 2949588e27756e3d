#pragma once
// A turntable as the CLI (`atelier turntable`) and the server (/api/v1/turntable) both make it:
// one turn about the model's up axis in evenly spaced frames. One definition of its limits and
// its frames' angles, so that the two front ends cannot drift apart.
#include <string>

namespace atelier {

// Fewer than two frames is a still; 3600 is a minute at 60 fps. The server bounds a turntable
// by frames x width x height as well (--max-turntable-pixels).
constexpr int kMinTurntableFrames = 2;
constexpr int kMaxTurntableFrames = 3600;

// Throws Error(kInvalidArgument, field "frames") naming the range when `frames` is outside it.
void checkTurntableFrames(long long frames);

// The camera azimuth of frame `index` (0-based) of `frames`, starting at `startAzimuth` degrees:
// the last frame is one step short of the first again, so the loop does not hitch.
double turntableAzimuth(double startAzimuth, int index, int frames);

}  // namespace atelier
