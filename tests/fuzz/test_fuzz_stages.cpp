// Fuzz family "stages": inputs and resumes of granbeam-prepare, -jam and -bend, and
// granbeam-analyze's options and files.
#include "sim/io/checkpoint.hpp"
#include "tests/fuzz/fixtures.hpp"

using namespace granbeam;
using namespace granbeam::fuzz;

TEST(FuzzStages, OutEqualToInput_IsRefusedBeforeAnyWork) {
  const fs::path d = case_dir("stage_out_in");
  copy_fixture("packing.h5", d, "p.h5");
  copy_fixture("packing.h5", d, "p.interrupted.h5");
  copy_fixture("jammed.h5", d, "j.h5");
  copy_fixture("jam_part.h5", d, "jp.h5");
  fs::copy_file(kTinyBeam, d / "b.toml");
  fs::create_directories(d / "sub");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {stage("jam", "--config b.toml --in p.h5 --out p.h5"), "p.h5"},
      {stage("jam", "--config b.toml --in p.h5 --out ./sub/../p.h5"), "p.h5"},
      {stage("jam", "--config b.toml --in p.h5 --out b.toml"), "b.toml"},
      {stage("prepare", "--config b.toml --out b.toml"), "b.toml"},
      {stage("bend", "--config b.toml --in j.h5 --out j.h5"), "j.h5"},
      {stage("jam", "--resume jp.h5 --out jp.h5"), "jp.h5"},
      // The checkpoint a stage writes beside --out would have replaced the input.
      {stage("jam", "--config b.toml --in p.interrupted.h5 --out p.h5"), "p.interrupted.h5"},
      {exe("granbeam-analyze") + " stress-strain --in j.h5 --out j.h5", "j.h5"},
      {exe("granbeam-analyze") + " coordination --in p.h5 --in j.h5 --out ./sub/../j.h5", "j.h5"},
      {exe("granbeam-analyze") + " stress-strain --in j.h5 --out x.dat --summary j.h5", "j.h5"}};
  for (const auto& [cmd, file] : cases) expect_clean_failure(d, cmd, 2, {file, "input"}, cmd);
  fs::remove_all(d);
}

TEST(FuzzStages, Bend_JamStoppedByUntil_IsInterruptedAndRefusedAsInput) {
  const LoadedCheckpoint cp = read_checkpoint((fixtures() / "jam_part.h5").string());
  EXPECT_EQ(cp.meta.status, "interrupted");
  EXPECT_NE(cp.meta.note.find("--until"), std::string::npos) << cp.meta.note;
  const fs::path d = case_dir("bend_until");
  copy_fixture("jam_part.h5", d);
  expect_clean_failure(d, stage("bend", "--config " + kTinyBeam + " --in jam_part.h5 --out b.h5"),
                       2, {"jam_part.h5", "interrupted"}, "bend of a --until jam");
  fs::remove_all(d);
}

TEST(FuzzStages, Analyze_OfAStageStoppedByUntil_IsRefusedWhereAFinishedStageIsNeeded) {
  const fs::path d = case_dir("analyze_until");
  copy_fixture("jam_part.h5", d);
  write_bytes(d / "t.dat", "previous table\n");
  for (const std::string sub : {"beam-properties", "stress-strain"})
    expect_clean_failure(d, exe("granbeam-analyze") + " " + sub + " --in jam_part.h5 --out t.dat",
                         2, {"jam_part.h5", "interrupted"}, sub);
  // The frame analyses read whatever frames there are.
  const CommandResult r = run_command(exe("granbeam-analyze") + " coordination --in " +
                                      q(d / "jam_part.h5") + " --out " + q(d / "c.dat"));
  EXPECT_EQ(r.code, 0) << r.output;
  fs::remove_all(d);
}

TEST(FuzzStages, ResumeOfACompleteOutput_IsRefused) {
  const fs::path d = case_dir("stage_resume_complete");
  copy_fixture("packing.h5", d);
  copy_fixture("jammed.h5", d);
  expect_clean_failure(d, stage("prepare", "--resume packing.h5 --out p2.h5"), 2,
                       {"packing.h5", "complete"}, "prepare --resume complete");
  expect_clean_failure(d, stage("jam", "--resume jammed.h5 --out j2.h5"), 2,
                       {"jammed.h5", "complete"}, "jam --resume complete");
  fs::remove_all(d);
}

TEST(FuzzStages, Jam_ResumedUntilCheckpoint_EndsCompleteAndRemovesTheInterruptedFile) {
  const fs::path d = case_dir("jam_resume");
  copy_fixture("jam_part.h5", d, "j.interrupted.h5");
  const CommandResult r = run_command(
      stage("jam", "--resume " + q(d / "j.interrupted.h5") + " --out " + q(d / "j.h5")));
  ASSERT_EQ(r.code, 0) << r.output;
  const LoadedCheckpoint cp = read_checkpoint((d / "j.h5").string());
  EXPECT_EQ(cp.meta.status, "complete");
  EXPECT_EQ(test_support::state_difference(
                cp.state, read_checkpoint((fixtures() / "jammed.h5").string()).state),
            "");
  EXPECT_FALSE(fs::exists(d / "j.interrupted.h5"));
  fs::remove_all(d);
}

TEST(FuzzStages, Analyze_OptionsOutOfRange_AreRefusedNamingTheOption) {
  const fs::path d = case_dir("analyze_options");
  copy_fixture("jammed.h5", d, "j.h5");
  write_bytes(d / "t.dat", "previous table\n");
  const std::string a = exe("granbeam-analyze");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"stress-strain --in j.h5 --out t.dat --filter-strain 1e300", "--filter-strain"},
      {"stress-strain --in j.h5 --out t.dat --filter-strain nan", "--filter-strain"},
      {"pair-correlation --in j.h5 --out t.dat --bins 2147483647", "--bins"},
      {"pair-correlation --in j.h5 --out t.dat --random-factor 1e9", "--random-factor"},
      {"pair-correlation --in j.h5 --out t.dat --r-max inf", "--r-max"},
      {"displacement --in j.h5 --out t.dat --spacing 1e-9", "--spacing"},
      {"d2min --in j.h5 --out t.dat --cutoff nan", "--cutoff"},
      {"strength-table --in j.h5 --markdown t.dat", "j.h5"},
  };
  for (const auto& [args, culprit] : cases)
    expect_clean_failure(d, a + " " + args, 2, {culprit}, args);
  // Within the ranges, the memory an analysis would allocate is checked against the limit.
  expect_clean_failure(
      d, "env GRANBEAM_MEMORY_LIMIT=1M " + a + " pair-correlation --in j.h5 --out t.dat", 2,
      {"pair-correlation", "needs an estimated"}, "memory limit");
  expect_clean_failure(
      d, "env GRANBEAM_MEMORY_LIMIT=1M " + a + " displacement --in j.h5 --out t.dat --spacing 0.05",
      2, {"displacement", "needs an estimated"}, "memory limit");
  fs::remove_all(d);
}
