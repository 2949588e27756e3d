#pragma once
// Normals for the vertices a file gave none (or zero, or not finite): from the triangles, kept
// sharp at creases.
#include <vector>

#include "atelier/core/scene.hpp"

namespace atelier {

// For each corner of a triangle whose vertex has no normal (`missing`, by vertex index): the
// average of the unit normals of the triangles around the same position whose normal is within
// `creaseDegrees` of this triangle's (as Assimp's GenSmoothNormals does, but splitting a shared
// vertex where its triangles meet at a crease: an 8-vertex cube gets six flat faces, not a
// smeared ball). A vertex whose corners agree stays one vertex; one that lies on a crease is
// copied once per side. Vertices with normals are left as they are. Triangles of zero area
// take their neighbours' normal. Work is linear in the corners however many triangles meet at
// one point (equal normals there are counted once; past 64 distinct ones, that point is smooth
// when they all lie within half the crease of their mean, as at a sphere's pole, else flat).
void generateMissingNormals(Mesh& mesh, const std::vector<bool>& missing, float creaseDegrees);

}  // namespace atelier
