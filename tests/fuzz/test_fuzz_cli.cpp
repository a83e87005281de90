// Fuzz family "CLI": outputs that would replace an input or a special file, inputs that are not
// regular files, out-of-range options and --set assignments, resume semantics of granbeam-run.
#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <tuple>

#include "sim/io/checkpoint.hpp"
#include "tests/fuzz/fixtures.hpp"

using namespace granbeam;
using namespace granbeam::fuzz;

namespace {

// A folder with the scene (s.toml), a hard link and a symbolic link to it, a sub-folder, a FIFO,
// a symbolic-link loop and a previous output (prev.h5) whose bits must survive every case.
fs::path cli_dir(const std::string& name) {
  const fs::path d = case_dir(name);
  fs::copy_file(kScene, d / "s.toml");
  fs::create_hard_link(d / "s.toml", d / "hard.toml");
  fs::create_symlink("s.toml", d / "link.toml");
  fs::create_directories(d / "sub");
  ::mkfifo((d / "fifo").c_str(), 0644);
  fs::create_symlink("loop_b", d / "loop_a");
  fs::create_symlink("loop_a", d / "loop_b");
  write_bytes(d / "prev.h5", "a previous output that no failing run may touch\n");
  return d;
}

const std::string kRun = exe("granbeam-run") +
                         " --set run.duration=2e-3 --set run.output_interval=2.5e-4 "
                         "--log-level warn";

}  // namespace

TEST(FuzzCli, Run_OutEqualToInput_IsRefusedBeforeAnyWork) {
  const fs::path d = cli_dir("out_is_input");
  const std::vector<std::string> spellings = {"s.toml", "./sub/../s.toml", "hard.toml", "link.toml",
                                              (d / "s.toml").string()};
  for (const std::string& out : spellings)
    expect_clean_failure(d, kRun + " --config s.toml --out " + out, 2, {"--out", out, "input"},
                         "--out " + out);
  fs::remove_all(d);
}

TEST(FuzzCli, Outputs_SpecialFilesFoldersAndEmptyNames_AreRefusedBeforeAnyWork) {
  const fs::path d = cli_dir("out_special");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sub", "directory"},
      {"''", "empty"},
      {"fifo", "FIFO"},
      {"nowhere/x.h5", "does not exist"},
      {"loop_a", "loop"}};
  for (const auto& [out, what] : cases)
    expect_clean_failure(d, kRun + " --config s.toml --out " + out, 2, {what}, "--out " + out);
  // A device node stays a device node (the temp-and-rename replaced it when run as root).
  struct stat before {};
  ASSERT_EQ(::stat("/dev/full", &before), 0);
  expect_clean_failure(d, kRun + " --config s.toml --out /dev/full", 2,
                       {"/dev/full", "character device"}, "--out /dev/full");
  struct stat after {};
  ASSERT_EQ(::stat("/dev/full", &after), 0);
  EXPECT_TRUE(S_ISCHR(after.st_mode));
  EXPECT_EQ(after.st_ino, before.st_ino);
  fs::remove_all(d);
}

// CLI11 checks required options before unknown ones; a mistyped option is named, not the
// option it was meant to be.
TEST(FuzzCli, UnknownOption_IsNamedBeforeAMissingRequiredOne) {
  const fs::path d = cli_dir("unknown_option");
  for (const std::string& cmd :
       {exe("granbeam-run") + " --config s.toml --ot o.h5", exe("granbeam-jam") + " --ot o.h5",
        exe("granbeam-bend") + " --config s.toml --ot o.h5", exe("granbeam-inspect") + " --ot",
        exe("granbeam-analyze") + " coordination --in prev.h5 --ot z.dat"})
    expect_clean_failure(d, cmd, 2, {"not expected", "--ot"}, cmd);
  fs::remove_all(d);
}

TEST(FuzzCli, Inputs_FifoLoopFolderAndMissingFile_FailAtOnceNamingTheFile) {
  const fs::path d = cli_dir("inputs");
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& [in, what] :
       std::vector<std::pair<std::string, std::string>>{{"fifo", "FIFO"},
                                                        {"loop_a", "loop"},
                                                        {"sub", "directory"},
                                                        {"missing.toml", "not exist"}}) {
    expect_clean_failure(d, kRun + " --config " + in + " --out o.h5", 2, {in, what},
                         "--config " + in);
    expect_clean_failure(d, kRun + " --resume " + in + " --out o.h5", 2, {in, what},
                         "--resume " + in);
    expect_clean_failure(d, stage("jam", "--config s.toml --in " + in + " --out o.h5"), 2,
                         {in, what}, "jam --in " + in);
    expect_clean_failure(d, exe("granbeam-analyze") + " voronoi --in " + in + " --out o.dat", 2,
                         {in, what}, "analyze --in " + in);
    expect_clean_failure(d, exe("granbeam-inspect") + " " + in, 2, {in, what}, "inspect " + in);
  }
  // None of them blocked (a FIFO without a writer blocked open() before).
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
  fs::remove_all(d);
}

TEST(FuzzCli, UntilAndCheckpointMinutesOutOfRange_AreRefusedNamingTheOption) {
  const fs::path d = cli_dir("until");
  for (const std::string v : {"inf", "-inf", "nan", "-1", "-1e-300"}) {
    expect_clean_failure(d, kRun + " --config s.toml --out prev.h5 --until=" + v, 2, {"--until", v},
                         "run --until " + v);
    expect_clean_failure(d, stage("prepare", "--config s.toml --out prev.h5 --until=" + v), 2,
                         {"--until"}, "prepare --until " + v);
  }
  for (const std::string v : {"nan", "inf", "-1"})
    expect_clean_failure(d, kRun + " --config s.toml --out prev.h5 --checkpoint-minutes=" + v, 2,
                         {"--checkpoint-minutes"}, "--checkpoint-minutes " + v);
  fs::remove_all(d);
}

TEST(FuzzCli, Run_UntilBeyondTheEnd_RunsToTheEndAndIsComplete) {
  const fs::path d = case_dir("until_far");
  for (const std::string v : {"1e300", "1.7e308"}) {
    const CommandResult r =
        run_command(scene_run("--out " + (d / "o.h5").string() + " --until " + v));
    ASSERT_EQ(r.code, 0) << r.output;
    const LoadedCheckpoint cp = read_checkpoint((d / "o.h5").string());
    EXPECT_EQ(cp.meta.status, "complete") << v;
    EXPECT_EQ(cp.state.step, read_checkpoint((fixtures() / "run.h5").string()).state.step) << v;
  }
  fs::remove_all(d);
}

TEST(FuzzCli, Set_MalformedAssignments_AreRefusedNamingTheKey) {
  const fs::path d = cli_dir("set");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"'run.duration=2e-3\nrun.dt=1'", "line break"},
      {"walls.plane.99999999999999999999.label=x", "99999999999999999999"},
      {"particles.18446744073709551616.random.count=1", "18446744073709551616"},
      {"run..duration=1", "empty part"},
      {"run.duration", "KEY=VALUE"},
      {"'run.duration=1 2'", "run.duration"}};
  for (const auto& [set, what] : cases)
    expect_clean_failure(d, kRun + " --config s.toml --out prev.h5 --set " + set, 2, {what},
                         "--set " + set);
  fs::remove_all(d);
}

TEST(FuzzCli, Run_ResumeOfACompleteFile_IsRefused) {
  const fs::path d = case_dir("resume_complete");
  copy_fixture("run.h5", d);
  expect_clean_failure(d, kRun + " --resume run.h5 --out more.h5", 2, {"run.h5", "complete"},
                       "resume complete");
  fs::remove_all(d);
}

TEST(FuzzCli, Run_ResumeWithSetThatChangesTheStoredScene_IsRefused) {
  const fs::path d = case_dir("resume_set");
  copy_fixture("part.h5", d);
  for (const std::string set : {"run.duration=3e-3", "particles.0.random.count=41", "run.dt=1e-7",
                                "materials.grain.friction=0.5"})
    expect_clean_failure(d, exe("granbeam-run") + " --resume part.h5 --out o.h5 --set " + set, 2,
                         {"--set", set, "part.h5"}, "--set " + set);
}

TEST(FuzzCli, Run_ResumeWithSetThatRepeatsTheStoredValue_ContinuesTheRun) {
  const fs::path d = case_dir("resume_same");
  copy_fixture("part.h5", d);
  const CommandResult r = run_command(exe("granbeam-run") + " --resume " + q(d / "part.h5") +
                                      " --out " + q(d / "o.h5") + " --set run.duration=2e-3");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(test_support::state_difference(read_checkpoint((d / "o.h5").string()).state,
                                           read_checkpoint((fixtures() / "run.h5").string()).state),
            "");
  fs::remove_all(d);
}

TEST(FuzzCli, Run_StoppedByUntil_IsInterruptedAndItsCheckpointGoesOnceResumedToTheEnd) {
  EXPECT_EQ(read_checkpoint((fixtures() / "part.h5").string()).meta.status, "interrupted");
  const fs::path d = case_dir("resume_removes");
  copy_fixture("part.h5", d, "o.interrupted.h5");
  const CommandResult r = run_command(exe("granbeam-run") + " --resume " +
                                      q(d / "o.interrupted.h5") + " --out " + q(d / "o.h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(read_checkpoint((d / "o.h5").string()).meta.status, "complete");
  // The output supersedes the checkpoint it resumed from: no stale <out>.interrupted.h5.
  EXPECT_FALSE(fs::exists(d / "o.interrupted.h5"));
  EXPECT_FALSE(fs::exists(d / "o.interrupted.h5.xdmf"));
  fs::remove_all(d);
}

// The files a scene names (a LAMMPS data file) are inputs: neither --out nor the files written
// beside it may replace them.
TEST(FuzzCli, Run_OutEqualToAFileTheSceneReads_IsRefusedBeforeAnyWork) {
  const fs::path d = case_dir("out_is_scene_file");
  fs::create_directories(d / "sub");
  write_bytes(d / "g.data",
              "LAMMPS data\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
              "Atoms # sphere\n\n1 1 0.002 2000 0.2 0.2 0.2\n2 1 0.002 2000 0.6 0.6 0.6\n");
  fs::copy_file(d / "g.data", d / "o.interrupted.data");
  write_bytes(d / "s.toml",
              "[run]\nduration = 1e-4\n[materials.grain]\n[effects.contacts]\n"
              "[particles.lammps_data]\nmaterial = \"grain\"\nfile = \"g.data\"\n");
  write_bytes(d / "t.toml",
              "[run]\nduration = 1e-4\n[materials.grain]\n[effects.contacts]\n"
              "[particles.lammps_data]\nmaterial = \"grain\"\nfile = \"o.interrupted.data\"\n");
  const std::string run = exe("granbeam-run") + " --log-level warn";
  for (const std::string out : {"g.data", "./sub/../g.data"})
    expect_clean_failure(d, run + " --config s.toml --out " + out, 2, {"--out", out, "g.data"},
                         "--out " + out);
  // --out o.data writes its checkpoints to o.interrupted.data.
  expect_clean_failure(d, run + " --config t.toml --out o.data", 2,
                       {"checkpoint", "o.interrupted.data", "input"}, "checkpoint over the data");
  // The scene itself is fine: it runs.
  const CommandResult r =
      run_command("cd " + d.string() + " && " + run + " --config s.toml --out ok.h5");
  EXPECT_EQ(r.code, 0) << r.output;
  fs::remove_all(d);
}

// A resume checks the checkpoint path beside --out as well: a loop of links or a folder there is
// bad input named by path, not a library error after the run.
TEST(FuzzCli, Run_ResumeWithABadCheckpointPathBesideOut_IsRefusedNamingIt) {
  const fs::path d = case_dir("resume_bad_interrupted");
  copy_fixture("part.h5", d);
  fs::create_symlink("loop_b", d / "o.interrupted.h5");
  fs::create_symlink("o.interrupted.h5", d / "loop_b");
  fs::create_directories(d / "p.interrupted.h5");
  expect_clean_failure(d, exe("granbeam-run") + " --resume part.h5 --out o.h5", 2,
                       {"o.interrupted.h5", "loop"}, "interrupted path is a loop");
  expect_clean_failure(d, exe("granbeam-run") + " --resume part.h5 --out p.h5", 2,
                       {"p.interrupted.h5", "directory"}, "interrupted path is a folder");
  fs::remove_all(d);
}

namespace {

std::vector<std::string> error_lines(const std::string& output, const std::string& exe_name) {
  std::vector<std::string> out;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.find(exe_name + ": error: ") == 0) out.push_back(line);
  return out;
}

}  // namespace

TEST(FuzzCli, Run_SceneWithSeveralUnknownKeys_PrintsOneErrorLineEachInFileOrder) {
  const fs::path d = case_dir("several_problems");
  std::ifstream in(kScene);
  std::string text(std::istreambuf_iterator<char>(in), {});
  write_bytes(d / "s.toml", text + "\n[effects.gravty]\n[junk]\nx = 1\n");
  const auto r = run_command("cd " + d.string() + " && " + kRun +
                             " --set run.sed=4 --config s.toml --out o.h5");
  EXPECT_EQ(r.code, 2) << r.output;
  const auto lines = error_lines(r.output, "granbeam-run");
  ASSERT_EQ(lines.size(), 3u) << r.output;
  EXPECT_EQ(lines[0],
            "granbeam-run: error: s.toml: unknown key 'run.sed' (did you mean "
            "'run.seed'?)");
  EXPECT_EQ(lines[1],
            "granbeam-run: error: s.toml: unknown key 'effects.gravty' (did you mean "
            "'effects.gravity'?)");
  EXPECT_EQ(lines[2], "granbeam-run: error: s.toml: unknown key 'junk'");
  EXPECT_FALSE(fs::exists(d / "o.h5"));
  fs::remove_all(d);
}

TEST(FuzzCli, Stage_BeamWithAMisspelledTable_NamesTheTypoBeforeTheMissingTable) {
  const fs::path d = case_dir("beam_typo");
  std::ifstream in(kTinyBeam);
  std::string text(std::istreambuf_iterator<char>(in), {});
  text.replace(text.find("[grains]"), 8, "[grain]");
  write_bytes(d / "b.toml", text);
  const auto r = run_command("cd " + d.string() + " && " + exe("granbeam-prepare") +
                             " --config b.toml --out p.h5 --log-level warn");
  EXPECT_EQ(r.code, 2) << r.output;
  const auto lines = error_lines(r.output, "granbeam-prepare");
  ASSERT_EQ(lines.size(), 2u) << r.output;
  EXPECT_EQ(lines[0],
            "granbeam-prepare: error: b.toml: unknown key 'grain' (did you mean 'grains'?)");
  EXPECT_NE(lines[1].find("b.toml: missing table [grains]"), std::string::npos) << r.output;
  fs::remove_all(d);
}

TEST(FuzzCli, Help_OfEveryExecutable_ExitsZeroShowsDefaultsAndPointsToItsFormatDoc) {
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"granbeam-run", "docs/scene-format.md", "--threads INT:INT in [1 - 1024]=1"},
      {"granbeam-prepare", "docs/beam-format.md", "warn,error}=info"},
      {"granbeam-jam", "docs/beam-format.md", "warn,error}=info"},
      {"granbeam-bend", "docs/beam-format.md", "warn,error}=info"},
      {"granbeam-inspect", "docs/checkpoint-format.md", "--json"},
      {"granbeam-analyze", "docs/analysis.md", "SUBCOMMAND --help"},
      {"granbeam-sweep", "docs/pipeline.md", "--list"}};
  for (const auto& [name, doc, shown] : cases) {
    const auto r = run_command(exe(name) + " --help");
    EXPECT_EQ(r.code, 0) << name << "\n" << r.output;
    EXPECT_NE(r.output.find(doc), std::string::npos) << name << "\n" << r.output;
    EXPECT_NE(r.output.find(shown), std::string::npos) << name << "\n" << r.output;
  }
  // A subcommand's options with their defaults.
  const auto pc = run_command(exe("granbeam-analyze") + " pair-correlation --help");
  EXPECT_EQ(pc.code, 0) << pc.output;
  EXPECT_NE(pc.output.find("--bins INT:POSITIVE=100"), std::string::npos) << pc.output;
}
