#pragma once
// Known-answer inputs shared by the analysis unit tests.
#include <vector>

#include "sim/core/vec3.hpp"

namespace granbeam::test_support {

// n x n x n simple cubic lattice of spacing a, corner at the origin.
inline std::vector<Vec3> cubic_lattice(int n, double a) {
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) x.push_back({a * i, a * j, a * k});
  return x;
}

}  // namespace granbeam::test_support
