#pragma once
// What the contact loops ask of a law beyond its scalar force (docs/architecture.md, "How to add
// a contact law").
#include <concepts>

#include "sim/contact/materials.hpp"
#include "sim/core/simd.hpp"

namespace granbeam {

// A normal law with a lane form, force_lanes(p, sqrt_reff, xi, sqrt_xi, xi_dot) over SIMD lanes,
// runs in the vector kernels of grain pairs and planes; one without it runs their scalar loops.
template <class Normal>
inline constexpr bool kHasLanes = requires(const ContactParameters& p, simd::Vd v) {
  { Normal::force_lanes(p, v, v, v, v) } -> std::same_as<simd::Vd>;
};

}  // namespace granbeam
