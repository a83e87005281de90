#include "analysis/table.hpp"
#include "granbeam_git_version.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace granbeam::analysis {

void Table::note(const std::string& key, double value, const std::string& unit) {
  // Undefined values read NaN as in the rows (fmt would write "nan").
  notes.push_back(std::isfinite(value) ? fmt::format("{} = {:.10g} {}", key, value, unit)
                                       : fmt::format("{} = NaN {}", key, unit));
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

void write_text_file(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw std::runtime_error(fmt::format("{}: cannot write", path));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                  std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  if (std::fclose(f) != 0 || !ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("{}: cannot write", path));
  }
}

void Table::write(const std::string& path) const {
  std::string out = fmt::format("# granbeam-analyze {} ({})\n", analysis, GRANBEAM_GIT_DESCRIBE);
  for (const InputProvenance& in : inputs)
    out += fmt::format("# input = {} config_sha256={} git_describe={}{}\n", in.path,
                       in.config_sha256, in.git_describe,
                       in.status.empty() || in.status == "complete"
                           ? std::string()
                           : fmt::format(" status={} (partial: the frames so far)", in.status));
  for (const std::string& n : notes) out += "# " + n + "\n";
  out += "# columns:";
  for (std::size_t c = 0; c < columns.size(); ++c)
    out += fmt::format(" {}:{}[{}]", c + 1, columns[c].name, columns[c].unit);
  out += "\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& row = rows[k];
    if (k > 0 && std::find(block_starts.begin(), block_starts.end(), k) != block_starts.end())
      out += "\n\n";
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out += ' ';
      out += std::isfinite(row[c]) ? fmt::format("{:.10g}", row[c]) : std::string("NaN");
    }
    out += "\n";
  }
  write_text_file(path, out);
}

std::string DatTable::note_text(const std::string& key) const {
  const std::string prefix = key + " = ";
  for (const std::string& h : header)
    if (h.rfind(prefix, 0) == 0) return h.substr(prefix.size());
  return "";
}

namespace {

// A whole token as a number ("NaN" as the tables write it), or nullopt: no prefix is taken
// ("1.5x" is not 1.5), and a value out of double range is not a number either.
std::optional<double> parse_number(const std::string& tok) {
  if (tok == "NaN") return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const char* end = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), end, v);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

}  // namespace

double DatTable::note(const std::string& key) const {
  const std::string v = note_text(key);
  if (v.empty() || v.rfind("NaN", 0) == 0) return std::numeric_limits<double>::quiet_NaN();
  // "key = value unit": the value is the first word.
  const std::string tok = v.substr(0, v.find(' '));
  const std::optional<double> x = parse_number(tok);
  if (!x)
    throw std::runtime_error(
        fmt::format("{}: note '{} = {}': '{}' is not a number", path, key, v, tok));
  return *x;
}

std::vector<std::string> DatTable::inputs() const {
  std::vector<std::string> out;
  for (const std::string& h : header)
    if (h.rfind("input = ", 0) == 0) out.push_back(h.substr(8));
  return out;
}

DatTable read_dat_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", path));
  DatTable d;
  d.path = path;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    if (line[0] == '#') {
      d.header.push_back(line.size() > 2 ? line.substr(2) : "");
      continue;
    }
    std::istringstream s(line);
    std::vector<double> row;
    std::string tok;
    while (s >> tok) {
      const std::optional<double> x = parse_number(tok);
      if (!x)
        throw std::runtime_error(
            fmt::format("{}: line {}: '{}' is not a number", path, line_number, tok.substr(0, 40)));
      row.push_back(*x);
    }
    d.rows.push_back(std::move(row));
  }
  return d;
}

namespace {
std::string latex_cell(std::string s) {
  std::string out;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.compare(k, 2, "\u00b1") == 0) {
      out += "$\\pm$", ++k;
    } else if (s[k] == '_' || s[k] == '%' || s[k] == '&' || s[k] == '#') {
      out += '\\', out += s[k];
    } else {
      out += s[k];
    }
  }
  return out;
}
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t k = s.find(from); k != std::string::npos; k = s.find(from, k + to.size()))
    s.replace(k, from.size(), to);
  return s;
}
}  // namespace

void TextTable::write_markdown(const std::string& path) const {
  std::string out = "<!-- granbeam-analyze (" GRANBEAM_GIT_DESCRIBE ")\n";
  for (const std::string& p : provenance) out += "     input " + replace_all(p, "--", "- -") + "\n";
  out += "-->\n";
  out += caption + "\n\n|";
  for (const std::string& c : columns_markdown) out += " " + c + " |";
  out += "\n|";
  for (std::size_t c = 0; c < columns_markdown.size(); ++c) out += "---|";
  out += "\n";
  for (const auto& row : rows) {
    out += "|";
    for (const std::string& c : row) out += " " + c + " |";
    out += "\n";
  }
  out += "\n";
  for (const std::string& f : footnotes) out += f + "\n\n";
  out += fmt::format("Provenance: {} input files (listed in the comment at the top).\n",
                     provenance.size());
  write_text_file(path, out);
}

void TextTable::write_latex(const std::string& path) const {
  std::string out = "% granbeam-analyze (" GRANBEAM_GIT_DESCRIBE ")\n";
  for (const std::string& p : provenance) out += "% input " + p + "\n";
  out += "\\begin{table}[ht]\n  \\centering\n  \\caption{" + latex_cell(caption) + "}\n";
  out += "  \\begin{tabular}{" + std::string(columns_latex.size(), 'l') + "}\n  \\toprule\n  ";
  for (std::size_t c = 0; c < columns_latex.size(); ++c) out += (c ? " & " : "") + columns_latex[c];
  out += " \\\\\n  \\midrule\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k > 0 && std::find(group_starts.begin(), group_starts.end(), k) != group_starts.end())
      out += "  \\hline\n";
    out += "  ";
    for (std::size_t c = 0; c < rows[k].size(); ++c)
      out += (c ? " & " : "") + latex_cell(rows[k][c]);
    out += " \\\\\n";
  }
  out += "  \\bottomrule\n  \\end{tabular}\n";
  for (const std::string& f : footnotes) out += "  \\par\\footnotesize " + latex_cell(f) + "\n";
  out += fmt::format(
      "  \\par\\footnotesize Provenance: {} input files (config hashes in the "
      "comments above).\n",
      provenance.size());
  out += "\\end{table}\n";
  write_text_file(path, out);
}

std::string format_or_na(double v, const char* spec) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string("n/a");
}

}  // namespace granbeam::analysis
