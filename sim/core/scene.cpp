#include "sim/core/scene.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "sim/boundaries/wall_contacts.hpp"
#include "sim/contact/hertz_brilliantov_normal.hpp"
#include "sim/contact/particle_contacts.hpp"
#include "sim/contact/tangential_laws.hpp"
#include "sim/core/error.hpp"
#include "sim/core/key_rules.hpp"
#include "sim/core/placement.hpp"
#include "sim/core/rng.hpp"
#include "sim/effects/background_damping.hpp"
#include "sim/effects/beam_monitor.hpp"
#include "sim/effects/gravity.hpp"
#include "sim/effects/radius_growth.hpp"
#include "sim/io/file_checks.hpp"
#include "sim/io/lammps_data.hpp"
#include "sim/membrane/membrane_scene.hpp"

namespace granbeam {

namespace {

// Memory per particle for the estimate that refuses a scene before it allocates: the state
// arrays (~200 B), contact history, neighbour lists and the pair kernel's buffers. An upper
// estimate: measured runs hold less.
constexpr double kBytesPerParticle = 2048.0;

Material read_material(const ConfigTable& t, const std::string& name) {
  Material m;
  m.name = name;
  // Defaults are the paper's grain (docs/physics.md, "Particles"); see Material.
  m.density = t.number("density", m.density, rules::kDensity);
  m.youngs_modulus = t.number("youngs_modulus", m.youngs_modulus, rules::kYoungsModulus);
  m.poisson_ratio = t.number("poisson_ratio", m.poisson_ratio, rules::kPoissonRatio);
  m.dissipation_A = t.number("dissipation_A", m.dissipation_A, rules::kDissipationA);
  m.friction = t.number("friction", m.friction, rules::kFriction);
  m.tangential_damping =
      t.number("tangential_damping", m.tangential_damping, rules::kTangentialDamping);
  return m;
}

int material_index(const MaterialTable& table, const ConfigTable& t, const std::string& key) {
  const std::string name = t.string(key);
  const int i = table.index_of(name);
  if (i < 0) t.fail(key, fmt::format("unknown material '{}' (define [materials.{}])", name, name));
  return i;
}

Vec3 unit_vector(const ConfigTable& t, const std::string& key) {
  const Vec3 v = t.vec3(key);
  const double n = norm(v);
  if (!(n > 0.0)) t.fail(key, "must be a non-zero vector");
  return v * (1.0 / n);
}

void read_particles(const ConfigTable& t, const MaterialTable& mats, ParticleArrays& p, Rng& rng,
                    const std::string& base_dir, std::vector<std::string>& read_files) {
  // An explicit particle, a generator, or both in the same table (TOML nests [particles.random]
  // into the last [[particles]] element).
  if (t.has("position")) {
    const int m = material_index(mats, t, "material");
    const double r = t.number("radius", rules::kGrainRadius.lo, rules::kGrainRadius.hi, "m");
    p.add(t.vec3("position"), t.vec3("velocity", {}), t.vec3("angular_velocity", {}), r,
          mats.material(m).density, m);
  }
  if (auto g = t.table("random")) {
    RandomPlacement spec;
    spec.count = static_cast<std::size_t>(g->integer("count", 0, 0, 100000000));
    if (spec.count == 0) g->fail("count", "missing or zero (number of particles)");
    spec.box_min = g->vec3("box_min");
    spec.box_max = g->vec3("box_max");
    const auto r = g->numbers("radius", 2);
    constexpr KeyRule kR = rules::kGrainRadius;
    if (!(r[0] >= kR.lo && r[1] >= r[0] && r[1] <= kR.hi))
      g->fail("radius",
              fmt::format("expected [r_min, r_max] in m with {:g} <= r_min <= r_max <= {:g}", kR.lo,
                          kR.hi));
    // What the particles will hold (state, contact and neighbour buffers, output frames).
    check_memory_estimate(static_cast<double>(spec.count) * kBytesPerParticle,
                          fmt::format("{}: {}.count = {}", g->source(), g->path(), spec.count));
    spec.radius_min = r[0];
    spec.radius_max = r[1];
    spec.material = material_index(mats, *g, "material");
    spec.density = mats.material(spec.material).density;
    spec.velocity = g->vec3("velocity", {});
    spec.random_speed = g->number("random_speed", 0.0, 0.0, 1.0e3, "m/s");
    const std::size_t first = p.size();
    place_random(p, spec, rng, g->path() + " in " + g->source());
    p.sort_spatially(first);
  }
  if (auto g = t.table("lammps_data")) {
    std::filesystem::path file = g->string("file");
    if (file.is_relative()) file = std::filesystem::path(base_dir) / file;
    const int m = material_index(mats, *g, "material");
    const LammpsData data = read_lammps_data(file.string());
    read_files.push_back(file.string());
    const std::size_t first = p.size();
    for (const LammpsSphere& s : data.atoms)
      p.add(s.position, s.velocity, s.angular_velocity, 0.5 * s.diameter, mats.material(m).density,
            m);
    p.sort_spatially(first);
  }
}

template <class Tangential>
void add_contact_effects(EffectList& effects, State& state, const MaterialTable& mats,
                         ContactTimeStepPolicy policy, bool between_particles,
                         std::vector<PlaneSpec> planes, std::vector<CylinderSpec> cylinders,
                         double skin, const std::optional<MembraneSettings>& membrane) {
  using Normal = HertzBrilliantovNormal;
  if (between_particles)
    effects.push_back(std::make_unique<ParticleContacts<Normal, Tangential>>(mats, policy));
  if (!planes.empty()) {
    if constexpr (Tangential::kHasHistory) state.plane_history.resize(planes.size());
    effects.push_back(std::make_unique<WallContacts<PlaneSpec, Normal, Tangential>>(
        std::move(planes), mats, skin, policy));
  }
  if (!cylinders.empty()) {
    if constexpr (Tangential::kHasHistory) state.cylinder_history.resize(cylinders.size());
    effects.push_back(std::make_unique<WallContacts<CylinderSpec, Normal, Tangential>>(
        std::move(cylinders), mats, skin, policy));
  }
  add_membrane_contacts<Normal, Tangential>(effects, mats, membrane, skin, policy);
}

Scene read_scene(Config& config, const std::string& base_dir, const State* restored) {
  Scene scene;
  scene.source = config.source();
  ConfigTable root = config.root();

  // [run]
  auto run = root.table("run");
  if (!run) throw InputError(fmt::format("{}: missing table [run]", config.source()));
  RunSettings& rs = scene.run;
  rs.duration = run->number("duration", 0.0, 0.0, 1.0e6, "s");
  rs.dt = run->number_or_auto("dt", 1.0e-12, 1.0, "s");
  rs.dt_override = run->boolean("dt_override", false);
  rs.output_interval = run->number("output_interval", 0.0, rules::kOutputInterval);
  rs.seed = static_cast<std::uint64_t>(
      run->integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  rs.output_forces = run->boolean("output_forces", false);
  rs.watchdog_interval = run->integer("watchdog_interval", 1000, 1, 1000000000);
  rs.max_speed = run->number("max_speed", 100.0, 1.0e-6, 1.0e6, "m/s");
  ContactTimeStepPolicy policy;
  policy.auto_fraction = run->number("dt_factor", 0.02, rules::kDtFactor);
  policy.limit_fraction = run->number("dt_limit_factor", 0.1, 1.0e-6, 1.0, "-");
  if (policy.auto_fraction > policy.limit_fraction)
    run->problem("dt_factor",
                 fmt::format("{} exceeds run.dt_limit_factor = {}", policy.auto_fraction,
                             policy.limit_fraction),
                 {"run.dt_limit_factor"});
  if (auto b = root.table("bench")) {
    rs.bench = true;
    rs.bench_warmup_steps = b->integer("warmup_steps", 1000, 0, 1000000000);
    rs.bench_timed_steps = b->integer("timed_steps", 20000, 1, 1000000000);
  }
  if (!rs.bench && !(rs.duration > 0.0))
    run->problem("duration", "missing or zero (simulated time in s)");

  // [materials.NAME] and [[interactions]]
  std::vector<Material> materials;
  if (auto mt = root.table("materials"))
    for (const std::string& name : mt->keys())
      materials.push_back(read_material(*mt->table(name), name));
  if (materials.empty())
    throw InputError(fmt::format("{}: no [materials.NAME] defined", config.source()));

  auto contacts = root.table("effects") ? root.table("effects")->table("contacts") : std::nullopt;
  const double kt_prefactor = contacts ? contacts->number("tangential_stiffness_factor", 2.0,
                                                          rules::kTangentialStiffnessFactor)
                                       : 2.0;
  std::vector<InteractionOverride> overrides;
  {
    MaterialTable names(materials, kt_prefactor);
    for (const ConfigTable& it : root.table_array("interactions")) {
      const auto pair = it.strings("materials");
      if (pair.size() != 2) it.fail("materials", "expected two material names");
      InteractionOverride o;
      o.a = names.index_of(pair[0]);
      o.b = names.index_of(pair[1]);
      if (o.a < 0 || o.b < 0) it.fail("materials", "unknown material name");
      o.friction = it.number("friction", -1.0, rules::kFriction);
      o.dissipation_A = it.number("dissipation_A", -1.0, rules::kDissipationA);
      o.tangential_damping = it.number("tangential_damping", -1.0, rules::kTangentialDamping);
      overrides.push_back(o);
    }
  }
  scene.materials = MaterialTable(materials, kt_prefactor, overrides);
  const MaterialTable& mats = scene.materials;

  // Particles
  State state;
  Rng rng(rs.seed);
  if (restored) {
    root.skip("particles");
    state = *restored;
  } else if (root.is_array("particles")) {
    for (const ConfigTable& t : root.table_array("particles"))
      read_particles(t, mats, state.particles, rng, base_dir, scene.read_files);
  } else if (auto t = root.table("particles")) {
    // `particles` as a plain table: [particles.random] and/or [particles.lammps_data].
    read_particles(*t, mats, state.particles, rng, base_dir, scene.read_files);
  }
  if (!restored) state.rng_state = rng.raw_state();
  for (std::size_t i = 0; i < state.particles.size(); ++i)
    if (state.particles.material[i] >= mats.size())
      throw InputError(
          fmt::format("{}: particle {} refers to material {} but the config defines {}",
                      config.source(), i, state.particles.material[i], mats.size()));
  if (state.particles.size() == 0)
    throw InputError(fmt::format("{}: the scene has no particles", config.source()));

  // Walls (a restored state keeps its wall positions, velocities and forces)
  std::vector<PlaneSpec> planes;
  std::vector<CylinderSpec> cylinders;
  const std::vector<PlaneState> restored_planes =
      restored ? restored->planes : std::vector<PlaneState>{};
  const std::vector<CylinderState> restored_cylinders =
      restored ? restored->cylinders : std::vector<CylinderState>{};
  state.planes.clear();
  state.cylinders.clear();
  if (auto w = root.table("walls")) {
    for (const ConfigTable& t : w->table_array("plane")) {
      PlaneSpec sp;
      sp.label = t.string("label", fmt::format("plane_{}", planes.size()));
      sp.material = material_index(mats, t, "material");
      sp.acts_on = read_wall_targets(t);
      PlaneState ps;
      ps.point = t.vec3("point");
      ps.normal = unit_vector(t, "normal");
      ps.velocity = t.vec3("velocity", {});
      sp.motion = ps.velocity == Vec3{} ? WallMotion::Fixed : WallMotion::Prescribed;
      if (auto servo = t.table("servo")) {
        if (t.has("velocity"))
          t.problem("servo", "a servo plane cannot also have a prescribed velocity",
                    {t.key_path("velocity")});
        sp.motion = WallMotion::Servo;
        sp.servo_target_force = servo->number("target_force", 0.0, 1.0e9, "N");
        sp.servo_gain = servo->number("gain", 0.0, 1.0e6, "m/(s N)");
        sp.servo_max_speed = servo->number("max_speed", 0.0, 1.0e3, "m/s");
      }
      planes.push_back(sp);
      state.planes.push_back(ps);
    }
    for (const ConfigTable& t : w->table_array("cylinder")) {
      CylinderSpec sp;
      sp.label = t.string("label", fmt::format("cylinder_{}", cylinders.size()));
      sp.material = material_index(mats, t, "material");
      sp.radius = t.number("radius", rules::kCylinderRadius.lo, rules::kCylinderRadius.hi,
                           rules::kCylinderRadius.unit);
      sp.acts_on = read_wall_targets(t);
      sp.length = t.number("length", 0.0, 0.0, 1.0e3, "m");
      const std::string side = t.string("side", "outside");
      if (side != "inside" && side != "outside")
        t.problem("side", "expected \"inside\" or \"outside\"");
      sp.inside = side == "inside";
      if (sp.inside && sp.length > 0.0)
        t.problem("length", "a container cylinder (side = \"inside\") is always infinite",
                  {t.key_path("side")});
      CylinderState cs;
      cs.point = t.vec3("point");
      cs.axis = unit_vector(t, "axis");
      cs.velocity = t.vec3("velocity", {});
      sp.ramp_time = t.number("velocity_ramp_time", 0.0, rules::kRampTime);
      sp.ramp_start = t.number("velocity_ramp_start", 0.0, 0.0, 1.0e9, "s");
      if (t.has("velocity_ramp_start") && !(sp.ramp_time > 0.0))
        t.problem("velocity_ramp_start", "needs velocity_ramp_time > 0",
                  {t.key_path("velocity_ramp_time")});
      if (sp.ramp_time > 0.0) {
        // The velocity key is the ramp's final velocity; the rod is at rest before the ramp.
        sp.ramp_velocity = cs.velocity;
        cs.velocity = Vec3{};
      }
      cylinders.push_back(sp);
      state.cylinders.push_back(cs);
    }
  }

  if (restored && (state.planes.size() != restored_planes.size() ||
                   state.cylinders.size() != restored_cylinders.size()))
    throw InputError(
        fmt::format("{}: the checkpoint has {} planes and {} cylinders, the config {} and {}",
                    config.source(), restored_planes.size(), restored_cylinders.size(),
                    state.planes.size(), state.cylinders.size()));
  if (restored) {
    state.planes = restored_planes;
    state.cylinders = restored_cylinders;
  }
  // [membrane], and the walls that act on its vertices.
  const std::optional<MembraneSettings> membrane = read_membrane(root, mats, state);
  finish_wall_targets(planes, cylinders, membrane, config.source());

  {
    std::set<std::string> labels;
    for (const auto& sp : planes)
      if (!labels.insert(sp.label).second || sp.label.find('/') != std::string::npos)
        throw InputError(fmt::format("{}: wall label '{}' is repeated or contains '/'",
                                     config.source(), sp.label));
    for (const auto& sp : cylinders)
      if (!labels.insert(sp.label).second || sp.label.find('/') != std::string::npos)
        throw InputError(fmt::format("{}: wall label '{}' is repeated or contains '/'",
                                     config.source(), sp.label));
  }

  // Neighbour skin: default a fifth of the mean radius.
  double r_mean = 0.0;
  for (double r : state.particles.radius) r_mean += r;
  r_mean /= static_cast<double>(state.particles.size());
  const double skin = run->number("neighbor_skin", 0.2 * r_mean, 0.0, 1.0, "m");

  // Effects: exactly those the scene lists.
  EffectList effects;
  if (!contacts && (!planes.empty() || !cylinders.empty()))
    throw InputError(fmt::format("{}: walls need [effects.contacts] to choose the contact law",
                                 config.source()));
  if (auto eff = root.table("effects")) {
    if (contacts) {
      const std::string normal = contacts->string("normal", "hertz_brilliantov");
      if (normal != HertzBrilliantovNormal::kName)
        contacts->problem(
            "normal",
            fmt::format("unknown normal law '{}' (available: hertz_brilliantov)", normal));
      const std::string tangential = contacts->string("tangential", "kruggel_emden");
      policy.reference_speed = contacts->number("reference_speed", 1.0, 1.0e-6, 1.0e3, "m/s");
      const std::string kernel = contacts->string("kernel", "vectorized");
      if (kernel != "vectorized" && kernel != "scalar")
        contacts->problem("kernel", "expected \"vectorized\" or \"scalar\" (the reference path)");
      policy.kernel = kernel == "scalar" ? ContactKernel::Scalar : ContactKernel::Vectorized;
      policy.radii_fixed = !eff->has("radius_growth");
      const bool pairs = contacts->boolean("between_particles", true);
      // mu = 0 for every pair means no tangential force at all: run the frictionless loop and
      // allocate no spring history (docs/physics.md, "Tangential force").
      bool any_friction = false;
      for (int a = 0; a < mats.size(); ++a)
        for (int b = 0; b < mats.size(); ++b) any_friction |= mats.pair(a, b).friction > 0.0;
      if (tangential == KruggelEmdenTangential::kName && any_friction)
        add_contact_effects<KruggelEmdenTangential>(effects, state, mats, policy, pairs, planes,
                                                    cylinders, skin, membrane);
      else if (tangential == NoTangential::kName || tangential == KruggelEmdenTangential::kName)
        add_contact_effects<NoTangential>(effects, state, mats, policy, pairs, planes, cylinders,
                                          skin, membrane);
      else
        contacts->fail("tangential",
                       fmt::format("unknown tangential law '{}' (available: kruggel_emden, none)",
                                   tangential));
    }
    if (auto g = eff->table("gravity"))
      effects.push_back(std::make_unique<Gravity>(g->vec3("acceleration", {0.0, 0.0, -9.81})));
    if (auto d = eff->table("background_damping"))
      effects.push_back(std::make_unique<BackgroundDamping>(d->number(
          "rate", rules::kDampingRate.lo, rules::kDampingRate.hi, rules::kDampingRate.unit)));
    if (auto g = eff->table("radius_growth")) {
      std::vector<double> dens;
      for (const Material& m : mats.materials()) dens.push_back(m.density);
      effects.push_back(std::make_unique<RadiusGrowth>(g->number("rate", 0.0, 1.0e6, "1/s"), dens));
    }
    if (auto b = eff->table("beam_monitor")) {
      // Measurements of the beam stages (docs/stages.md); adds no force.
      BeamMonitorSettings bm;
      bm.length = b->number("length", 0.0, 0.0, 10.0, "m");
      bm.height = b->number("height", 0.0, 0.0, 10.0, "m");
      bm.depth = b->number("depth", 0.0, 0.0, 10.0, "m");
      bm.reference_z = b->number("reference_z", 0.0, -10.0, 10.0, "m");
      bm.pressure = b->number("pressure", 0.0, 0.0, 1.0e9, "Pa");
      bm.growth_rate = b->number("growth_rate", 0.0, 0.0, 1.0e6, "1/s");
      const auto count =
          static_cast<std::size_t>(b->integer("deflection_vertex_count", 0, 0, 100000000));
      if (count > 0)
        for (double v : b->numbers("deflection_vertices", count)) {
          if (!(v >= 0.0 && v < static_cast<double>(state.membrane.size())) || v != std::floor(v))
            b->fail("deflection_vertices",
                    fmt::format("{} is not a membrane vertex index (an integer below {})", v,
                                state.membrane.size()));
          bm.deflection_vertices.push_back(static_cast<std::uint32_t>(v));
        }
      const int m = material_index(mats, *b, "material");
      bm.grain_rho_factor = mats.pair(m, m).hertz_factor;
      effects.push_back(std::make_unique<BeamMonitor>(std::move(bm)));
    }
  }
  if (membrane) add_membrane_effects(effects, *membrane);
  // [stage]: written by the stage executables (docs/stages.md) for their own resume logic.
  root.skip("stage");
  for (const auto& e : effects) scene.effect_names.push_back(e->name());

  config.check();
  scene.resolved_toml = config.text();
  scene.effective_config = config.effective_text();
  scene.simulation = std::make_unique<Simulation>(std::move(state), std::move(effects), skin);
  return scene;
}

}  // namespace

Scene build_scene(Config& config, const std::string& base_dir, const State* restored) {
  try {
    return read_scene(config, base_dir, restored);
  } catch (const ConfigProblemsError&) {
    throw;
  } catch (const InputError& e) {
    // A check that stopped the reading may be a typo's consequence: name the typo first.
    config.rethrow_with_typos(e);
  }
}

Scene load_scene_text(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides, const std::string& base_dir,
                      const State* restored) {
  Config c = Config::from_string(text, source);
  for (const std::string& o : overrides) c.set(o);
  return build_scene(c, base_dir, restored);
}

Scene load_scene_table(toml::table table, const std::string& source, const std::string& base_dir,
                       const State* restored) {
  Config c = Config::from_table(std::move(table), source);
  return build_scene(c, base_dir, restored);
}

Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  Config c = Config::from_file(path);
  for (const std::string& o : overrides) c.set(o);
  std::string base = std::filesystem::path(path).parent_path().string();
  return build_scene(c, base.empty() ? "." : base);
}

}  // namespace granbeam
