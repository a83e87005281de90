#include <algorithm>

#include <gtest/gtest.h>

#include "sim/core/config.hpp"
#include "sim/core/error.hpp"
#include "tests/common.hpp"

using namespace granbeam;

namespace {

const char* kMinimal = R"(
[run]
duration = 1.0e-4
[materials.grain]
density = 2000.0
youngs_modulus = 1.0e8
poisson_ratio = 0.245
[effects.contacts]
tangential = "none"
[[particles]]
position = [0.0, 0.0, 0.0]
radius = 1.0e-3
material = "grain"
)";

std::string error_of(const std::string& toml, const std::vector<std::string>& sets = {}) {
  try {
    test_support::scene_from(toml, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Config, UnknownKey_IsRejectedWithItsDottedNameAndFile) {
  const std::string err =
      error_of(std::string(kMinimal) + "\n[effects.gravity]\naceleration = [0,0,-9.81]\n");
  EXPECT_NE(err.find("effects.gravity.aceleration"), std::string::npos) << err;
  EXPECT_NE(err.find("test.toml"), std::string::npos) << err;
}

TEST(Config, UnknownKeyInArrayOfTables_NamesTheElement) {
  const std::string err =
      error_of(std::string(kMinimal) +
               "\n[[particles]]\nposition=[1,0,0]\nradius=1e-3\nmaterial=\"grain\"\ncolour=1\n");
  EXPECT_NE(err.find("particles.1.colour"), std::string::npos) << err;
}

TEST(Config, ImplausibleValue_NamesKeyValueAndUnit) {
  const std::string err = error_of(kMinimal, {"materials.grain.youngs_modulus=-5"});
  EXPECT_NE(err.find("materials.grain.youngs_modulus"), std::string::npos) << err;
  EXPECT_NE(err.find("Pa"), std::string::npos) << err;
}

TEST(Config, SetOverride_ChangesTheValueAndIsCheckedLikeTheFile) {
  Scene s = test_support::scene_from(kMinimal, {"run.duration=0.5", "particles.0.radius=2e-3"});
  EXPECT_DOUBLE_EQ(s.run.duration, 0.5);
  EXPECT_DOUBLE_EQ(s.simulation->state().particles.radius[0], 2e-3);
  const std::string err = error_of(kMinimal, {"run.durration=0.5"});
  EXPECT_NE(err.find("run.durration"), std::string::npos) << err;
}

TEST(Config, MissingFile_IsAOneLineErrorNamingTheFile) {
  try {
    load_scene_file("/nonexistent/scene.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml"), std::string::npos);
  }
}

TEST(Config, SyntaxError_NamesFileAndLine) {
  const std::string err = error_of("[run]\nduration = = 1\n");
  EXPECT_NE(err.find("test.toml:2"), std::string::npos) << err;
}

TEST(Config, UnknownMaterialReference_IsRejected) {
  const std::string err = error_of(kMinimal, {"particles.0.material=\"sand\""});
  EXPECT_NE(err.find("unknown material 'sand'"), std::string::npos) << err;
}

TEST(Config, KeyRecorder_RecordsEveryKeyAskedForWithKindPresenceAndRange_OnlyWhileItExists) {
  const std::string before = test_support::scene_from(kMinimal).effective_config;
  std::map<std::string, ConfigKeyUse> keys;
  {
    ConfigKeyRecorder rec;
    EXPECT_EQ(test_support::scene_from(kMinimal).effective_config, before);  // same reading
    keys = rec.keys();
  }
  ASSERT_TRUE(keys.count("run.duration"));
  EXPECT_EQ(keys["run.duration"].kind, "number");
  EXPECT_TRUE(keys["run.duration"].present);
  EXPECT_EQ(keys["run.duration"].hi, 1.0e6);
  ASSERT_TRUE(keys.count("run.max_speed"));  // absent, read with its default
  EXPECT_FALSE(keys["run.max_speed"].present);
  EXPECT_EQ(keys["run.seed"].kind, "integer");
  EXPECT_EQ(keys["particles.0.position"].kind, "vec3");  // array elements by index
  EXPECT_EQ(keys["particles.0.material"].kind, "string");
  EXPECT_EQ(keys["walls"].kind, "table");
  EXPECT_FALSE(keys["walls"].present);
  // Without a recorder nothing is recorded (a new one starts empty).
  test_support::scene_from(kMinimal);
  ConfigKeyRecorder later;
  EXPECT_TRUE(later.keys().empty());
}

TEST(Config, EditDistance_CountsInsertionsDeletionsSubstitutionsAndAdjacentSwaps) {
  EXPECT_EQ(edit_distance("duration", "duration"), 0u);
  EXPECT_EQ(edit_distance("duratoin", "duration"), 1u);  // swap
  EXPECT_EQ(edit_distance("durration", "duration"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

TEST(Config, ClosestWord_SuggestsOnlyLikelyTypos) {
  const std::vector<std::string> keys = {"duration", "dt", "seed", "output_interval"};
  EXPECT_EQ(closest_word("duratoin", keys), "duration");
  EXPECT_EQ(closest_word("outptu_intervl", keys), "output_interval");
  EXPECT_EQ(closest_word("dtt", keys), "dt");
  EXPECT_EQ(closest_word("colour", keys), std::nullopt);
  EXPECT_EQ(closest_word("xy", keys), std::nullopt);       // distance 2 = the whole word
  EXPECT_EQ(closest_word("junk", {"run"}), std::nullopt);  // 2 edits in 4 letters
}

TEST(Config, UnknownKey_SuggestsTheClosestKeyOfItsTable) {
  std::string toml = kMinimal;
  toml.replace(toml.find("duration"), 8, "duratoin");
  // The missing run.duration is a consequence of the typo, which is named first.
  const std::string err = error_of(toml);
  EXPECT_EQ(err.find("test.toml: unknown key 'run.duratoin' (did you mean 'run.duration'?)"), 0u)
      << err;
  EXPECT_NE(err.find("\ntest.toml: key 'run.duration': missing"), std::string::npos) << err;
  const std::string sub =
      error_of(std::string(kMinimal) + "\n[effects.gravity]\naceleration = [0,0,-9.81]\n");
  EXPECT_NE(sub.find("unknown key 'effects.gravity.aceleration' (did you mean "
                     "'effects.gravity.acceleration'?)"),
            std::string::npos)
      << sub;
  const std::string far = error_of(std::string(kMinimal) + "\n[effects.gravity]\ncolour = 1\n");
  EXPECT_NE(far.find("unknown key 'effects.gravity.colour'"), std::string::npos) << far;
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
}

TEST(Config, SeveralUnknownKeys_AreAllListedOneLineEachInFileOrder) {
  const std::string err = error_of(
      std::string(kMinimal) + "\n[effects.gravity]\nzzz = 1\n[run2]\nx = 1\n", {"run.sed=3"});
  // --set keys have no line in the file and come first.
  const auto a = err.find("test.toml: unknown key 'run.sed' (did you mean 'run.seed'?)");
  const auto b = err.find("test.toml: unknown key 'effects.gravity.zzz'");
  const auto c = err.find("test.toml: unknown key 'run2'");
  ASSERT_NE(a, std::string::npos) << err;
  ASSERT_NE(b, std::string::npos) << err;
  ASSERT_NE(c, std::string::npos) << err;
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 2) << err;
  EXPECT_EQ(err.find("run2.x"), std::string::npos) << "only the unknown table itself\n" << err;
}

TEST(Config, ManyUnknownKeys_AreListedUpToALimitThenCounted) {
  std::string toml = std::string(kMinimal) + "\n[junk]\n";
  std::vector<std::string> sets;
  for (int i = 0; i < 25; ++i) sets.push_back("run.junk" + std::to_string(i) + "=1");
  const std::string err = error_of(toml, sets);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), static_cast<long>(kMaxListedProblems)) << err;
  EXPECT_NE(err.find("test.toml: ... and 6 more problems"), std::string::npos) << err;
}

// Finds each of `lines` in `what` after the previous one; exactly those lines.
static void expect_lines_in_order(const std::string& what, const std::vector<std::string>& lines) {
  std::size_t from = 0;
  for (const std::string& line : lines) {
    const auto at = what.find(line, from);
    ASSERT_NE(at, std::string::npos) << "missing or out of order: " << line << "\n" << what;
    from = at + line.size();
  }
  EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), static_cast<long>(lines.size()) - 1)
      << what;
}

TEST(Config, SeveralProblems_AreAllListedInFileOrder) {
  // Two bad values, an unknown key and a bad choice, in three tables: the reader meets the
  // unknown key last (at the end) and the kernel before the run's values (contacts are read after
  // the run table but written before it here), yet the list follows the file.
  const std::string toml = R"(
[effects.contacts]
tangential = "none"
kernel = "fast"
[run]
duration = 1.0e-4
max_speed = -1.0
output_forces = 3
[materials.grain]
density = 2000.0
youngs_modulus = 1.0e8
poisson_ratio = 0.245
colour = "red"
[[particles]]
position = [0.0, 0.0, 0.0]
radius = 1.0e-3
material = "grain"
)";
  expect_lines_in_order(
      error_of(toml),
      {"test.toml: key 'effects.contacts.kernel': expected \"vectorized\" or \"scalar\"",
       "test.toml: key 'run.max_speed': value -1 m/s is outside the plausible range",
       "test.toml: key 'run.output_forces': expected true or false",
       "test.toml: unknown key 'materials.grain.colour'"});
}

TEST(Config, ProblemsBeforeAStoppingOne_AreListedWithIt) {
  // A missing required key stops the reading (there is no value to go on with); what was found
  // wrong before it is listed too, in file order.
  std::string toml = std::string(kMinimal) + "\n[[particles]]\nposition = [1.0, 0.0, 0.0]\n";
  toml.replace(toml.find("duration = 1.0e-4"), 17, "duration = 1.0e-4\nmax_speed = 0.0");
  expect_lines_in_order(error_of(toml), {"test.toml: key 'run.max_speed': value 0 m/s is outside",
                                         "test.toml: key 'particles.1.material': missing"});
}

TEST(Config, TypoOfAMissingTable_IsReportedBeforeTheReadersComplaint) {
  // A scene with an unknown key and no materials: the user's first fix comes first.
  std::string toml = kMinimal;
  toml.replace(toml.find("[materials.grain]"), 17, "[material.grain]");
  const std::string err = error_of(toml);
  EXPECT_EQ(err.find("test.toml: unknown key 'material' (did you mean 'materials'?)"), 0u) << err;
  EXPECT_NE(err.find("\ntest.toml: no [materials.NAME] defined"), std::string::npos) << err;
}

TEST(Config, OutOfRange_NamesTheRangeAndTheUnit) {
  const std::string err = error_of(kMinimal, {"materials.grain.youngs_modulus=-5"});
  EXPECT_NE(err.find("key 'materials.grain.youngs_modulus': value -5 Pa is outside the plausible "
                     "range [1000, 1e+13] Pa"),
            std::string::npos)
      << err;
  const std::string dimless = error_of(kMinimal, {"materials.grain.poisson_ratio=0.9"});
  EXPECT_NE(
      dimless.find("value 0.9 is outside the plausible range [-0.99, 0.4999] (dimensionless)"),
      std::string::npos)
      << dimless;
  const std::string integer = error_of(kMinimal, {"run.watchdog_interval=0"});
  EXPECT_NE(integer.find("key 'run.watchdog_interval': value 0 is outside the plausible range "
                         "[1, 1000000000] (an integer)"),
            std::string::npos)
      << integer;
}
