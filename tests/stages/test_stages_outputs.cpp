// What granbeam-bend writes besides the observables (docs/stages.md): contact snapshots in
// /contacts/grains, the cyclic option, and signal checkpoints that --resume finishes with the
// bits of an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include <toml++/toml.h>

#include "tests/stages/stage_fixture.hpp"

using namespace granbeam;
using namespace granbeam::stage_test;

namespace {

const std::string kG = "/contacts/grains/";

struct Snapshots {
  std::vector<long long> step, frame, offset, pair;
  std::vector<double> time, epsilon, sigma, fn, ft, ratio, normal, overlap;
  double mu = -1.0;
  std::size_t size() const { return step.size(); }
};

Snapshots read_snapshots(const fs::path& f) {
  Snapshots s;
  s.step = int64s(f, kG + "step");
  s.frame = int64s(f, kG + "frame");
  s.offset = int64s(f, kG + "offset");
  s.pair = int64s(f, kG + "pair");
  s.time = doubles(f, kG + "time");
  s.epsilon = doubles(f, kG + "epsilon");
  s.sigma = doubles(f, kG + "sigma");
  s.fn = doubles(f, kG + "normal_force");
  s.ft = doubles(f, kG + "tangential_force");
  s.ratio = doubles(f, kG + "coulomb_ratio");
  s.normal = doubles(f, kG + "normal");
  s.overlap = doubles(f, kG + "overlap");
  const hid_t h = open_granbeam_file(f.string());
  h5::Id g(H5Gopen2(h, kG.c_str(), H5P_DEFAULT));
  s.mu = h5::read_double_attribute(g, "mu");
  g.reset();
  H5Fclose(h);
  return s;
}

// Nominal strain rate of the bend stage: rod speed x 108 h / (23 L^2) with the monitor's L, h.
double nominal_strain_rate(const fs::path& f) {
  const LoadedCheckpoint cp = read_checkpoint(f.string());
  const toml::table t = toml::parse(cp.config_toml);
  const double len = t["effects"]["beam_monitor"]["length"].value_or(0.0);
  const double h = t["effects"]["beam_monitor"]["height"].value_or(0.0);
  return std::abs(cp.state.cylinders[0].velocity.z) * 108.0 * h / (23.0 * len * len);
}

}  // namespace

TEST(StagesOutputs, Bend_SnapshotsAtConfiguredStrainsOnFrames) {
  const BeamConfig b = smoke_config();
  const fs::path f = smoke_outputs() / "bending.h5";
  const Snapshots s = read_snapshots(f);
  const auto frame_step = int64s(f, "/particles/grains/position/step");
  const auto frame_time = doubles(f, "/particles/grains/position/time");
  const auto eps = observable(f, "epsilon"), sigma = observable(f, "sigma");
  ASSERT_GE(frame_step.size(), 3u);
  const long long every = frame_step[1] - frame_step[0];  // steps per output frame
  const long long per = std::llround(b.snapshot_strain / b.output_strain);
  ASSERT_EQ(per, 10);  // smoke: 2.5e-3 / 2.5e-4
  const double rate = nominal_strain_rate(f);
  const double final_strain = (frame_time.back() - frame_time.front()) * rate;
  // Snapshots at 0, d, 2d, ... of nominal strain while they fit, plus the last frame.
  const std::size_t on_grid =
      static_cast<std::size_t>(std::floor((frame_step.back() - frame_step[0]) / (per * every))) + 1;
  const bool last_on_grid = (frame_step.back() - frame_step[0]) % (per * every) == 0;
  ASSERT_EQ(s.size(), on_grid + (last_on_grid ? 0 : 1));
  EXPECT_EQ(s.size(), static_cast<std::size_t>(std::floor(final_strain / b.snapshot_strain)) + 2)
      << "final nominal strain " << final_strain;
  EXPECT_EQ(s.frame.front(), 0);
  EXPECT_EQ(s.frame.back(), static_cast<long long>(frame_step.size()) - 1);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const auto fr = static_cast<std::size_t>(s.frame[k]);
    ASSERT_LT(fr, frame_step.size());
    EXPECT_EQ(s.step[k], frame_step[fr]);
    EXPECT_EQ(s.time[k], frame_time[fr]);
    EXPECT_EQ(s.epsilon[k], eps[fr]);  // the observables of that frame, bit for bit
    EXPECT_EQ(s.sigma[k], sigma[fr]);
    if (k + 1 < s.size()) {
      EXPECT_EQ(s.step[k] - s.step[0], static_cast<long long>(k) * per * every);
      // Nominal strain k d; frames are a whole number of steps (1/every relative rounding).
      EXPECT_NEAR((s.time[k] - s.time[0]) * rate, k * b.snapshot_strain,
                  k * b.snapshot_strain / static_cast<double>(every) + 1e-12);
    }
  }
  EXPECT_EQ(s.mu, b.mu_p);
}

TEST(StagesOutputs, Bend_SnapshotContactsAreConsistent) {
  const fs::path f = smoke_outputs() / "bending.h5";
  const Snapshots s = read_snapshots(f);
  const auto radius = doubles(f, "/particles/grains/radius");
  const auto pos = doubles(f, "/particles/grains/position/value");
  const long long n = static_cast<long long>(radius.size());
  const std::size_t m = s.fn.size();
  ASSERT_EQ(s.offset.size(), s.size() + 1);
  EXPECT_EQ(s.offset.front(), 0);
  EXPECT_EQ(s.offset.back(), static_cast<long long>(m));
  std::size_t sliding = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    ASSERT_LE(s.offset[k], s.offset[k + 1]);
    EXPECT_GT(s.offset[k + 1] - s.offset[k], n);  // a jammed beam: z > 2
    const double* x = &pos[static_cast<std::size_t>(s.frame[k]) * 3 * radius.size()];
    for (auto c = static_cast<std::size_t>(s.offset[k]);
         c < static_cast<std::size_t>(s.offset[k + 1]); ++c) {
      const long long i = s.pair[2 * c], j = s.pair[2 * c + 1];
      ASSERT_TRUE(i >= 0 && i < j && j < n) << i << " " << j;
      if (c > static_cast<std::size_t>(s.offset[k])) {
        ASSERT_TRUE(std::make_pair(s.pair[2 * c - 2], s.pair[2 * c - 1]) < std::make_pair(i, j));
      }
      // Geometry against the frame's positions and the radii.
      const double d[3] = {x[3 * j] - x[3 * i], x[3 * j + 1] - x[3 * i + 1],
                           x[3 * j + 2] - x[3 * i + 2]};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.normal[3 * c + a], d[a] / r, 1e-12);
      EXPECT_NEAR(s.overlap[c], radius[i] + radius[j] - r, 1e-15);
      EXPECT_GT(s.overlap[c], 0.0);
      EXPECT_GE(s.fn[c], 0.0);  // Hertz-Brilliantov is never attractive
      EXPECT_GE(s.ft[c], 0.0);
      if (std::isnan(s.ratio[c])) {
        // mu F_n,cap = 0: the tangential law gives no force, and the normal force is 0.
        EXPECT_EQ(s.ft[c], 0.0);
        EXPECT_EQ(s.fn[c], 0.0);
      } else {
        EXPECT_LE(s.ratio[c], 1.0 + 1e-9);
        sliding += s.ratio[c] > 1.0 - 1e-9;
      }
    }
  }
  EXPECT_GT(sliding, 0u);  // some contacts slide (at the Coulomb limit) while bending
}

TEST(StagesOutputs, Bend_SnapshotNormalForcesMatchHertzFromPositions) {
  // Independent of the simulation's code: Hertz F_el = (4/3) E* sqrt(R_eff) xi^1.5 from the
  // frame's positions and the radii, E* = E / (2 (1 - nu^2)) for two grains.
  const BeamConfig b = smoke_config();
  const fs::path f = smoke_outputs() / "bending.h5";
  const Snapshots s = read_snapshots(f);
  const auto radius = doubles(f, "/particles/grains/radius");
  const auto pos = doubles(f, "/particles/grains/position/value");
  const auto vel = doubles(f, "/particles/grains/velocity/value");
  const std::size_t n = radius.size();
  const double e_star = b.youngs_modulus / (2.0 * (1.0 - b.poisson_ratio * b.poisson_ratio));
  const double a_diss = b.dissipation_A;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double* x = &pos[static_cast<std::size_t>(s.frame[k]) * 3 * n];
    const double* v = &vel[static_cast<std::size_t>(s.frame[k]) * 3 * n];
    double sum_fn = 0.0, sum_el = 0.0, damping_bound = 0.0;
    for (auto c = static_cast<std::size_t>(s.offset[k]);
         c < static_cast<std::size_t>(s.offset[k + 1]); ++c) {
      const auto i = static_cast<std::size_t>(s.pair[2 * c]),
                 j = static_cast<std::size_t>(s.pair[2 * c + 1]);
      double d2 = 0.0, dv2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        d2 += (x[3 * j + a] - x[3 * i + a]) * (x[3 * j + a] - x[3 * i + a]);
        dv2 += (v[3 * j + a] - v[3 * i + a]) * (v[3 * j + a] - v[3 * i + a]);
      }
      const double xi = radius[i] + radius[j] - std::sqrt(d2);
      const double rho =
          4.0 / 3.0 * e_star * std::sqrt(radius[i] * radius[j] / (radius[i] + radius[j]));
      sum_fn += s.fn[c];
      sum_el += rho * xi * std::sqrt(xi);
      // The damping part is rho (3/2) A sqrt(xi) xi_dot with |xi_dot| <= |v_j - v_i|; the law
      // saw the half-step velocities, which differ from the frame's by dt F/(2m): a factor 2 on
      // the frame's relative speeds covers it at these quasi-static speeds.
      damping_bound += rho * 1.5 * a_diss * std::sqrt(xi) * 2.0 * std::sqrt(dv2);
    }
    EXPECT_NEAR(sum_fn, sum_el, damping_bound + 1e-9 * sum_el) << "snapshot " << k;
    EXPECT_LT(damping_bound, 0.05 * sum_el) << "snapshot " << k;  // the check is tight
  }
  // The last snapshot is the checkpoint's state: with the half-step velocities of its force
  // evaluation, v - dt F / (2 m), each contact's Hertz-Brilliantov force is reproduced.
  const LoadedCheckpoint cp = read_checkpoint(f.string());
  const ParticleArrays& p = cp.state.particles;
  const double dt = cp.state.dt;
  const std::size_t last = s.size() - 1;
  ASSERT_EQ(s.step[last], cp.state.step);
  for (auto c = static_cast<std::size_t>(s.offset[last]);
       c < static_cast<std::size_t>(s.offset[last + 1]); ++c) {
    const auto i = static_cast<std::size_t>(s.pair[2 * c]),
               j = static_cast<std::size_t>(s.pair[2 * c + 1]);
    const Vec3 d = p.position[j] - p.position[i];
    const double r = norm(d);
    const Vec3 nij = d * (1.0 / r);
    const Vec3 vi = p.velocity[i] - p.force[i] * (0.5 * dt * p.inv_mass[i]);
    const Vec3 vj = p.velocity[j] - p.force[j] * (0.5 * dt * p.inv_mass[j]);
    const double xi = p.radius[i] + p.radius[j] - r;
    const double xi_dot = dot(vi - vj, nij);  // approach speed
    const double rho =
        4.0 / 3.0 * e_star * std::sqrt(p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]));
    const double fn = std::max(0.0, rho * std::sqrt(xi) * (xi + 1.5 * a_diss * xi_dot));
    EXPECT_NEAR(s.fn[c], fn, 1e-9 * (fn + s.ft[c]) + 1e-15) << "contact " << c;
  }
}

TEST(StagesOutputs, Bend_RecordingSnapshotsDoesNotChangeTheRun) {
  // Snapshots at every frame (the recording path of the contact law at every frame's step)
  // leave the dynamics unchanged, and every 10th of them is the default run's snapshot.
  const BeamConfig b = smoke_config();
  const fs::path cfg = smoke_variant("snap", "output_strain = 2.5e-4",
                                     "output_strain = 2.5e-4\nsnapshot_strain = 2.5e-4");
  const std::string base =
      (fs::temp_directory_path() / ("gb_snap_" + std::to_string(::getpid()))).string();
  const CommandResult r = run_command(stage_cmd(
      "bend", "--config " + cfg.string() + " --in " + (smoke_outputs() / "jammed.h5").string() +
                  " --out " + base + ".h5 --threads 2"));
  ASSERT_EQ(r.code, 0) << r.output;
  const LoadedCheckpoint a = read_checkpoint((smoke_outputs() / "bending.h5").string());
  const LoadedCheckpoint c = read_checkpoint(base + ".h5");
  EXPECT_EQ(test_support::state_difference(a.state, c.state), "");
  const Snapshots every = read_snapshots(base + ".h5"),
                  def = read_snapshots(smoke_outputs() / "bending.h5");
  ASSERT_GT(every.size(), def.size());
  for (std::size_t k = 0; k < def.size(); ++k) {
    const auto it = std::find(every.step.begin(), every.step.end(), def.step[k]);
    ASSERT_NE(it, every.step.end());
    const auto e = static_cast<std::size_t>(it - every.step.begin());
    const auto a0 = static_cast<std::size_t>(def.offset[k]),
               a1 = static_cast<std::size_t>(def.offset[k + 1]);
    const auto e0 = static_cast<std::size_t>(every.offset[e]);
    ASSERT_EQ(every.offset[e + 1] - every.offset[e], def.offset[k + 1] - def.offset[k]);
    for (std::size_t q = 0; q < a1 - a0; ++q) {
      EXPECT_EQ(every.pair[2 * (e0 + q)], def.pair[2 * (a0 + q)]);
      EXPECT_EQ(std::memcmp(&every.fn[e0 + q], &def.fn[a0 + q], sizeof(double)), 0);
      EXPECT_EQ(std::memcmp(&every.ft[e0 + q], &def.ft[a0 + q], sizeof(double)), 0);
    }
  }
  remove_outputs(base);
  fs::remove(cfg);
  (void)b;
}

namespace {

// Starts granbeam-<stage> with `args` (and --log-level warn) in a child process.
pid_t spawn_stage(const std::string& stage, std::vector<std::string> args) {
  const std::string prog = exe("granbeam-" + stage);
  args.insert(args.begin(), prog);
  args.insert(args.end(), {"--log-level", "warn"});
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(prog.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// The make pipeline's rule: if <out>.interrupted.h5 exists, rerun the stage with
// --resume <out>.interrupted.h5 --out <out>. Starts `stage` (input `in`, none for prepare),
// sends SIGTERM once its run loop writes `running` (a temporary file) and has run a little,
// resumes on 2 threads and compares with the smoke fixture's uninterrupted `reference`.
void expect_sigterm_then_resume_gives(const std::string& stage, const std::string& in,
                                      const std::string& running_suffix,
                                      const std::string& reference) {
  const std::string base =
      (fs::temp_directory_path() / ("gb_sig_" + stage + std::to_string(::getpid()))).string();
  remove_outputs(base);
  std::vector<std::string> args = {"--config", kSmoke, "--out", base + ".h5"};
  if (!in.empty()) args.insert(args.end(), {"--in", in});
  const pid_t pid = spawn_stage(stage, args);
  ASSERT_GT(pid, 0);
  // Once the output's temporary file exists the run loop is going; let it run a little.
  const std::string tmp = base + running_suffix + std::to_string(pid);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(tmp) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 3) << stage << " finished before the signal (machine too fast?)";
  ASSERT_TRUE(fs::exists(base + ".interrupted.h5"));
  EXPECT_FALSE(fs::exists(base + ".h5"));
  const LoadedCheckpoint part = read_checkpoint(base + ".interrupted.h5");
  EXPECT_EQ(part.meta.status, "interrupted");
  const CommandResult r = run_command(
      stage_cmd(stage, "--resume " + base + ".interrupted.h5 --out " + base + ".h5 --threads 2"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(file_difference(smoke_outputs() / reference, base + ".h5", provenance_or_travel), "");
  EXPECT_EQ(read_checkpoint(base + ".h5").cost.segments, 2);
  remove_outputs(base);
  fs::remove(base + ".grow.h5");
  fs::remove(base + ".grow.h5.xdmf");
}

}  // namespace

TEST(StagesOutputs, Prepare_SigtermDuringGrowthThenResumeGivesTheUninterruptedFile) {
  expect_sigterm_then_resume_gives("prepare", "", ".grow.h5.tmp.", "packing.h5");
}

TEST(StagesOutputs, Jam_SigtermThenResumeGivesTheUninterruptedFile) {
  expect_sigterm_then_resume_gives("jam", (smoke_outputs() / "packing.h5").string(), ".h5.tmp.",
                                   "jammed.h5");
}

TEST(StagesOutputs, Bend_SigtermThenResumeGivesTheUninterruptedFile) {
  expect_sigterm_then_resume_gives("bend", (smoke_outputs() / "jammed.h5").string(), ".h5.tmp.",
                                   "bending.h5");
}

// A SIGKILL leaves no chance to checkpoint: what survives is the last periodic checkpoint
// (--checkpoint-minutes, here at every frame). Killed once in the first segment and once in the
// second, whose periodic checkpoints replace the very file it resumed from, the bend resumed a
// third time ends with the bits of the uninterrupted run, and removes the checkpoint it superseded.
TEST(StagesOutputs, Bend_SigkillAfterPeriodicCheckpointsThenResumeGivesTheUninterruptedFile) {
  const std::string base =
      (fs::temp_directory_path() / ("gb_kill_bend" + std::to_string(::getpid()))).string();
  const std::string ckpt = base + ".interrupted.h5", out = base + ".h5";
  const std::vector<std::string> every_frame = {"--checkpoint-minutes", "1e-9"};
  remove_outputs(base);
  // Runs until a periodic checkpoint of the loading phase (after the relaxation on the supports)
  // differs in step from `before`, then kills.
  auto kill_after_next_checkpoint = [&](std::vector<std::string> args, long long before) {
    args.insert(args.end(), every_frame.begin(), every_frame.end());
    const pid_t pid = spawn_stage("bend", args);
    ASSERT_GT(pid, 0);
    const auto t0 = std::chrono::steady_clock::now();
    auto written = [&] {
      if (!fs::exists(ckpt)) return false;
      try {
        const LoadedCheckpoint cp = read_checkpoint(ckpt);
        return cp.meta.stage == "bend" && cp.state.step != before;
      } catch (const std::exception&) {
        return false;  // renamed away while read: look again
      }
    };
    while (!written() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "bend ended before SIGKILL (machine too fast?)";
    EXPECT_FALSE(fs::exists(out));
  };
  kill_after_next_checkpoint(
      {"--config", kSmoke, "--in", (smoke_outputs() / "jammed.h5").string(), "--out", out}, -1);
  const LoadedCheckpoint first = read_checkpoint(ckpt);
  EXPECT_EQ(first.meta.status, "interrupted");
  EXPECT_NE(first.meta.note.find("periodic"), std::string::npos) << first.meta.note;
  kill_after_next_checkpoint({"--resume", ckpt, "--out", out}, first.state.step);
  EXPECT_GT(read_checkpoint(ckpt).state.step, first.state.step);
  const CommandResult r = run_command(stage_cmd(
      "bend", "--resume " + ckpt + " --out " + out + " --threads 2 --checkpoint-minutes 1e-9"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(file_difference(smoke_outputs() / "bending.h5", out, provenance_or_travel), "");
  EXPECT_EQ(read_checkpoint(out).cost.segments, 3);
  EXPECT_FALSE(fs::exists(ckpt));
  remove_outputs(base);
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    if (e.path().filename().string().rfind(fs::path(base).filename().string(), 0) == 0)
      fs::remove(e.path());  // the temporary files the kills left
}

namespace {

// The smoke beam bent cyclically at speed-up 100 to epsilon 0.005 (unloading at 0.002), its
// loading ramped over 10 ms (2.5 periods of its ~4 ms bending mode) and its reversals taking
// `reversal` seconds (0: one step). Returns the output's base path ("" when the run failed).
std::string cyclic_smoke_run(const std::string& name, double reversal, const std::string& extra) {
  std::string text = smoke_text();
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"speed_up = 500.0", "speed_up = 100.0"},
           {"loading_ramp_time = 0.0", "loading_ramp_time = 0.01"},
           {"epsilon_max = 0.01", "epsilon_max = 0.005\ncyclic = true\ncyclic_epsilon = 0.002\n" +
                                      fmt::format("reversal_time = {}\n#", reversal)},
           {"output_strain = 2.5e-4", "output_strain = 1.0e-4"}}) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("smoke config lacks " + from);
    text.replace(at, from.size(), to);
  }
  const std::string base =
      (fs::temp_directory_path() / ("gb_" + name + "_" + std::to_string(::getpid()))).string();
  std::ofstream(base + ".toml") << text;
  const CommandResult r = run_command(stage_cmd(
      "bend", "--config " + base + ".toml --in " + (smoke_outputs() / "jammed.h5").string() +
                  " --out " + base + ".h5" + extra));
  fs::remove(base + ".toml");
  EXPECT_EQ(r.code, 0) << r.output;
  return r.code == 0 ? base : "";
}

// Frames [first, end) of each run of equal loading_direction.
std::vector<std::pair<std::size_t, std::size_t>> loading_phases(const std::vector<double>& dir) {
  std::vector<std::pair<std::size_t, std::size_t>> phase{{0, dir.size()}};
  for (std::size_t k = 1; k < dir.size(); ++k)
    if (dir[k] != dir[k - 1]) phase.back().second = k, phase.push_back({k, dir.size()});
  return phase;
}

// rms of y about its least-squares cubic in x over [from, to), relative to y's range there: the
// share of an oscillation about a smooth branch.
double wobble(const std::vector<double>& x, const std::vector<double>& y, std::size_t from,
              std::size_t to) {
  const std::size_t n = to - from;
  double mx = 0.0, sx = 0.0;
  for (std::size_t k = from; k < to; ++k) mx += x[k] / n;
  for (std::size_t k = from; k < to; ++k) sx += (x[k] - mx) * (x[k] - mx) / n;
  sx = std::sqrt(sx);
  // Normal equations of the cubic in u = (x - mean) / sd, solved by Gaussian elimination.
  std::array<std::array<double, 5>, 4> m{};
  for (std::size_t k = from; k < to; ++k) {
    const double u = (x[k] - mx) / sx;
    const std::array<double, 4> p{1.0, u, u * u, u * u * u};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) m[i][j] += p[i] * p[j];
      m[i][4] += p[i] * y[k];
    }
  }
  for (int c = 0; c < 4; ++c)
    for (int r = c + 1; r < 4; ++r) {
      const double f = m[r][c] / m[c][c];
      for (int j = c; j < 5; ++j) m[r][j] -= f * m[c][j];
    }
  std::array<double, 4> coef{};
  for (int r = 3; r >= 0; --r) {
    double v = m[r][4];
    for (int j = r + 1; j < 4; ++j) v -= m[r][j] * coef[j];
    coef[r] = v / m[r][r];
  }
  double ss = 0.0, lo = y[from], hi = y[from];
  for (std::size_t k = from; k < to; ++k) {
    const double u = (x[k] - mx) / sx;
    const double d = coef[0] + u * (coef[1] + u * (coef[2] + u * coef[3])) - y[k];
    ss += d * d, lo = std::min(lo, y[k]), hi = std::max(hi, y[k]);
  }
  return std::sqrt(ss / n) / (hi - lo);
}

}  // namespace

TEST(StagesOutputs, Bend_CyclicRampedReversals_KeepTheRodsOnTheBeamAndHalveTheUnloadingsWobble) {
  // Reversals over 10 ms (2.5 bending periods) against reversals within one step, same beam.
  const std::string ramped = cyclic_smoke_run("cyc_ramped", 0.01, "");
  const std::string sudden = cyclic_smoke_run("cyc_sudden", 0.0, "");
  ASSERT_FALSE(ramped.empty());
  ASSERT_FALSE(sudden.empty());
  const double cyclic_epsilon = 0.002, reload_force = 0.1;  // the run's and the default
  std::map<std::string, double> unloading_wobble;
  for (const std::string& base : {ramped, sudden}) {
    SCOPED_TRACE(base);
    const auto eps = observable(base + ".h5", "epsilon");
    const auto time = doubles(base + ".h5", "/observables/epsilon/time");
    const auto sigma = observable(base + ".h5", "sigma");
    const auto force = observable(base + ".h5", "rod_force");
    const auto phase = loading_phases(observable(base + ".h5", "loading_direction"));
    ASSERT_EQ(phase.size(), 3u);
    ASSERT_GE(phase[1].second - phase[1].first, 10u);
    EXPECT_GE(eps.back(), 0.005);
    unloading_wobble[base] = wobble(time, sigma, phase[1].first, phase[1].second);
    if (base != ramped) continue;
    // The rods come to rest at the top near cyclic_epsilon: the reversal starts early by the
    // secant estimate of the strain the rods still add while they slow down (20%: the measured
    // strain's lag behind the rods' path, which the secant leaves out).
    const double top = *std::max_element(eps.begin(), eps.begin() + phase[1].second);
    EXPECT_NEAR(top, cyclic_epsilon, 0.2 * cyclic_epsilon);
    // From first contact to the end the rods never leave the beam: the unloading turns back
    // before the force is gone (at reload_force of the top force, predicted the same way).
    const auto first = std::find_if(force.begin(), force.end(), [](double f) { return f > 0.0; });
    ASSERT_NE(first, force.end());
    const double f_top = *std::max_element(force.begin(), force.begin() + phase[1].second);
    const double f_low =
        *std::min_element(force.begin() + phase[1].first, force.begin() + phase[2].first + 10);
    EXPECT_GT(*std::min_element(first, force.end()), 0.0);
    EXPECT_GT(f_low, 0.0);
    EXPECT_LT(f_low, 2.0 * reload_force * f_top);
  }
  // sigma about a smooth unloading branch: the ramped reversal excites at most half the
  // oscillation of the sudden one (the residual of a mode of period P after a cycloidal ramp of
  // duration T falls as (P/T)^3, docs/physics.md; T/P = 2.5 here).
  EXPECT_LT(unloading_wobble[ramped], 0.5 * unloading_wobble[sudden])
      << "ramped " << unloading_wobble[ramped] << " sudden " << unloading_wobble[sudden];
  remove_outputs(ramped);
  remove_outputs(sudden);
}

TEST(StagesOutputs, Bend_CyclicStoppedInTheMiddleOfAReversal_ResumesToTheSameBits) {
  // The reversal in progress is part of the checkpoint (the rods' velocity change): a run
  // stopped half-way through the second one and resumed ends with the uninterrupted run's bits.
  const std::string full = cyclic_smoke_run("cyc_full", 0.01, "");
  ASSERT_FALSE(full.empty());
  const LoadedCheckpoint f = read_checkpoint(full + ".h5");
  const VelocityChange& second = f.state.cylinders[0].change;
  ASSERT_TRUE(second.recorded());
  ASSERT_LT(second.to.z, 0.0);  // the last reversal recorded is the one into reloading
  const double until = second.start + 0.5 * second.duration;
  const std::string part =
      cyclic_smoke_run("cyc_part", 0.01, fmt::format(" --until {:.17g}", until));
  ASSERT_FALSE(part.empty());
  const LoadedCheckpoint p = read_checkpoint(part + ".h5");
  ASSERT_EQ(p.meta.status, "interrupted");
  ASSERT_TRUE(p.state.cylinders[0].change.active_at(p.state.time));
  const CommandResult r =
      run_command(stage_cmd("bend", "--resume " + part + ".h5 --out " + part + ".cont.h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(test_support::state_difference(f.state, read_checkpoint(part + ".cont.h5").state), "");
  remove_outputs(full);
  remove_outputs(part);
  remove_outputs(part + ".cont");
}

TEST(StagesOutputs, Bend_CyclicUnloadsAndReloadsToEpsilonMax) {
  // The paper's inset: unload at epsilon = 0.002, reload. Rods at speed-up 100 instead of the
  // smoke beam's 500: a reversal must be slow compared with the beam's bending period (~4 ms).
  const BeamConfig smoke = smoke_config();
  const fs::path cfg =
      smoke_variant("cyclic", "epsilon_max = 0.01",
                    "epsilon_max = 0.003\ncyclic = true\ncyclic_epsilon = 0.002\nspeed_up = 100.0\n"
                    "output_strain = 1.0e-4\n#");
  std::string text;
  {
    std::ifstream in(cfg);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  // The smoke file's own speed_up and output_strain lines: drop them (keys may appear once).
  for (const char* key : {"speed_up = 500.0", "output_strain = 2.5e-4"}) {
    const auto at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    text.replace(at, std::string(key).size(), "#");
  }
  std::ofstream(cfg) << text;
  const BeamConfig b = read_beam_config_file(cfg.string());
  ASSERT_TRUE(b.cyclic);
  const std::string base =
      (fs::temp_directory_path() / ("gb_cyclic_" + std::to_string(::getpid()))).string();
  const CommandResult r = run_command(
      stage_cmd("bend", "--config " + cfg.string() + " --in " +
                            (smoke_outputs() / "jammed.h5").string() + " --out " + base + ".h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto eps = observable(base + ".h5", "epsilon"), sigma = observable(base + ".h5", "sigma");
  const auto dir = observable(base + ".h5", "loading_direction");
  ASSERT_EQ(dir.size(), eps.size());
  // Phases: loading (+1), unloading (-1), reloading (+1), each a run of frames.
  std::vector<std::pair<std::size_t, std::size_t>> phase{{0, 0}};
  for (std::size_t k = 1; k < dir.size(); ++k)
    if (dir[k] != dir[k - 1]) phase.push_back({k, k});
  for (std::size_t p = 0; p < phase.size(); ++p)
    phase[p].second = p + 1 < phase.size() ? phase[p + 1].first : dir.size();
  ASSERT_EQ(phase.size(), 3u);
  ASSERT_EQ(dir[0], 1.0);
  ASSERT_EQ(dir[phase[1].first], -1.0);
  ASSERT_GE(phase[1].second - phase[1].first, 5u);
  // Unloading: both epsilon and sigma come well down (the beam rings, so frame by frame they
  // wobble; the phase as a whole goes down).
  const std::size_t u0 = phase[1].first, u1 = phase[1].second - 1;
  // The rods turn at the first check (every 100 steps) with epsilon >= cyclic_epsilon; the next
  // frame is within the ringing's wobble (~20%) of it.
  EXPECT_NEAR(eps[u0], b.cyclic_epsilon, 0.2 * b.cyclic_epsilon);
  EXPECT_LT(eps[u1], 0.5 * eps[u0]);
  EXPECT_LT(sigma[u1], 0.5 * sigma[u0]);
  // Reloading reaches epsilon_max.
  EXPECT_GE(eps.back(), b.epsilon_max);
  EXPECT_EQ(dir.back(), 1.0);
  // Least-squares slopes d sigma / d epsilon of the first loading and of the unloading.
  auto slope = [&](std::size_t from, std::size_t to) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (std::size_t k = from; k < to; ++k)
      sx += eps[k], sy += sigma[k], sxx += eps[k] * eps[k], sxy += eps[k] * sigma[k], ++n;
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  };
  const double loading = slope(phase[0].first, phase[0].second);
  const double unloading = slope(phase[1].first, phase[1].second);
  // Both slopes probe the same contact network; plastic rearrangements can only soften the
  // loading branch, and below epsilon = 0.002 this beam is nearly elastic (unloading returns to
  // epsilon ~ 0). So the ratio must be near 1; the window [0.5, 2] leaves room for the ringing
  // (an epsilon wobble of ~20% of the range, which also biases a least-squares slope low).
  EXPECT_GT(loading, 1.0e6) << "loading slope";
  EXPECT_GT(unloading, 0.5 * loading) << "unloading " << unloading << " loading " << loading;
  EXPECT_LT(unloading, 2.0 * loading) << "unloading " << unloading << " loading " << loading;
  (void)smoke;
  remove_outputs(base);
  fs::remove(cfg);
}
