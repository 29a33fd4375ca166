#include "core/csv.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.h"

namespace adt {

std::string UniqueTempPath(const std::string& path) {
  // pid + per-process counter: two processes (or two writers in one) never share a temporary file.
  static std::atomic<unsigned long> counter{0};
  return path + "." + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + ".tmp";
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_path_(UniqueTempPath(path_)) {
  // "x": never open an existing file (a leftover of another writer) through the temporary name.
  file_ = std::fopen(tmp_path_.c_str(), "wbx");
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
  ADT_CHECK(file_ != nullptr);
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

namespace {

// The shortest round-trip text of x into buf (at least kNumberChars bytes); returns its end.
// Byte for byte what std::to_chars(first, last, x) writes (tested on random bit patterns), at
// about half its cost: writing numbers was most of a run's write stage. The digits are
// Dragonbox's (fmt), which like libstdc++'s Ryu gives the shortest digits that read back to x
// and, among those, the nearest to x, ties to even. The layout is to_chars': fixed or scientific,
// whichever is shorter, fixed on a tie; the exponent with a sign and at least two digits.
// The longest text is 24 characters; the rest of the room lets every copy below be of a fixed
// size (a call to memcpy/memset per cell with a variable size cost as much as the digits).
constexpr std::size_t kNumberChars = CsvRow::kNumberChars;
constexpr char kZeros[8] = {'0', '0', '0', '0', '0', '0', '0', '0'};

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// v < 10^8 as exactly eight digits at p.
void WriteEightDigits(char* p, std::uint32_t v) {
  const std::uint32_t hi = v / 10000, lo = v % 10000;
  std::memcpy(p, kDigitPairs + 2 * (hi / 100), 2);
  std::memcpy(p + 2, kDigitPairs + 2 * (hi % 100), 2);
  std::memcpy(p + 4, kDigitPairs + 2 * (lo / 100), 2);
  std::memcpy(p + 6, kDigitPairs + 2 * (lo % 100), 2);
}

char* FormatNumber(char* buf, double x) {
  if (x == 0.0) {  // a third of the cells of a run's files
    if (std::signbit(x)) *buf++ = '-';
    *buf++ = '0';
    return buf;
  }
  if (std::isnan(x)) return std::copy_n("nan", 3, buf);
  if (std::isinf(x)) return x > 0 ? std::copy_n("inf", 3, buf) : std::copy_n("-inf", 4, buf);
  const auto decimal = fmt::detail::dragonbox::to_decimal(x);
  std::uint64_t significand = decimal.significand;
  int exponent = decimal.exponent;  // x = +-significand * 10^exponent
  while (significand % 10 == 0) {
    significand /= 10;
    ++exponent;
  }
  // At most 17 digits: written as 17 with leading zeros, two at a time from two independent
  // halves (one digit per division by 10 was a long serial chain, costlier than Dragonbox itself).
  ADT_CHECK(significand < 100000000000000000ULL);
  char digits[40] = {};  // 17 digits, then room to copy 17 bytes from any of them
  const auto high = static_cast<std::uint32_t>(significand / 100000000);  // < 10^9
  const auto low = static_cast<std::uint32_t>(significand % 100000000);
  digits[0] = static_cast<char>('0' + high / 100000000);
  WriteEightDigits(digits + 1, high % 100000000);
  WriteEightDigits(digits + 9, low);
  int n = 17;
  while (n > 1 && digits[17 - n] == '0') --n;
  const char* d = digits + 17 - n;
  const int sci_exponent = exponent + n - 1;
  const int abs_sci_exponent = sci_exponent < 0 ? -sci_exponent : sci_exponent;
  const int sci_length = n + (n > 1 ? 1 : 0) + 2 + (abs_sci_exponent >= 100 ? 3 : 2);
  const int fixed_length = exponent >= 0 ? n + exponent : (sci_exponent >= 0 ? n + 1 : n + 1 - sci_exponent);
  if (std::signbit(x)) *buf++ = '-';
  if (fixed_length <= sci_length) {
    if (exponent > 0 && std::abs(x) >= 9007199254740992.0) {
      // An integer above 2^53 in fixed form: to_chars writes its exact value (as printf's %.0f),
      // not the shortest digits padded with zeros. Rare (never in a run's files).
      if (std::signbit(x)) --buf;
      const auto result = std::to_chars(buf, buf + kNumberChars, x);
      ADT_CHECK(result.ec == std::errc());
      return result.ptr;
    }
    // Fixed wins only with few zeros: at most 5 after the digits of an integer, at most 4
    // after "0." (otherwise scientific is shorter), so eight are always enough.
    if (exponent >= 0) {  // an integer below 2^53: the digits, then zeros, are its exact value
      std::memcpy(buf, d, 17);
      buf += n;
      std::memcpy(buf, kZeros, 8);
      return buf + exponent;
    }
    if (sci_exponent >= 0) {  // the point among the digits
      const int before = sci_exponent + 1;
      std::memcpy(buf, d, 17);
      buf += before;
      *buf++ = '.';
      std::memcpy(buf, d + before, 17);
      return buf + (n - before);
    }
    *buf++ = '0';  // below 1: "0.", zeros, the digits
    *buf++ = '.';
    std::memcpy(buf, kZeros, 8);
    buf += -sci_exponent - 1;
    std::memcpy(buf, d, 17);
    return buf + n;
  }
  *buf++ = d[0];
  if (n > 1) {
    *buf++ = '.';
    std::memcpy(buf, d + 1, 16);
    buf += n - 1;
  }
  *buf++ = 'e';
  *buf++ = sci_exponent < 0 ? '-' : '+';
  if (abs_sci_exponent >= 100) *buf++ = static_cast<char>('0' + abs_sci_exponent / 100);
  *buf++ = static_cast<char>('0' + abs_sci_exponent / 10 % 10);
  *buf++ = static_cast<char>('0' + abs_sci_exponent % 10);
  return buf;
}

}  // namespace

std::string FormatDouble(double x) {
  char buf[kNumberChars];
  return std::string(buf, FormatNumber(buf, x));
}

void AppendDouble(std::string* line, double x) {
  char buf[kNumberChars];
  line->append(buf, FormatNumber(buf, x));
}

namespace {
bool CsvCellNeedsQuotes(std::string_view cell) {
  if (cell.empty()) return false;
  // Leading/trailing blanks and a leading '#' would be stripped or read as a comment line.
  const char first = cell.front(), last = cell.back();
  if (first == ' ' || first == '\t' || first == '#' || last == ' ' || last == '\t') return true;
  // One pass (find_first_of scans the set once per character: a third of the write time).
  for (const char c : cell) {
    if (c == ',' || c == '"' || c == '\r' || c == '\n') return true;
  }
  return false;
}

}  // namespace

void AppendCsvCell(std::string* line, std::string_view cell) {
  if (!CsvCellNeedsQuotes(cell)) {
    line->append(cell);
    return;
  }
  line->push_back('"');
  for (char c : cell) {
    if (c == '"') line->push_back('"');
    line->push_back(c);
  }
  line->push_back('"');
}

void CsvRow::Number(double x) {
  Separate();
  if (memory_ == nullptr || cells_ > memory_->size()) {
    AppendDouble(line_, x);
    return;
  }
  Remembered& m = (*memory_)[cells_ - 1];
  const auto bits = std::bit_cast<unsigned long long>(x);
  if (m.size == 0 || m.bits != bits) {
    m.bits = bits;
    m.size = static_cast<unsigned char>(FormatNumber(m.text, x) - m.text);
  }
  line_->append(m.text, m.size);
}

void CsvRow::Integer(long long n) {
  Separate();
  char buf[24];
  line_->append(buf, std::to_chars(buf, buf + sizeof(buf), n).ptr);
}

void CsvRow::Text(std::string_view cell) {
  Separate();
  AppendCsvCell(line_, cell);
}

namespace {
constexpr std::size_t kWriteChunkBytes = 64 * 1024;
}  // namespace

CsvWriter::CsvWriter(std::string path, const std::vector<std::string>& columns)
    : file_(std::move(path)), columns_(columns.size()) {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) buffer_ += ',';
    AppendCsvCell(&buffer_, columns[i]);
  }
  buffer_ += '\n';
  buffer_.reserve(kWriteChunkBytes + 16 * 1024);
}

void CsvWriter::WriteIfFull() {
  if (buffer_.size() < kWriteChunkBytes) return;
  file_.Write(buffer_);
  buffer_.clear();
}

void CsvWriter::Commit() {
  file_.Write(buffer_);
  buffer_.clear();
  file_.Commit();
}

void CsvWriter::Row(const std::vector<double>& values) {
  ADT_CHECK(values.size() == columns_);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) buffer_ += ',';
    AppendDouble(&buffer_, values[i]);
  }
  buffer_ += '\n';
  WriteIfFull();
}

CsvRow CsvWriter::NewRow() {
  return CsvRow(&buffer_, nullptr);
}

CsvRow CsvWriter::NewRow(std::size_t stream) {
  if (memory_.size() <= stream) memory_.resize(stream + 1);
  if (memory_[stream].empty()) memory_[stream].resize(columns_);
  return CsvRow(&buffer_, &memory_[stream]);
}

void CsvWriter::EndRow(const CsvRow& row) {
  ADT_CHECK(row.line_ == &buffer_ && row.cells() == columns_);
  buffer_ += '\n';
  WriteIfFull();
}

void CsvWriter::EndRow(std::size_t cells) {
  ADT_CHECK(cells == columns_);
  buffer_ += line_;
  buffer_ += '\n';
  WriteIfFull();
}

void CsvWriter::TextRow(const std::vector<std::string>& cells) {
  ADT_CHECK(cells.size() == columns_);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) buffer_ += ',';
    AppendCsvCell(&buffer_, cells[i]);
  }
  buffer_ += '\n';
  WriteIfFull();
}

namespace {
std::string_view Trim(std::string_view cell) {
  while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
  while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t' || cell.back() == '\r')) cell.remove_suffix(1);
  return cell;
}

// Splits one record starting at text[*pos] (RFC 4180: a quoted cell may hold commas, doubled
// quotes and line breaks) and advances *pos past its line break. Unquoted cells are trimmed.
// Returns false (with *why) on a quote that is not closed or text after a closing quote.
bool SplitRecord(std::string_view text, std::size_t* pos, std::vector<std::string>* cells, std::size_t* lines,
                 std::string* why) {
  cells->clear();
  *lines = 1;
  std::size_t i = *pos;
  while (true) {
    std::size_t j = i;
    while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
    if (j < text.size() && text[j] == '"') {
      std::string cell;
      ++j;
      while (true) {
        if (j >= text.size()) {
          *why = "quoted cell is not closed";
          return false;
        }
        if (text[j] == '"') {
          if (j + 1 < text.size() && text[j + 1] == '"') {
            cell += '"';
            j += 2;
            continue;
          }
          ++j;
          break;
        }
        if (text[j] == '\n') ++*lines;
        cell += text[j++];
      }
      while (j < text.size() && (text[j] == ' ' || text[j] == '\t' || text[j] == '\r')) ++j;
      if (j < text.size() && text[j] != ',' && text[j] != '\n') {
        *why = "text after the closing quote of a cell";
        return false;
      }
      cells->push_back(std::move(cell));
      i = j;
    } else {
      std::size_t end = i;
      while (end < text.size() && text[end] != ',' && text[end] != '\n') ++end;
      cells->emplace_back(Trim(text.substr(i, end - i)));
      i = end;
    }
    if (i >= text.size()) {
      *pos = text.size() + 1;
      return true;
    }
    if (text[i] == '\n') {
      *pos = i + 1;
      return true;
    }
    ++i;  // comma
  }
}
}  // namespace

std::string ReadTextFile(const std::string& path) {
  // A directory opens as a stream on Linux and reads as empty: say what it is instead.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw InputError("cannot read '" + path + "': it is a directory, expected a file");
  }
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
  std::vector<std::string> cells;
  std::string why;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (Trim(line).empty() || line.front() == '#') {
      ++line_number;
      pos = end + 1;
      continue;
    }
    const std::size_t first_line = line_number + 1;
    std::size_t lines = 1;
    if (!SplitRecord(text, &pos, &cells, &lines, &why)) {
      throw InputError(t.source_ + ":" + std::to_string(first_line) + ": " + why);
    }
    line_number += lines;
    if (!have_header) {
      t.header_ = cells;
      t.header_line_ = first_line;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) {
          throw InputError(t.source_ + ":" + std::to_string(first_line) + ": empty column name in the header");
        }
        if (!t.index_.emplace(cells[i], i).second) {
          throw InputError(t.source_ + ":" + std::to_string(first_line) + ": duplicate column '" + cells[i] + "'");
        }
      }
      have_header = true;
    } else {
      if (cells.size() != t.header_.size()) {
        throw InputError(t.source_ + ":" + std::to_string(first_line) + ": expected " +
                         std::to_string(t.header_.size()) + " cells, got " + std::to_string(cells.size()));
      }
      t.cells_.push_back(cells);
      t.lines_.push_back(first_line);
    }
  }
  if (!have_header) throw InputError(t.source_ + ": empty file, expected a header line");
  return t;
}

void CsvTable::RejectUnknownColumns(const std::vector<std::string>& known,
                                    const std::function<std::string(const std::string&)>& hint) const {
  auto is_known = [&](const std::string& n) { return std::find(known.begin(), known.end(), n) != known.end(); };
  for (std::size_t c = 0; c < header_.size(); ++c) {
    const std::string& name = header_[c];
    if (is_known(name)) continue;
    const std::size_t unknown = static_cast<std::size_t>(
        std::count_if(header_.begin(), header_.end(), [&](const std::string& n) { return !is_known(n); }));
    std::string more;
    if (unknown > 1) more = " (" + std::to_string(unknown - 1) + " more unknown column" + (unknown > 2 ? "s" : "") + " follow)";
    throw InputError(source_ + ":" + std::to_string(header_line_) + ": unknown column '" + name + "' (column " +
                     std::to_string(c + 1) + " of the header): " +
                     (hint ? hint(name) : std::string("not a column adtbench writes")) + more);
  }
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
