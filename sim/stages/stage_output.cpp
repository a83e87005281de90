#include "sim/stages/stage_output.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "sim/core/error.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/hdf5_util.hpp"
#include "sim/io/schema.hpp"
#include "sim/io/xdmf.hpp"

namespace granbeam {

namespace {

constexpr const char* kGroup = schema::kContactSnapshots;

// Datasets of one time series group (H5MD step/time/value), each with frames along axis 0.
const char* const kSeries[3] = {schema::name::kStep, schema::name::kTime, schema::name::kValue};

bool is_series(hid_t group) {
  for (const char* n : kSeries)
    if (H5Lexists(group, n, H5P_DEFAULT) <= 0) return false;
  return true;
}

// Paths (below `root`) of every time series group, depth first in name order.
void find_series(hid_t file, const std::string& path, std::vector<std::string>& out) {
  h5::Id g(H5Gopen2(file, path.c_str(), H5P_DEFAULT));
  if (!g.valid()) return;
  if (is_series(g)) {
    out.push_back(path);
    return;
  }
  std::vector<std::string> children;
  H5Literate(
      g, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &children);
  for (const std::string& c : children) {
    H5O_info_t info;
    if (H5Oget_info_by_name2(g, c.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) continue;
    if (info.type == H5O_TYPE_GROUP) find_series(file, path + "/" + c, out);
  }
}

struct Frames {
  h5::Id ds, type;
  std::vector<hsize_t> dims;
  std::size_t frame_bytes = 0;
};

Frames open_frames(hid_t file, const std::string& path) {
  Frames f;
  f.ds = h5::Id(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  if (!f.ds.valid()) throw std::runtime_error("cannot open " + path);
  h5::Id file_type(H5Dget_type(f.ds));
  f.type = h5::Id(H5Tget_native_type(file_type, H5T_DIR_ASCEND));
  h5::Id space(H5Dget_space(f.ds));
  f.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, f.dims.data(), nullptr);
  if (f.dims.empty()) throw std::runtime_error(path + " is not a frame series");
  f.frame_bytes = H5Tget_size(f.type);
  for (std::size_t i = 1; i < f.dims.size(); ++i) f.frame_bytes *= f.dims[i];
  return f;
}

void frame_io(const Frames& f, hsize_t index, void* buf, bool write) {
  std::vector<hsize_t> start(f.dims.size(), 0), count = f.dims;
  start[0] = index;
  count[0] = 1;
  h5::Id fspace(H5Dget_space(f.ds));
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  h5::Id mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  const herr_t e = write ? H5Dwrite(f.ds, f.type, mspace, fspace, H5P_DEFAULT, buf)
                         : H5Dread(f.ds, f.type, mspace, fspace, H5P_DEFAULT, buf);
  h5::check(e, write ? "write frame" : "read frame (corrupt?)");
}

// Whether f stores one frame per chunk (chunk {1, dims[1], ...}): its frames can move as stored
// bytes.
bool chunk_per_frame(const Frames& f) {
  h5::Id dcpl(H5Dget_create_plist(f.ds));
  if (H5Pget_layout(dcpl) != H5D_CHUNKED) return false;
  const int rank = static_cast<int>(f.dims.size());
  std::vector<hsize_t> chunk(f.dims.size());
  if (H5Pget_chunk(dcpl, rank, chunk.data()) != rank || chunk[0] != 1) return false;
  for (std::size_t i = 1; i < chunk.size(); ++i)
    if (chunk[i] != f.dims[i]) return false;
  return true;
}

// Whether a and b apply the same filters with the same parameters, in the same order.
bool same_filters(const Frames& a, const Frames& b) {
  h5::Id pa(H5Dget_create_plist(a.ds)), pb(H5Dget_create_plist(b.ds));
  const int n = H5Pget_nfilters(pa);
  if (n < 0 || n != H5Pget_nfilters(pb)) return false;
  for (int k = 0; k < n; ++k) {
    unsigned fa = 0, fb = 0, ca[8] = {}, cb[8] = {};
    std::size_t na = 8, nb = 8;
    const H5Z_filter_t ia =
        H5Pget_filter2(pa, static_cast<unsigned>(k), &fa, &na, ca, 0, nullptr, nullptr);
    const H5Z_filter_t ib =
        H5Pget_filter2(pb, static_cast<unsigned>(k), &fb, &nb, cb, 0, nullptr, nullptr);
    if (ia < 0 || ia != ib || fa != fb || na != nb || na > 8) return false;
    for (std::size_t j = 0; j < na; ++j)
      if (ca[j] != cb[j]) return false;
  }
  return true;
}

// Frame `from` of src to frame `to` of dst as stored (compressed, checksummed: H5Dread_chunk and
// H5Dwrite_chunk, nothing decoded or encoded again); false when src holds no chunk there.
bool copy_frame_chunk(const Frames& src, hsize_t from, const Frames& dst, hsize_t to,
                      std::vector<char>& buf) {
  std::vector<hsize_t> a(src.dims.size(), 0), b(dst.dims.size(), 0);
  a[0] = from, b[0] = to;
  hsize_t bytes = 0;
  if (H5Dget_chunk_storage_size(src.ds, a.data(), &bytes) < 0 || bytes == 0) return false;
  buf.resize(static_cast<std::size_t>(bytes));
  std::uint32_t mask = 0;
  h5::check(H5Dread_chunk(src.ds, H5P_DEFAULT, a.data(), &mask, buf.data()),
            "read frame (corrupt?)");
  h5::check(H5Dwrite_chunk(dst.ds, H5P_DEFAULT, mask, b.data(), static_cast<std::size_t>(bytes),
                           buf.data()),
            "write frame");
  return true;
}

template <class T>
std::vector<T> slice(const std::vector<T>& v, std::size_t from, std::size_t to) {
  return std::vector<T>(v.begin() + static_cast<std::ptrdiff_t>(from),
                        v.begin() + static_cast<std::ptrdiff_t>(to));
}

}  // namespace

void take_snapshot(ContactSnapshots& out, const State& s, const ContactReport& pairs,
                   long long frame, double epsilon, double sigma) {
  if (!pairs.recorded())
    throw std::logic_error("contact snapshot: the last force evaluation was not recorded");
  std::vector<GrainPairRecord> rec;
  pairs.grain_pairs(s, rec);
  const ParticleArrays& p = s.particles;
  out.step.push_back(s.step);
  out.time.push_back(s.time);
  out.frame.push_back(frame);
  out.epsilon.push_back(epsilon);
  out.sigma.push_back(sigma);
  for (const GrainPairRecord& c : rec) {
    // The contact law's geometry: d = x_i - x_j, n_law = d / |d| (from j to i).
    const Vec3 d = p.position[c.i] - p.position[c.j];
    const double r = std::sqrt(norm2(d));
    const Vec3 n_law = d * (1.0 / r);
    out.pair.push_back(c.i);
    out.pair.push_back(c.j);
    // On j from i the force is -f_i, and the unit vector i -> j is -n_law.
    out.normal_force.push_back(dot(c.force_on_i, n_law));
    out.tangential_force.push_back(c.tangential);
    const double limit = c.friction * c.normal_cap;
    out.coulomb_ratio.push_back(limit > 0.0 ? c.tangential / limit
                                            : std::numeric_limits<double>::quiet_NaN());
    out.normal.push_back(-n_law.x);
    out.normal.push_back(-n_law.y);
    out.normal.push_back(-n_law.z);
    out.overlap.push_back(p.radius[c.i] + p.radius[c.j] - r);
  }
  out.offset.push_back(static_cast<long long>(out.normal_force.size()));
}

void append_snapshots(ContactSnapshots& a, const ContactSnapshots& b) {
  auto cat = [](auto& x, const auto& y) { x.insert(x.end(), y.begin(), y.end()); };
  cat(a.step, b.step);
  cat(a.time, b.time);
  cat(a.frame, b.frame);
  cat(a.epsilon, b.epsilon);
  cat(a.sigma, b.sigma);
  const long long base = a.offset.back();
  for (std::size_t k = 1; k < b.offset.size(); ++k) a.offset.push_back(base + b.offset[k]);
  cat(a.pair, b.pair);
  cat(a.normal_force, b.normal_force);
  cat(a.tangential_force, b.tangential_force);
  cat(a.coulomb_ratio, b.coulomb_ratio);
  cat(a.normal, b.normal);
  cat(a.overlap, b.overlap);
}

void write_snapshots(hid_t file, const ContactSnapshots& c, double mu) {
  h5::Id contacts = H5Lexists(file, schema::name::kContacts, H5P_DEFAULT) > 0
                        ? h5::Id(H5Gopen2(file, schema::name::kContacts, H5P_DEFAULT))
                        : h5::create_group(file, schema::name::kContacts);
  h5::Id g = h5::create_group(contacts, schema::name::kGrains);
  h5::write_double_attribute(g, "mu", mu);
  const hsize_t s = c.size(), m = c.normal_force.size();
  h5::write_i64s_checked(g, "step", {s}, c.step.data());
  h5::write_doubles_checked(g, "time", {s}, c.time.data(), "s");
  h5::write_i64s_checked(g, "frame", {s}, c.frame.data());
  h5::write_doubles_checked(g, "epsilon", {s}, c.epsilon.data(), "1");
  h5::write_doubles_checked(g, "sigma", {s}, c.sigma.data(), "Pa");
  h5::write_i64s_checked(g, "offset", {s + 1}, c.offset.data());
  h5::write_i64s_checked(g, "pair", {m, 2}, c.pair.data());
  h5::write_doubles_checked(g, "normal_force", {m}, c.normal_force.data(), "N");
  h5::write_doubles_checked(g, "tangential_force", {m}, c.tangential_force.data(), "N");
  h5::write_doubles_checked(g, "coulomb_ratio", {m}, c.coulomb_ratio.data(), "1");
  h5::write_doubles_checked(g, "normal", {m, 3}, c.normal.data(), "1");
  h5::write_doubles_checked(g, "overlap", {m}, c.overlap.data(), "m");
}

namespace {

std::string file_name(hid_t file) {
  const ssize_t len = H5Fget_name(file, nullptr, 0);
  if (len <= 0) return "the file resumed from";
  std::string name(static_cast<std::size_t>(len) + 1, '\0');
  H5Fget_name(file, name.data(), name.size());
  name.resize(static_cast<std::size_t>(len));
  return name;
}

}  // namespace

ContactSnapshots read_snapshots(hid_t file, long long frames) {
  ContactSnapshots c;
  if (!h5::exists(file, kGroup)) return c;
  const std::string g = kGroup;
  // The snapshots continue into the resumed output: a damaged table is bad input named by file
  // and dataset, and the offsets must index the contact rows that are there (slices below).
  try {
    const auto step = h5::read_i64s(file, g + "/step", {0});
    const auto n = step.size();
    const auto frame = h5::read_i64s(file, g + "/frame", {n});
    std::size_t keep = 0;
    while (keep < n && frame[keep] < frames) ++keep;
    const auto offset = h5::read_i64s(file, g + "/offset", {n + 1});
    const hsize_t m = h5::dataset_shape(file, g + "/normal_force").at(0);
    if (offset.front() != 0 || offset.back() != static_cast<long long>(m))
      throw InputError(
          fmt::format("{}: {}/offset must run from 0 to the {} contact rows of {}/"
                      "normal_force (it runs from {} to {})",
                      file_name(file), g, m, g, offset.front(), offset.back()));
    for (std::size_t k = 0; k < n; ++k)
      if (offset[k + 1] < offset[k])
        throw InputError(
            fmt::format("{}: {}/offset decreases at snapshot {}", file_name(file), g, k));
    const auto rows = static_cast<std::size_t>(offset[keep]);
    c.step = slice(step, 0, keep);
    c.frame = slice(frame, 0, keep);
    c.time = slice(h5::read_doubles(file, g + "/time", {n}), 0, keep);
    c.epsilon = slice(h5::read_doubles(file, g + "/epsilon", {n}), 0, keep);
    c.sigma = slice(h5::read_doubles(file, g + "/sigma", {n}), 0, keep);
    c.offset = slice(offset, 0, keep + 1);
    c.pair = slice(h5::read_i64s(file, g + "/pair", {m, 2}), 0, 2 * rows);
    c.normal_force = slice(h5::read_doubles(file, g + "/normal_force", {m}), 0, rows);
    c.tangential_force = slice(h5::read_doubles(file, g + "/tangential_force", {m}), 0, rows);
    c.coulomb_ratio = slice(h5::read_doubles(file, g + "/coulomb_ratio", {m}), 0, rows);
    c.normal = slice(h5::read_doubles(file, g + "/normal", {m, 3}), 0, 3 * rows);
    c.overlap = slice(h5::read_doubles(file, g + "/overlap", {m}), 0, rows);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: {}", file_name(file), e.what()));
  }
  return c;
}

long long frames_to_keep(hid_t previous, long long resume_step, long long origin, long long every) {
  const auto steps = h5::read_i64s(
      previous, schema::grain_series(schema::name::kPosition, schema::name::kStep), {0});
  long long keep = 0;
  for (long long s : steps)
    if (s < resume_step || (s == resume_step && (s - origin) % every == 0)) ++keep;
  if (keep == 0) throw std::runtime_error("the file resumed from has no frame before its state");
  return keep;
}

void prepend_frames(hid_t file, hid_t previous, long long keep) {
  std::vector<std::string> series;
  for (const char* root : {schema::kParticles, schema::kObservables})
    find_series(file, root, series);
  std::vector<char> buf, chunk;
  for (const std::string& path : series)
    for (const char* name : kSeries) {
      const std::string p = path + "/" + name;
      Frames now = open_frames(file, p);
      if (!h5::exists(previous, p))
        throw std::runtime_error(fmt::format("the file resumed from has no {}", p));
      Frames old = open_frames(previous, p);
      bool same = old.dims.size() == now.dims.size() && old.dims[0] >= static_cast<hsize_t>(keep);
      for (std::size_t i = 1; same && i < now.dims.size(); ++i) same = old.dims[i] == now.dims[i];
      if (!same || H5Tequal(old.type, now.type) <= 0)
        throw std::runtime_error(fmt::format("{} differs in shape from the file resumed from", p));
      // now[1..F) -> [keep..keep+F-1), last first (keep >= 1: the targets lie at or after).
      const hsize_t frames = now.dims[0], total = static_cast<hsize_t>(keep) + frames - 1;
      std::vector<hsize_t> dims = now.dims;
      dims[0] = total;
      h5::check(H5Dset_extent(now.ds, dims.data()), "extend " + p);
      now.dims = dims;
      buf.resize(now.frame_bytes);
      // Frames of a chunk each (grains, membrane) move as stored bytes, the chunks the output's
      // cache still holds written out first; scalar series (256 frames a chunk) are decoded.
      // Each frame is read once and written once, to a frame not read after it.
      const bool stored = chunk_per_frame(now) && chunk_per_frame(old) && same_filters(now, old);
      if (stored) h5::check(H5Dflush(now.ds), "flush " + p);
      auto move = [&](const Frames& src, hsize_t from, hsize_t to) {
        if (stored && copy_frame_chunk(src, from, now, to, chunk)) return;
        frame_io(src, from, buf.data(), false);
        frame_io(now, to, buf.data(), true);
      };
      if (keep > 1)
        for (hsize_t f = frames - 1; f >= 1; --f) move(now, f, f + static_cast<hsize_t>(keep) - 1);
      for (hsize_t f = 0; f < static_cast<hsize_t>(keep); ++f) move(old, f, f);
    }
}

void rewrite_sidecar(const std::string& path) {
  h5::Id f(open_granbeam_file(path));
  XdmfLayout l;
  l.h5_file = std::filesystem::path(path).filename().string();
  l.times =
      h5::read_doubles(f, schema::grain_series(schema::name::kPosition, schema::name::kTime), {0});
  l.particle_count = h5::dataset_shape(f, schema::join(schema::kGrains, schema::name::kId))[0];
  l.radius_changes = h5::exists(f, schema::grain_series(schema::name::kRadius));
  l.forces = h5::exists(f, schema::grain_series(schema::name::kForce));
  if (h5::exists(f, schema::join(schema::kMembrane, schema::name::kTriangles))) {
    l.membrane_vertex_count =
        h5::dataset_shape(f, schema::join(schema::kMembrane, schema::name::kMass))[0];
    l.membrane_triangle_count =
        h5::dataset_shape(f, schema::join(schema::kMembrane, schema::name::kTriangles))[0];
  }
  write_xdmf_sidecar(path + ".xdmf", l);
}

}  // namespace granbeam
