#pragma once
// A small file that takes seconds to import, for tests of import timeouts and deadlines.
#include <filesystem>

namespace atelier::test {

// Writes an OBJ (about 1 MB) of 15,000 triangles on three positions, each corner with a UV of
// its own: Assimp's vertex joining compares every vertex with all the others at its position,
// so the import takes seconds (about 5 s on a 2-core machine) and then succeeds. Its triangles
// are stacked: render it small.
void writeSlowImportObj(const std::filesystem::path& file);

}  // namespace atelier::test
