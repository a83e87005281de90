#pragma once
// The contact laws by name (docs/scene-format.md, "effects.contacts"): the scene's
// effects.contacts.normal and .tangential keys pick one entry of each list. A law is a class
// with kName, its force and its time scale (docs/architecture.md, "How to add a contact law");
// adding one means its header and one entry in the list below.
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "sim/contact/hertz_brilliantov_normal.hpp"
#include "sim/contact/no_tangential.hpp"
#include "sim/contact/tangential_laws.hpp"

namespace granbeam {

using NormalLaws = std::tuple<HertzBrilliantovNormal>;
using TangentialLaws = std::tuple<KruggelEmdenTangential, NoTangential>;

namespace detail {
template <class Laws, class F, std::size_t... I>
bool with_law(std::string_view name, F& f, std::index_sequence<I...>) {
  bool found = false;
  auto visit = [&]<class Law>(std::type_identity<Law> law) {
    if (found || name != std::string_view(Law::kName)) return;
    found = true;
    f(law);
  };
  (visit(std::type_identity<std::tuple_element_t<I, Laws>>{}), ...);
  return found;
}
template <class Laws, std::size_t... I>
std::string law_names(std::index_sequence<I...>) {
  std::string out;
  ((out += (I == 0 ? "" : ", "), out += std::tuple_element_t<I, Laws>::kName), ...);
  return out;
}
}  // namespace detail

// Calls f(std::type_identity<Law>{}) for the law of `Laws` named `name`; false when none is.
template <class Laws, class F>
bool with_law(std::string_view name, F&& f) {
  return detail::with_law<Laws>(name, f, std::make_index_sequence<std::tuple_size_v<Laws>>{});
}

template <class Laws>
bool has_law(std::string_view name) {
  return with_law<Laws>(name, [](auto) {});
}

// "a, b, c": the names of `Laws` in list order, for error messages and docs.
template <class Laws>
std::string law_names() {
  return detail::law_names<Laws>(std::make_index_sequence<std::tuple_size_v<Laws>>{});
}

}  // namespace granbeam
