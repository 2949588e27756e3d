#pragma once
// Which of a model's axes points up. Assimp turns formats that say so (glTF, FBX, COLLADA) to
// Y-up; STL, PLY and many OBJ files say nothing, and a Z-up one lies on its side. The job's
// up axis turns the model (not the camera: views, fits, light and environment stay the
// world's) so that this axis points up.
#include <string>

#include <glm/glm.hpp>

namespace atelier {

enum class UpAxis { kY, kNegY, kZ, kNegZ, kX, kNegX };

// "y", "-y", "z", "-z", "x" or "-x" (also "+y" ...). Throws Error(kInvalidArgument, field),
// listing them, for anything else.
UpAxis upAxisNamed(const std::string& name, const std::string& field = "up_axis");
const char* upAxisName(UpAxis axis);  // "y", "-y", "z", ...

// The rotation that turns `axis` into +Y (a right-handed quarter or half turn about X or Z:
// a Z-up model's -Y front then faces +Z, the front view's side).
glm::dmat4 upAxisRotation(UpAxis axis);

}  // namespace atelier
