#include "sim/io/lammps_data.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include <fmt/format.h>

#include "sim/core/error.hpp"
#include "sim/core/file_checks.hpp"

namespace granbeam {

LammpsData read_lammps_data(const std::string& path) {
  require_regular_input(path, "LAMMPS data file");
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open LAMMPS data file", path));
  LammpsData d;
  long long natoms = -1;
  std::string line, section;
  int lineno = 0;
  std::unordered_map<long long, std::size_t> index;
  auto fail = [&](const std::string& what) {
    throw InputError(fmt::format("{}:{}: {}", path, lineno, what));
  };
  std::getline(in, line);  // the first line is a comment by definition
  ++lineno;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string body = line.substr(0, line.find('#'));
    std::istringstream ss(body);
    std::string first;
    if (!(ss >> first)) continue;
    if (first == "Atoms" || first == "Velocities" || first == "Masses") {
      section = first;
      if (first == "Atoms" && line.find("sphere") == std::string::npos)
        fail("Atoms section is not atom_style sphere");
      continue;
    }
    if (section.empty()) {
      std::istringstream hs(body);
      double a, b;
      std::string w1, w2;
      if (body.find("atoms") != std::string::npos) {
        hs >> natoms;
      } else if (hs >> a >> b >> w1 >> w2) {
        if (w1 == "xlo")
          d.box_lo.x = a, d.box_hi.x = b;
        else if (w1 == "ylo")
          d.box_lo.y = a, d.box_hi.y = b;
        else if (w1 == "zlo")
          d.box_lo.z = a, d.box_hi.z = b;
      }
      continue;
    }
    std::istringstream rs(body);
    if (section == "Atoms") {
      LammpsSphere s;
      int type;
      if (!(rs >> s.id >> type >> s.diameter >> s.density >> s.position.x >> s.position.y >>
            s.position.z))
        fail("expected 'id type diameter density x y z'");
      // The scene's plausible radii are below 1 m (diameters below 2 m).
      if (!(s.diameter > 0.0 && s.diameter < 2.0))
        fail(fmt::format("diameter {} m is outside (0, 2) m", s.diameter));
      if (!(s.density > 0.0 && std::isfinite(s.density)))
        fail(fmt::format("density {} is not a positive finite number", s.density));
      if (!is_finite(s.position)) fail("position is not finite");
      if (!index.emplace(s.id, d.atoms.size()).second)
        fail(fmt::format("atom id {} appears twice", s.id));
      d.atoms.push_back(s);
    } else if (section == "Velocities") {
      long long id;
      Vec3 v, w;
      if (!(rs >> id >> v.x >> v.y >> v.z >> w.x >> w.y >> w.z))
        fail("expected 'id vx vy vz wx wy wz'");
      if (!is_finite(v) || !is_finite(w)) fail("velocity is not finite");
      auto it = index.find(id);
      if (it == index.end()) fail(fmt::format("velocity for unknown atom id {}", id));
      d.atoms[it->second].velocity = v;
      d.atoms[it->second].angular_velocity = w;
    }
  }
  if (natoms < 0) throw InputError(fmt::format("{}: header has no 'N atoms' line", path));
  if (static_cast<long long>(d.atoms.size()) != natoms)
    throw InputError(fmt::format("{}: header says {} atoms, Atoms section has {} (truncated file?)",
                                 path, natoms, d.atoms.size()));
  std::sort(d.atoms.begin(), d.atoms.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  return d;
}

}  // namespace granbeam
