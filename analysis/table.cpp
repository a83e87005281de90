#include "analysis/table.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace granbeam::analysis {

void Table::note(const std::string& key, double value, const std::string& unit) {
  notes.push_back(fmt::format("{} = {:.10g} {}", key, value, unit));
}

void Table::note(const std::string& key, const std::string& value) {
  notes.push_back(fmt::format("{} = {}", key, value));
}

void Table::add_row(std::vector<double> row) {
  if (row.size() != columns.size())
    throw std::logic_error(
        fmt::format("table row of {} values for {} columns", row.size(), columns.size()));
  rows.push_back(std::move(row));
}

void Table::write(const std::string& path) const {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot write", path));
  std::string out = fmt::format("# granbeam-analyze {} ({})\n", analysis, GRANBEAM_GIT_DESCRIBE);
  for (const InputProvenance& in : inputs)
    out += fmt::format("# input = {} config_sha256={} git_describe={}\n", in.path, in.config_sha256,
                       in.git_describe);
  for (const std::string& n : notes) out += "# " + n + "\n";
  out += "# columns:";
  for (std::size_t c = 0; c < columns.size(); ++c)
    out += fmt::format(" {}:{}[{}]", c + 1, columns[c].name, columns[c].unit);
  out += "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out += ' ';
      out += std::isfinite(row[c]) ? fmt::format("{:.10g}", row[c]) : std::string("NaN");
    }
    out += "\n";
  }
  const bool ok = std::fwrite(out.data(), 1, out.size(), f) == out.size() && std::fflush(f) == 0 &&
                  ::fsync(fileno(f)) == 0;
  if (std::fclose(f) != 0 || !ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("{}: cannot write", path));
  }
}

}  // namespace granbeam::analysis
