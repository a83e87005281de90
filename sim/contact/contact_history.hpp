#pragma once
// Carries tangential springs from an old contact list to a new one by stable key.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/core/state.hpp"

namespace granbeam {

// Replaces h's keys with new_keys, keeping the spring of every key present before; new contacts
// start with a zero spring (docs/physics.md: xi_t = 0 at contact formation).
inline void remap_history(ContactHistory& h, std::vector<std::uint64_t> new_keys) {
  std::vector<std::pair<std::uint64_t, Vec3>> live;
  for (std::size_t k = 0; k < h.size(); ++k)
    if (h.spring[k] != Vec3{}) live.emplace_back(h.key[k], h.spring[k]);
  std::sort(live.begin(), live.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  h.key = std::move(new_keys);
  h.spring.assign(h.key.size(), Vec3{});
  if (live.empty()) return;
  for (std::size_t k = 0; k < h.key.size(); ++k) {
    auto it = std::lower_bound(live.begin(), live.end(), h.key[k],
                               [](const auto& e, std::uint64_t key) { return e.first < key; });
    if (it != live.end() && it->first == h.key[k]) h.spring[k] = it->second;
  }
}

}  // namespace granbeam
