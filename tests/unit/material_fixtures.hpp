#pragma once
// The grain material shared by the contact unit tests (laws, materials, time scales).
#include "sim/contact/materials.hpp"

namespace granbeam::test_support {

inline Material grain() {
  Material m;
  m.name = "grain";
  return m;  // defaults: rho 2000, E 1e8, nu 0.245, A 7e-6, mu 0.3, gamma 0.3
}

}  // namespace granbeam::test_support
