// The beam configuration (sim/stages/beam_config.*): bad values of the smoke beam's file are
// refused naming the key and the file, every problem at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "sim/core/error.hpp"
#include "sim/stages/beam_config.hpp"
#include "tests/stages/stage_fixture.hpp"

using namespace granbeam;
using namespace granbeam::stage_test;

TEST(BeamConfig, InvalidValues_FailNamingKeyAndFile) {
  std::ifstream src(kSmoke);
  const std::string good((std::istreambuf_iterator<char>(src)), {});
  auto error_of = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      read_beam_config_text(t, "bad.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  auto expect_names = [](const std::string& what, const std::string& key) {
    EXPECT_NE(what.find("bad.toml"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
  };
  expect_names(error_of("youngs_modulus = 1.0e8", "youngs_modulus = -5.0"),
               "grains.youngs_modulus");
  expect_names(error_of("phi_init = 0.5", "phi_init = 0.7"), "grains.phi_init");
  expect_names(error_of("speed_up = 500.0", "speed_up = 500.0\nrod_positions = [0.02, 0.6]"),
               "bend.rod_positions");
  expect_names(error_of("dp_target = 9.0e4", "dp_traget = 9.0e4"), "jam.dp_traget");
  expect_names(error_of("radius_max = 1.84e-3", "radius_max = 1.5e-3"), "grains.radius_max");
  expect_names(error_of("output_strain = 2.5e-4", "output_strain = 2.5e-4\nsnapshot_strain = 6e-4"),
               "bend.snapshot_strain");
  expect_names(error_of("output_strain = 2.5e-4", "output_strain = 2.5e-4\nsnapshot_strain = 0.0"),
               "bend.snapshot_strain");
  expect_names(error_of("output_strain = 2.5e-4",
                        "output_strain = 2.5e-4\ncyclic = true\ncyclic_epsilon = 0.02"),
               "bend.cyclic_epsilon");
  EXPECT_EQ(error_of("output_strain = 2.5e-4", "output_strain = 2.5e-4\nsnapshot_strain = 7.5e-4"),
            "accepted");
  EXPECT_EQ(error_of("seed = 1", "seed = 2"), "accepted");
}

TEST(BeamConfig, SeveralProblems_AreAllListedInFileOrder) {
  std::ifstream src(kSmoke);
  std::string t((std::istreambuf_iterator<char>(src)), {});
  // Written in reverse file order, so that a list in reading order would fail the test.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"speed_up = 500.0", "speed_up = 0.5"},
           {"dp_target = 9.0e4", "dp_traget = 9.0e4"},
           {"youngs_modulus = 1.0e8", "youngs_modulus = -5.0"}}) {
    const auto at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
  }
  std::string what;
  try {
    read_beam_config_text(t, "bad.toml");
  } catch (const InputError& e) {
    what = e.what();
  }
  const std::vector<std::string> expected{
      "bad.toml: key 'grains.youngs_modulus': value -5 Pa is outside the plausible range",
      "bad.toml: unknown key 'jam.dp_traget' (did you mean 'jam.dp_target'?)",
      "bad.toml: key 'bend.speed_up': value 0.5 is outside the plausible range"};
  std::size_t from = 0;
  for (const std::string& line : expected) {
    const auto at = what.find(line, from);
    ASSERT_NE(at, std::string::npos) << "missing or out of order: " << line << "\n" << what;
    from = at + line.size();
  }
  EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 2) << what;
}
