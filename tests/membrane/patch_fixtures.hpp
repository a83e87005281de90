#pragma once
// The flat patch of the membrane contact tests (grains and walls pressed on it), and exact
// comparisons of vectors.
#include <array>
#include <bit>
#include <cstdint>

#include "sim/core/vec3.hpp"

namespace granbeam::membrane_test {

// A 16 x 16 patch of edge kL; kR is the grain radius.
inline constexpr double kL = 2.0e-3, kR = 2.35e-3;
inline constexpr int kNu = 16, kNv = 16;

// The bit patterns of a vector, for exact comparisons with readable failure output.
inline std::array<std::uint64_t, 3> bits(const Vec3& v) {
  return {std::bit_cast<std::uint64_t>(v.x), std::bit_cast<std::uint64_t>(v.y),
          std::bit_cast<std::uint64_t>(v.z)};
}

}  // namespace granbeam::membrane_test
