// Plain CSV in and out (RFC 4180 quoting). Headers are named columns with units in the name
// (`t_sec`, `clas1_e_m`); numbers are written in shortest round-trip form so re-reading a file
// reproduces the run. A text cell holding a comma, a quote, a line break, leading/trailing blanks
// or a leading '#' is written in double quotes (inner quotes doubled) and read back unchanged;
// every other cell is written as is, so files of numbers and plain names are unchanged.
// Files are written atomically: to a temporary name unique to the process and writer
// (`path.<pid>-<n>.tmp`), renamed on Commit(), and removed if the writer is destroyed without
// committing, so an interrupted run never leaves a file that looks complete and two writers never
// share a temporary file.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace adt {

// A file written under a temporary name and renamed into place on Commit().
class AtomicFile {
 public:
  // Throws RunError naming the path if the temporary file cannot be created.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* get() { return file_; }
  void Write(std::string_view text);
  // Flushes, closes and renames into place. Throws RunError on any I/O failure (disk full).
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
};

// "path.<pid>-<n>.tmp": a temporary name no other process or writer uses.
std::string UniqueTempPath(const std::string& path);

// Appends one CSV cell to `line`, quoted per RFC 4180 when it needs it.
void AppendCsvCell(std::string* line, std::string_view cell);

// The whole file as bytes; throws InputError "cannot read '<path>': <reason>" (a directory too).
std::string ReadTextFile(const std::string& path);

// Writes `text` to `path` atomically.
void WriteFileAtomic(const std::string& path, std::string_view text);

class CsvWriter {
 public:
  CsvWriter(std::string path, const std::vector<std::string>& columns);
  // Appends one row; the number of values must match the header.
  void Row(const std::vector<double>& values);
  // A row with text cells (status names); numbers should be formatted with FormatDouble.
  void TextRow(const std::vector<std::string>& cells);
  // A row built in place (no string per cell): append cells to BeginRow()'s buffer with
  // AppendCsvCell / AppendDouble, a ',' between them, then EndRow(number of cells). Same bytes as
  // TextRow of the same cells.
  std::string& BeginRow() {
    line_.clear();
    return line_;
  }
  void EndRow(std::size_t cells);
  void Commit() { file_.Commit(); }
  std::size_t columns() const { return columns_; }

 private:
  AtomicFile file_;
  std::size_t columns_;
  std::string line_;
};

// Shortest text that reads back to the same double ("nan" for NaN).
std::string FormatDouble(double x);
// FormatDouble(x) appended to *line (no temporary string).
void AppendDouble(std::string* line, double x);

// A CSV file read whole, with named-column access and errors that name file, line and column.
class CsvTable {
 public:
  // Throws InputError if the file cannot be read, is empty, or a row has the wrong cell count.
  static CsvTable Read(const std::string& path);
  static CsvTable Parse(std::string_view text, std::string source_name);

  const std::string& source() const { return source_; }
  std::size_t rows() const { return cells_.size(); }
  const std::vector<std::string>& header() const { return header_; }
  bool HasColumn(std::string_view name) const { return index_.count(std::string(name)) != 0; }
  // Column index; throws InputError "<file>: missing column 'name'".
  std::size_t Column(std::string_view name) const;
  const std::string& Text(std::size_t row, std::size_t column) const { return cells_[row][column]; }
  // Parses a number; throws InputError "<file>:<line>: column 'x': 'abc' is not a number".
  double Number(std::size_t row, std::size_t column) const;
  // 1-based line number of data row `row` in the file.
  std::size_t LineOf(std::size_t row) const { return lines_[row]; }

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::unordered_map<std::string, std::size_t> index_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<std::size_t> lines_;
};

}  // namespace adt
