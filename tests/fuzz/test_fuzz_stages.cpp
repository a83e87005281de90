// Fuzz family "stages": inputs and resumes of granbeam-prepare, -jam and -bend, and
// granbeam-analyze's options and files.
#include <fmt/ranges.h>

#include <chrono>

#include "sim/core/error.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/stages/stage_output.hpp"
#include "tests/fuzz/edit_files.hpp"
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
      {exe("granbeam-analyze") + " stress-strain --in j.h5 --out x.dat --summary j.h5", "j.h5"},
      // Through a folder that does not exist: granbeam-analyze would create `missing`, and the
      // rename would then land on the input.
      {exe("granbeam-analyze") + " voronoi --in j.h5 --out missing/../j.h5", "j.h5"},
      {exe("granbeam-analyze") + " coordination --in j.h5 --out missing/deeper/../../j.h5", "j.h5"},
      {stage("jam", "--config b.toml --in p.h5 --out missing/../p.h5"), "p.h5"}};
  for (const auto& [cmd, file] : cases) expect_clean_failure(d, cmd, 2, {file, "input"}, cmd);
  fs::remove_all(d);
}

// A missing output folder: the stages and granbeam-run refuse it by name before any work;
// granbeam-analyze creates the folders of its tables (docs/checkpoint-format.md, "Crash safety").
TEST(FuzzStages, MissingOutputFolder_IsRefusedByTheStagesAndCreatedByAnalyze) {
  const fs::path d = case_dir("stage_out_missing_folder");
  copy_fixture("packing.h5", d, "p.h5");
  copy_fixture("jammed.h5", d, "j.h5");
  fs::copy_file(kTinyBeam, d / "b.toml");
  expect_clean_failure(d, stage("jam", "--config b.toml --in p.h5 --out missing/j2.h5"), 2,
                       {"--out", "missing", "does not exist"}, "jam into a missing folder");
  expect_clean_failure(d, stage("prepare", "--config b.toml --out missing/p2.h5"), 2,
                       {"--out", "missing", "does not exist"}, "prepare into a missing folder");
  expect_clean_failure(d, exe("granbeam-run") + " --config b.toml --out missing/r.h5", 2,
                       {"--out", "missing", "does not exist"}, "run into a missing folder");
  const CommandResult r = run_command("cd " + d.string() + " && " + exe("granbeam-analyze") +
                                      " coordination --in j.h5 --out new/t.dat");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::is_regular_file(d / "new" / "t.dat"));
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

TEST(FuzzStages, Analyze_WithAllowPartial_ReadsAStoppedStageAndNotesItsStatusInTheHeader) {
  // Monitoring a long stage from its periodic checkpoint: the frames so far, marked as partial.
  const fs::path d = case_dir("analyze_partial");
  copy_fixture("jam_part.h5", d);
  const CommandResult r =
      run_command(exe("granbeam-analyze") + " beam-properties --allow-partial --in " +
                  q(d / "jam_part.h5") + " --out " + q(d / "t.dat"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(d / "t.dat");
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  EXPECT_NE(text.find("jam_part.h5 config_sha256="), std::string::npos) << text;
  EXPECT_NE(text.find("status=interrupted (partial"), std::string::npos) << text;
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

// An output option given with an empty value is refused by name before the analysis runs (an
// option not given is empty as well: the count of the option tells them apart).
TEST(FuzzStages, Analyze_OutputOptionGivenEmpty_IsRefusedByNameBeforeAnyWork) {
  const fs::path d = case_dir("analyze_empty_out");
  copy_fixture("jammed.h5", d, "j.h5");
  const std::string a = exe("granbeam-analyze");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"voronoi --in j.h5 --out ''", "--out"},
      {"coordination --in j.h5 --out ''", "--out"},
      {"beam-properties --in j.h5 --markdown ''", "--markdown"},
      {"stress-strain --in j.h5 --out t.dat --summary ''", "--summary"},
      {"d2min --in j.h5 --out t.dat --autocorrelation ''", "--autocorrelation"},
  };
  for (const auto& [args, option] : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    expect_clean_failure(d, a + " " + args, 2, {option, "empty"}, args);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0)
        << args << ": refused only after the analysis";
  }
  fs::remove_all(d);
}

// A malformed friction-fit table: the message names the file, the line (or note) and the token,
// never the library call that failed.
TEST(FuzzStages, StrengthTable_MalformedDat_IsRefusedNamingFileLineAndToken) {
  const fs::path d = case_dir("strength_bad_dat");
  const std::string head = "# friction-fit\n# E_p = 1e7 Pa\n# Y0 = 2e4 Pa\n";
  write_bytes(d / "bad.dat", head + "0.1 2.5\n0.2 abc\n");
  write_bytes(d / "prefix.dat", head + "0.1 2.5x\n");
  write_bytes(d / "note.dat", "# friction-fit\n# E_p = ten Pa\n# Y0 = 2e4 Pa\n0.1 2.5\n");
  write_bytes(d / "t.md", "previous table\n");
  const std::string a = exe("granbeam-analyze") + " strength-table --markdown t.md --in ";
  expect_clean_failure(d, a + "bad.dat", 2, {"bad.dat", "line 5", "'abc'"}, "bad token");
  expect_clean_failure(d, a + "prefix.dat", 2, {"prefix.dat", "line 4", "'2.5x'"},
                       "number with a tail");
  expect_clean_failure(d, a + "note.dat", 2, {"note.dat", "E_p", "'ten'"}, "bad note");
  fs::remove_all(d);
}

// Bend's --resume carries the contact snapshots of the file resumed from into its output: the
// offsets into the contact rows are checked (from 0, never decreasing, ending at the row count)
// before they slice anything. (A unit-level case: no bend checkpoint among the fixtures.)
TEST(FuzzStages, BendResume_ContactSnapshotOffsetsOutOfRange_AreBadInputNamingTheDataset) {
  const fs::path d = case_dir("snapshot_offsets");
  ContactSnapshots c;
  c.step = {10, 20};
  c.frame = {1, 2};
  c.time = {1e-3, 2e-3};
  c.epsilon = {1e-4, 2e-4};
  c.sigma = {1.0, 2.0};
  c.offset = {0, 1, 3};
  c.pair = {0, 1, 0, 2, 1, 2};
  c.normal_force = {1.0, 2.0, 3.0};
  c.tangential_force = {0.1, 0.2, 0.3};
  c.coulomb_ratio = {0.1, 0.2, 0.3};
  c.overlap = {1e-6, 2e-6, 3e-6};
  c.normal = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const fs::path file = d / "bend_part.h5";
  {
    h5::Id f(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    write_snapshots(f, c, 0.5);
  }
  auto read = [&] {
    h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    return read_snapshots(f, 3);
  };
  EXPECT_EQ(read().normal_force.size(), 3u);
  const std::vector<std::vector<long long>> bad = {
      {0, 100, 3}, {0, 2, 1}, {0, 1, 1000000}, {-5, 1, 3}, {0, -9000000000, 3}};
  for (const auto& offset : bad) {
    replace_dataset(file, "/contacts/grains/offset", offset, {3}, H5T_STD_I64LE, H5T_NATIVE_LLONG);
    try {
      (void)read();
      ADD_FAILURE() << "offsets " << fmt::format("{}", fmt::join(offset, ", ")) << " accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bend_part.h5"), std::string::npos) << what;
      EXPECT_NE(what.find("/contacts/grains/offset"), std::string::npos) << what;
    }
  }
  fs::remove_all(d);
}
