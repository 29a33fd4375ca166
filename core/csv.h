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
#include <functional>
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

class CsvWriter;

// One row appended in place to its writer's buffer (no string per cell): numbers as
// AppendDouble, integers in decimal, text quoted as AppendCsvCell, a ',' between cells. The same
// bytes as TextRow of the same cells. A row of a stream (CsvWriter::NewRow(stream)) remembers
// each column's previous number: a value with the same bits reuses that row's text instead of
// formatting it again (covariances and statuses repeat for many epochs).
class CsvRow {
 public:
  void Number(double x);
  void Integer(long long n);
  void Text(std::string_view cell);
  std::size_t cells() const { return cells_; }
  // Room a number's text is formatted into (the text itself is at most 24 characters).
  static constexpr std::size_t kNumberChars = 48;

 private:
  friend class CsvWriter;
  struct Remembered {
    unsigned long long bits = 0;
    unsigned char size = 0;  // 0 = nothing remembered yet
    char text[kNumberChars];
  };
  CsvRow(std::string* line, std::vector<Remembered>* memory) : line_(line), memory_(memory) {}
  void Separate() {
    if (cells_++ != 0) line_->push_back(',');
  }
  std::string* line_;
  std::vector<Remembered>* memory_;
  std::size_t cells_ = 0;
};

class CsvWriter {
 public:
  CsvWriter(std::string path, const std::vector<std::string>& columns);
  // Appends one row; the number of values must match the header.
  void Row(const std::vector<double>& values);
  // A row with text cells (status names); numbers should be formatted with FormatDouble.
  void TextRow(const std::vector<std::string>& cells);
  // A row built in place: fill the CsvRow, then EndRow(row) (which checks the cell count). Rows
  // of one `stream` (e.g. one method of an interleaved file) share the column memory; NewRow()
  // without a stream remembers nothing (for values that never repeat). One row at a time.
  CsvRow NewRow();
  CsvRow NewRow(std::size_t stream);
  void EndRow(const CsvRow& row);
  // The older in-place interface: append cells to BeginRow()'s buffer with AppendCsvCell /
  // AppendDouble, a ',' between them, then EndRow(number of cells).
  std::string& BeginRow() {
    line_.clear();
    return line_;
  }
  void EndRow(std::size_t cells);
  // Writes what is buffered, flushes, closes and renames into place (RunError on any failure).
  void Commit();
  std::size_t columns() const { return columns_; }

 private:
  void WriteIfFull();
  AtomicFile file_;
  std::size_t columns_;
  std::string line_;
  // Finished rows not yet handed to the file: one write per ~64 KiB instead of one per row.
  std::string buffer_;
  std::vector<std::vector<CsvRow::Remembered>> memory_;  // [stream][column]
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
  // 1-based line number of data row `row` in the file, and of the header.
  std::size_t LineOf(std::size_t row) const { return lines_[row]; }
  std::size_t HeaderLine() const { return header_line_; }
  // Every header column must be in `known`: an unknown one (a misspelt optional column, another
  // version's file) would otherwise be ignored without a word. Throws InputError
  // "<file>:<line>: unknown column 'x' (column N of the header): <hint(x)>", the hint saying
  // what was probably meant (default: not a column adtbench writes).
  void RejectUnknownColumns(const std::vector<std::string>& known,
                            const std::function<std::string(const std::string&)>& hint = nullptr) const;

 private:
  std::string source_;
  std::size_t header_line_ = 0;
  std::vector<std::string> header_;
  std::unordered_map<std::string, std::size_t> index_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<std::size_t> lines_;
};

}  // namespace adt
