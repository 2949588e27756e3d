#include "slow_import.hpp"

#include <fstream>

namespace atelier::test {

void writeSlowImportObj(const std::filesystem::path& file) {
  constexpr int kTriangles = 15000;
  std::ofstream out(file);
  out << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int i = 0; i < 3 * kTriangles; ++i)
    out << "vt " << static_cast<double>(i) / (3 * kTriangles) << " 0\n";
  for (int i = 0; i < kTriangles; ++i)
    out << "f 1/" << 3 * i + 1 << " 2/" << 3 * i + 2 << " 3/" << 3 * i + 3 << "\n";
}

}  // namespace atelier::test
