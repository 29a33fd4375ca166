#include "core/csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace adt {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_path_(path_ + ".tmp") {
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw RunError("cannot write '" + path_ + "': " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(tmp_path_.c_str());
  }
}

void AtomicFile::Write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw RunError("cannot write '" + path_ + "': " + std::strerror(errno));
  }
}

void AtomicFile::Commit() {
  ADT_CHECK(file_ != nullptr);
  const bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const int saved_errno = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) {
    std::remove(tmp_path_.c_str());
    throw RunError("cannot write '" + path_ + "': " + std::strerror(ok ? errno : saved_errno));
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_path_.c_str());
    throw RunError("cannot rename into '" + path_ + "': " + std::strerror(errno));
  }
}

void WriteFileAtomic(const std::string& path, std::string_view text) {
  AtomicFile f(path);
  f.Write(text);
  f.Commit();
}

std::string FormatDouble(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto result = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, result.ptr);
}

CsvWriter::CsvWriter(std::string path, const std::vector<std::string>& columns)
    : file_(std::move(path)), columns_(columns.size()) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) header += ',';
    header += columns[i];
  }
  header += '\n';
  file_.Write(header);
}

void CsvWriter::Row(const std::vector<double>& values) {
  ADT_CHECK(values.size() == columns_);
  line_.clear();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) line_ += ',';
    line_ += FormatDouble(values[i]);
  }
  line_ += '\n';
  file_.Write(line_);
}

void CsvWriter::TextRow(const std::vector<std::string>& cells) {
  ADT_CHECK(cells.size() == columns_);
  line_.clear();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) line_ += ',';
    line_ += cells[i];
  }
  line_ += '\n';
  file_.Write(line_);
}

namespace {
std::vector<std::string> SplitCells(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view cell = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t' || cell.back() == '\r')) cell.remove_suffix(1);
    cells.emplace_back(cell);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}
}  // namespace

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CsvTable CsvTable::Read(const std::string& path) { return Parse(ReadTextFile(path), path); }

CsvTable CsvTable::Parse(std::string_view text, std::string source_name) {
  CsvTable t;
  t.source_ = std::move(source_name);
  std::size_t line_number = 0;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    ++line_number;
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') {
      if (end == text.size()) break;
      continue;
    }
    auto cells = SplitCells(line);
    if (!have_header) {
      t.header_ = cells;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) {
          throw InputError(t.source_ + ":" + std::to_string(line_number) + ": empty column name in the header");
        }
        if (!t.index_.emplace(cells[i], i).second) {
          throw InputError(t.source_ + ":" + std::to_string(line_number) + ": duplicate column '" + cells[i] + "'");
        }
      }
      have_header = true;
    } else {
      if (cells.size() != t.header_.size()) {
        throw InputError(t.source_ + ":" + std::to_string(line_number) + ": expected " +
                         std::to_string(t.header_.size()) + " cells, got " + std::to_string(cells.size()));
      }
      t.cells_.push_back(std::move(cells));
      t.lines_.push_back(line_number);
    }
    if (end == text.size()) break;
  }
  if (!have_header) throw InputError(t.source_ + ": empty file, expected a header line");
  return t;
}

std::size_t CsvTable::Column(std::string_view name) const {
  auto it = index_.find(std::string(name));
  if (it == index_.end()) throw InputError(source_ + ": missing column '" + std::string(name) + "'");
  return it->second;
}

double CsvTable::Number(std::size_t row, std::size_t column) const {
  const std::string& cell = cells_[row][column];
  if (cell == "nan") return std::nan("");
  if (cell == "inf") return HUGE_VAL;
  if (cell == "-inf") return -HUGE_VAL;
  double value = 0.0;
  const char* first = cell.data();
  const char* last = cell.data() + cell.size();
  if (!cell.empty() && *first == '+') ++first;
  auto result = std::from_chars(first, last, value);
  if (cell.empty() || result.ec != std::errc() || result.ptr != last) {
    throw InputError(source_ + ":" + std::to_string(lines_[row]) + ": column '" + header_[column] + "': '" + cell +
                     "' is not a number");
  }
  return value;
}

}  // namespace adt
