// granbeam-inspect (sim/apps/granbeam_inspect.cpp): the sidecar it rewrites and its summaries.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "sim/io/checkpoint.hpp"
#include "tests/cli.hpp"
#include "tests/common.hpp"
#include "tests/validation/output_files.hpp"

using namespace granbeam;
using namespace granbeam::test_support;
namespace fs = std::filesystem;

TEST(Inspect, WriteXdmf_RegeneratesTheSidecarTheRunWroteByteForByte) {
  // With and without a membrane: the layout read back from the datasets is the writer's.
  const std::string membrane = (tmp_dir() / "membrane_rewrite.h5").string();
  auto r =
      run_command(exe("granbeam-run") + " --config " + validation_scene("membrane_jamming.toml") +
                  " --out " + membrane + " --set run.duration=2e-4 --set run.output_interval=1e-4");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const std::string& f : {reference_file(), membrane}) {
    const std::string written = file_bytes(f + ".xdmf");
    ASSERT_FALSE(written.empty()) << f;
    fs::remove(f + ".xdmf");
    const CommandResult w = run_command(exe("granbeam-inspect") + " --write-xdmf " + f);
    ASSERT_EQ(w.code, 0) << w.output;
    EXPECT_EQ(file_bytes(f + ".xdmf"), written) << f;
  }
}

TEST(Inspect, JsonSummary_HasDocumentedKeysAndTheCheckpointValues) {
  auto r = run_command(exe("granbeam-inspect") + " --json " + reference_file());
  ASSERT_EQ(r.code, 0) << r.output;
  const LoadedCheckpoint cp = read_checkpoint(reference_file());
  for (const char* key : {"\"stage\":\"run\"", "\"provenance\":{", "\"effects\":[\"contacts\"",
                          "\"datasets\":[", "\"kinetic_energy\":", "\"coordination_number\":"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  EXPECT_NE(r.output.find(fmt::format("\"step\":{}", cp.state.step)), std::string::npos);
  EXPECT_NE(r.output.find("\"particle_count\":1000"), std::string::npos);
  auto text = run_command(exe("granbeam-inspect") + " " + reference_file());
  ASSERT_EQ(text.code, 0);
  EXPECT_NE(text.output.find("/checkpoint/particles/position"), std::string::npos);
}
