#pragma once
// The frictionless tangential law (effects.contacts.tangential = "none"): no tangential force, no
// spring, no work. The contact loops are templates over the law and skip everything tangential
// for a law without history (kHasHistory), so a frictionless scene computes no spring, stores no
// history and checkpoints none.

namespace granbeam {

struct NoTangential {
  static constexpr const char* kName = "none";
  static constexpr bool kHasHistory = false;
};

}  // namespace granbeam
