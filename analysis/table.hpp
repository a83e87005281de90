#pragma once
// Gnuplot-readable tables: a commented header (what, parameters, provenance of every input,
// column names with units) and whitespace-separated rows, written to a temporary file and renamed.
#include <string>
#include <vector>

namespace granbeam::analysis {

struct Column {
  std::string name;
  std::string unit;  // "1" for dimensionless
};

struct InputProvenance {
  std::string path, config_sha256, git_describe;
};

struct Table {
  std::string analysis;            // e.g. "stress-strain"
  std::vector<std::string> notes;  // "key = value" lines for the header
  std::vector<InputProvenance> inputs;
  std::vector<Column> columns;
  std::vector<std::vector<double>> rows;

  void note(const std::string& key, double value, const std::string& unit);
  void note(const std::string& key, const std::string& value);
  void add_row(std::vector<double> row);  // throws std::logic_error on a column-count mismatch
  // Creates missing parent folders; throws std::runtime_error naming the path on failure.
  void write(const std::string& path) const;
};

}  // namespace granbeam::analysis
