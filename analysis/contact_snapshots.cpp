#include "analysis/contact_snapshots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/io/schema.hpp"

namespace granbeam::analysis {

namespace {

constexpr const char* kGroup = schema::kContactSnapshots;

std::vector<std::int64_t> read_int64s(const GranbeamFile& f, const std::string& name,
                                      std::size_t rows, std::size_t per_row) {
  const std::string path = schema::join(kGroup, name);
  if (!h5::exists(f.handle(), path)) f.fail(fmt::format("has no dataset {}", path));
  h5::Id ds(H5Dopen2(f.handle(), path.c_str(), H5P_DEFAULT));
  h5::Id space(H5Dget_space(ds));
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 1)), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  const bool shape_ok = per_row == 1 ? rank == 1 : (rank == 2 && dims[1] == per_row);
  if (!shape_ok || (rows != 0 && dims[0] != rows))
    f.fail(fmt::format("{} has an unexpected shape", path));
  std::vector<std::int64_t> out(dims[0] * per_row);
  if (!out.empty() && H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    f.fail(fmt::format("cannot read {}", path));
  return out;
}

std::vector<double> read_f64s(const GranbeamFile& f, const std::string& name, std::size_t rows,
                              std::size_t per_row) {
  const std::string path = schema::join(kGroup, name);
  if (!h5::exists(f.handle(), path)) f.fail(fmt::format("has no dataset {}", path));
  try {
    if (per_row == 1) return h5::read_doubles(f.handle(), path, {rows});
    return h5::read_doubles(f.handle(), path, {rows, per_row});
  } catch (const std::exception& e) {
    f.fail(e.what());
  }
}

}  // namespace

bool has_contact_snapshots(const GranbeamFile& f) {
  return h5::exists(f.handle(), kGroup);
}

ContactSnapshots read_contact_snapshots(const GranbeamFile& f) {
  if (!has_contact_snapshots(f))
    f.fail(fmt::format("has no contact snapshots ({}; the bend stage writes them)", kGroup));
  ContactSnapshots c;
  {
    h5::Id g(H5Gopen2(f.handle(), kGroup, H5P_DEFAULT));
    if (!h5::has_attribute(g, "mu")) f.fail(fmt::format("{} has no attribute mu", kGroup));
    c.mu = h5::read_double_attribute(g, "mu");
  }
  c.step = read_int64s(f, "step", 0, 1);
  const std::size_t s = c.step.size();
  c.time = read_f64s(f, "time", s, 1);
  c.frame = read_int64s(f, "frame", s, 1);
  c.epsilon = read_f64s(f, "epsilon", s, 1);
  c.sigma = read_f64s(f, "sigma", s, 1);
  c.offset = read_int64s(f, "offset", s + 1, 1);
  c.normal_force = read_f64s(f, "normal_force", 0, 1);
  const std::size_t m = c.normal_force.size();
  c.pair = read_int64s(f, "pair", m, 2);
  c.tangential_force = read_f64s(f, "tangential_force", m, 1);
  c.coulomb_ratio = read_f64s(f, "coulomb_ratio", m, 1);
  c.normal = read_f64s(f, "normal", m, 3);
  c.overlap = read_f64s(f, "overlap", m, 1);
  if (c.offset.front() != 0 || c.offset.back() != static_cast<std::int64_t>(m))
    f.fail(fmt::format("{}/offset must run from 0 to the {} contact rows", kGroup, m));
  for (std::size_t k = 0; k < s; ++k)
    if (c.offset[k + 1] < c.offset[k])
      f.fail(fmt::format("{}/offset decreases at snapshot {}", kGroup, k));
  return c;
}

ContactForceSummary contact_force_summary(const ContactSnapshots& c, std::size_t begin,
                                          std::size_t end, double threshold) {
  ContactForceSummary s;
  s.contacts = end - begin;
  if (s.contacts == 0) {
    s.mean_force = s.mean_normal = s.mean_tangential = s.coulomb_fraction =
        std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  for (std::size_t k = begin; k < end; ++k) {
    const double fn = c.normal_force[k], ft = std::abs(c.tangential_force[k]);
    s.mean_force += std::hypot(fn, ft);
    s.mean_normal += fn;
    s.mean_tangential += ft;
    const double q = c.coulomb_ratio[k];
    if (std::isnan(q))
      ++s.undefined_ratio;
    else if (q >= threshold)
      ++s.at_limit;
  }
  const auto n = static_cast<double>(s.contacts);
  s.mean_force /= n, s.mean_normal /= n, s.mean_tangential /= n;
  s.coulomb_fraction = static_cast<double>(s.at_limit) / n;
  return s;
}

}  // namespace granbeam::analysis
