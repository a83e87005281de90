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
