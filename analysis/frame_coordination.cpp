#include "analysis/frame_coordination.hpp"

#include <array>
#include <cstdint>

namespace granbeam::analysis {

std::vector<int> frame_wall_contacts(const GranbeamFile& f, long frame, const std::vector<Vec3>& x,
                                     const std::vector<double>& r) {
  const bool last = f.frame_index(frame) + 1 == f.frame_count();
  std::vector<Vec3> pp, pn, mv;
  std::vector<std::array<std::uint32_t, 3>> mt;
  if (last) f.final_planes(pp, pn);
  if (!f.membrane_frame(frame, mv, mt) && last) f.final_membrane(mv, mt);
  std::vector<int> walls = plane_contact_counts(x, r, pp, pn);
  const std::vector<int> membrane = membrane_contact_counts(x, r, mv, mt);
  for (std::size_t k = 0; k < walls.size(); ++k) walls[k] += membrane[k];
  return walls;
}

Coordination frame_coordination(const GranbeamFile& f, long frame) {
  const std::vector<Vec3> x = f.positions(frame);
  const std::vector<double> r = f.radii(frame);
  return coordination(x.size(), find_contacts(x, r), frame_wall_contacts(f, frame, x, r));
}

}  // namespace granbeam::analysis
