#include <gtest/gtest.h>

#include <string>

#include "sim/io/schema.hpp"

using namespace granbeam;

namespace {

std::string root(const char* leaf) {
  return std::string("/") + leaf;
}

}  // namespace

// The absolute paths are the groups the writers create one name at a time, so a reader that
// opens a path finds what a writer made.
TEST(Schema, AbsolutePathsAreTheWritersGroupNames) {
  namespace n = schema::name;
  EXPECT_EQ(schema::kH5mdCreator, schema::join(root(n::kH5md), n::kCreator));
  EXPECT_EQ(schema::kParticles, root(n::kParticles));
  EXPECT_EQ(schema::kGrains, schema::join(schema::kParticles, n::kGrains));
  EXPECT_EQ(schema::kMembrane, schema::join(schema::kParticles, n::kMembrane));
  EXPECT_EQ(schema::kObservables, root(n::kObservables));
  EXPECT_EQ(schema::kParameters, root(n::kParameters));
  EXPECT_EQ(schema::kConfigToml, schema::join(schema::kParameters, n::kConfigToml));
  EXPECT_EQ(schema::kConfigEffective, schema::join(schema::kParameters, n::kConfigEffective));
  EXPECT_EQ(schema::kProvenance, schema::join(schema::kParameters, n::kProvenance));
  EXPECT_EQ(schema::kCheckpoint, root(n::kCheckpoint));
  EXPECT_EQ(schema::kCheckpointParticles, schema::join(schema::kCheckpoint, n::kParticles));
  const std::string contacts = schema::join(schema::kCheckpoint, n::kContacts);
  EXPECT_EQ(schema::kPairHistory, schema::join(contacts, n::kPairs));
  EXPECT_EQ(schema::kPlaneHistory, schema::join(contacts, n::kPlanes));
  EXPECT_EQ(schema::kCylinderHistory, schema::join(contacts, n::kCylinders));
  const std::string walls = schema::join(schema::kCheckpoint, n::kWalls);
  EXPECT_EQ(schema::kPlanes, schema::join(walls, n::kPlanes));
  EXPECT_EQ(schema::kCylinders, schema::join(walls, n::kCylinders));
  EXPECT_EQ(schema::kCheckpointMembrane, schema::join(schema::kCheckpoint, n::kMembrane));
  EXPECT_EQ(schema::kRngState, schema::join(schema::kCheckpoint, n::kRngState));
  EXPECT_EQ(schema::kContactSnapshots, schema::join(root(n::kContacts), n::kGrains));
}

// The composite paths are the ones docs/checkpoint-format.md and docs/outputs.md spell out.
TEST(Schema, HelpersComposeTheDocumentedPaths) {
  EXPECT_EQ(schema::wall_history(schema::kPlaneHistory, 0), "/checkpoint/contacts/planes/0");
  EXPECT_EQ(schema::wall_history(schema::kCylinderHistory, 12),
            "/checkpoint/contacts/cylinders/12");
  EXPECT_EQ(schema::grain_series("position"), "/particles/grains/position/value");
  EXPECT_EQ(schema::grain_series("position", schema::name::kTime),
            "/particles/grains/position/time");
  EXPECT_EQ(schema::membrane_series("velocity"), "/particles/membrane/velocity/value");
  EXPECT_EQ(schema::observable("beam/deflection"), "/observables/beam/deflection");
}
