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
  std::string status;  // the input's checkpoint status; written when it is not "complete"
};

struct Table {
  std::string analysis;            // e.g. "stress-strain"
  std::vector<std::string> notes;  // "key = value" lines for the header
  std::vector<InputProvenance> inputs;
  std::vector<Column> columns;
  std::vector<std::vector<double>> rows;
  // Rows before which two blank lines are written (gnuplot data blocks, `index N`).
  std::vector<std::size_t> block_starts = {};

  void note(const std::string& key, double value, const std::string& unit);
  void note(const std::string& key, const std::string& value);
  void add_row(std::vector<double> row);  // throws std::logic_error on a column-count mismatch
  void new_block() { block_starts.push_back(rows.size()); }  // the next row starts a block
  // Creates missing parent folders; throws std::runtime_error naming the path on failure.
  void write(const std::string& path) const;
};

// Writes `text` to `<path>.tmp.<pid>`, fsyncs and renames it to path (parent folders created);
// throws std::runtime_error naming the path on failure.
void write_text_file(const std::string& path, const std::string& text);

// A table read back from a .dat written by Table::write.
struct DatTable {
  std::string path;
  std::vector<std::string> header;  // the comment lines without "# "
  std::vector<std::vector<double>> rows;
  // `key = value [unit]` header lines: the value text ("" when absent) and its number (NaN).
  std::string note_text(const std::string& key) const;
  double note(const std::string& key) const;
  std::vector<std::string> inputs() const;  // the `input = ...` lines' text after "input = "
};
// Throws std::runtime_error naming the path when it cannot be read.
DatTable read_dat_table(const std::string& path);

// A number for a text table: `spec` (a fmt format) applied, "n/a" where not finite.
std::string format_or_na(double v, const char* spec);

// A text table written as Markdown and as LaTeX (booktabs), with the provenance lines as an HTML
// comment and a footnote (Markdown) or as % comments and a footnote (LaTeX).
struct TextTable {
  std::string caption;
  std::vector<std::string> columns_markdown, columns_latex;
  std::vector<std::vector<std::string>> rows;  // cells in Markdown; latex_cell() converts
  std::vector<std::size_t> group_starts;       // rows before which LaTeX draws \hline
  std::vector<std::string> footnotes;          // printed below the table
  std::vector<std::string> provenance;         // one line per input
  void write_markdown(const std::string& path) const;
  void write_latex(const std::string& path) const;
};

}  // namespace granbeam::analysis
