#include "core/csv.h"

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <unistd.h>

#include "core/error.h"
#include "test/support/test_files.h"
#include "core/rng.h"

namespace adt {
namespace {

namespace fs = std::filesystem;
using adt::test::FreshTempDir;
using adt::test::ReadFileText;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

double ReadBack(const std::string& text) {
  const CsvTable t = CsvTable::Parse("x\n" + text + "\n", "mem");
  return t.Number(0, 0);
}

TEST(Csv, FormatDoubleRoundTripsBitExact) {
  for (double x : {0.0, -0.0, 1.0, 0.1, 1.0 / 3.0, -2.5e-300, 1.7976931348623157e308, 2.2250738585072014e-308,
                   123456789.123456789}) {
    EXPECT_TRUE(SameBits(ReadBack(FormatDouble(x)), x)) << FormatDouble(x);
  }
  RandomStream rng(3, "csv");
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t bits = rng.NextU64();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    if (std::fpclassify(x) == FP_SUBNORMAL) continue;  // see SubnormalsRoundTrip
    ASSERT_TRUE(SameBits(ReadBack(FormatDouble(x)), x)) << FormatDouble(x);
  }
  EXPECT_TRUE(std::isnan(ReadBack("nan")));
  EXPECT_EQ(ReadBack("inf"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(ReadBack("-inf"), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(ReadBack("+2.5"), 2.5);
}

TEST(Csv, SubnormalsRoundTrip) {
  for (double x : {std::numeric_limits<double>::denorm_min(), 4.9406564584124654e-320, -1e-310}) {
    std::string text = FormatDouble(x);
    double back = 0.0;
    try {
      back = ReadBack(text);
    } catch (const InputError& e) {
      ADD_FAILURE() << "subnormal " << text << " does not read back: " << e.what();
      continue;
    }
    EXPECT_TRUE(SameBits(back, x)) << text;
  }
}

TEST(Csv, WriterAndTableRoundTrip) {
  const std::string path = FreshTempDir("adt_core_csv_roundtrip") + "/t.csv";
  {
    CsvWriter w(path, {"t_sec", "status", "x_m"});
    w.TextRow({FormatDouble(0.05), "fix", FormatDouble(-1.0 / 7.0)});
    w.Row({0.1, 2.0, 1e-17});
    w.Commit();
  }
  EXPECT_EQ(ReadFileText(path), "t_sec,status,x_m\n0.05,fix,-0.14285714285714285\n0.1,2,1e-17\n");
  const CsvTable t = CsvTable::Read(path);
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.Text(0, t.Column("status")), "fix");
  EXPECT_EQ(t.Number(0, t.Column("x_m")), -1.0 / 7.0);
  EXPECT_EQ(t.Number(1, 2), 1e-17);
  EXPECT_EQ(t.LineOf(1), 3u);
}

TEST(Csv, AtomicFileLeavesNothingWithoutCommit) {
  const std::string dir = FreshTempDir("adt_core_csv_atomic");
  {
    AtomicFile f(dir + "/out.txt");
    f.Write("half a run");
    // Exactly one file: the temporary one, under a name unique to this process and writer.
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    ASSERT_EQ(names.size(), 1u);
    EXPECT_EQ(names[0].rfind("out.txt." + std::to_string(::getpid()) + "-", 0), 0u) << names[0];
    EXPECT_FALSE(fs::exists(dir + "/out.txt"));
  }
  EXPECT_TRUE(fs::is_empty(dir));
  {
    AtomicFile f(dir + "/out.txt");
    f.Write("whole");
    f.Commit();
  }
  EXPECT_EQ(ReadFileText(dir + "/out.txt"), "whole");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  // A committed file is replaced only by a later commit.
  {
    AtomicFile f(dir + "/out.txt");
    f.Write("interrupted");
  }
  EXPECT_EQ(ReadFileText(dir + "/out.txt"), "whole");
  WriteFileAtomic(dir + "/other.txt", "abc");
  EXPECT_EQ(ReadFileText(dir + "/other.txt"), "abc");
  EXPECT_THROW(AtomicFile(dir + "/no/such/dir/x"), RunError);
}

std::string ParseError(const std::string& text) {
  try {
    CsvTable::Parse(text, "f.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The header's line counts the comment and blank lines before it; every unknown column is
// counted in the message, the first is named with its position, and the caller's hint is used.
TEST(Csv, UnknownColumnsAreRefusedAtTheHeaderLine) {
  const CsvTable t = CsvTable::Parse("# c\n\na,x,b,y\n1,2,3,4\n", "f.csv");
  EXPECT_EQ(t.HeaderLine(), 3u);
  EXPECT_NO_THROW(t.RejectUnknownColumns({"a", "b", "x", "y"}));
  auto error = [&](const std::function<std::string(const std::string&)>& hint) {
    try {
      t.RejectUnknownColumns({"a", "b"}, hint);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error(nullptr),
            "f.csv:3: unknown column 'x' (column 2 of the header): not a column adtbench writes (1 more unknown column "
            "follow)");
  EXPECT_EQ(error([](const std::string& n) { return "did you mean '" + n + "1'?"; }),
            "f.csv:3: unknown column 'x' (column 2 of the header): did you mean 'x1'? (1 more unknown column follow)");
}

TEST(Csv, TableErrorsNameFileLineAndColumn) {
  EXPECT_EQ(ParseError("a,b\n1,2\n3\n"), "f.csv:3: expected 2 cells, got 1");
  EXPECT_EQ(ParseError("# comment\n\na,b\n1,2,3\n"), "f.csv:4: expected 2 cells, got 3");
  EXPECT_EQ(ParseError(""), "f.csv: empty file, expected a header line");
  EXPECT_EQ(ParseError("a,a\n"), "f.csv:1: duplicate column 'a'");
  EXPECT_EQ(ParseError("a,,b\n"), "f.csv:1: empty column name in the header");
  const CsvTable t = CsvTable::Parse("# c\na, b\r\n1 ,x\r\n\n2,1e\n", "f.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.LineOf(0), 3u);
  EXPECT_EQ(t.LineOf(1), 5u);
  EXPECT_EQ(t.Number(0, t.Column("a")), 1.0);  // cells are trimmed
  try {
    t.Number(0, t.Column("b"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv:3: column 'b': 'x' is not a number");
  }
  try {
    t.Number(1, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv:5: column 'b': '1e' is not a number");
  }
  try {
    t.Column("c");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv: missing column 'c'");
  }
  EXPECT_THROW(CsvTable::Read(FreshTempDir("adt_core_csv_missing") + "/absent.csv"), InputError);
}

}  // namespace
}  // namespace adt

namespace adt {
namespace {

// RFC 4180: cells holding separators, quotes, line breaks, edge blanks or a leading '#' are
// quoted and read back unchanged; plain cells are written as they are.
TEST(Csv, TextCellsRoundTripWithQuoting) {
  const std::string dir = adt::test::FreshTempDir("adt_core_csv_quoting");
  const std::vector<std::string> tricky = {"a,b",  "say \"hi\"", "line\nbreak", " lead", "trail ",
                                           "#hash", "[1, 2]",      "plain",        "",      "cr\r\nlf"};
  {
    CsvWriter w(dir + "/q.csv", {"index", "value"});
    for (std::size_t i = 0; i < tricky.size(); ++i) w.TextRow({std::to_string(i), tricky[i]});
    w.Commit();
  }
  const std::string text = adt::test::ReadFileText(dir + "/q.csv");
  EXPECT_NE(text.find("7,plain\n"), std::string::npos) << text;
  EXPECT_NE(text.find("0,\"a,b\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("1,\"say \"\"hi\"\"\"\n"), std::string::npos) << text;
  const CsvTable t = CsvTable::Read(dir + "/q.csv");
  ASSERT_EQ(t.rows(), tricky.size());
  for (std::size_t i = 0; i < tricky.size(); ++i) EXPECT_EQ(t.Text(i, 1), tricky[i]) << i;
  // The line break inside cell 2 moves the following rows down one line each.
  EXPECT_EQ(t.LineOf(2), 4u);
  EXPECT_EQ(t.LineOf(3), 6u);
}

// A row built in place writes the bytes TextRow writes for the same cells (numbers through
// AppendDouble = FormatDouble, text through AppendCsvCell), tricky values included.
TEST(Csv, RowsBuiltInPlaceMatchTextRowsByteForByte) {
  const std::string dir = adt::test::FreshTempDir("adt_core_csv_in_place");
  RandomStream rng(3, "csv_in_place");
  std::vector<double> values = {0.0, -0.0, 1e-310, std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(), 0.1, 1.0 / 3.0};
  for (int k = 0; k < 200; ++k) values.push_back(rng.Normal() * std::pow(10.0, rng.Uniform(-12, 12)));
  const std::vector<std::string> text = {"a,b", "say \"hi\"", "#hash", "plain", ""};
  {
    CsvWriter a(dir + "/a.csv", {"x", "t"});
    CsvWriter b(dir + "/b.csv", {"x", "t"});
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::string& cell = text[i % text.size()];
      a.TextRow({FormatDouble(values[i]), cell});
      std::string& line = b.BeginRow();
      AppendDouble(&line, values[i]);
      line.push_back(',');
      AppendCsvCell(&line, cell);
      b.EndRow(2);
      std::string single;
      AppendDouble(&single, values[i]);
      EXPECT_EQ(single, FormatDouble(values[i]));
    }
    a.Commit();
    b.Commit();
  }
  EXPECT_EQ(ReadFileText(dir + "/a.csv"), ReadFileText(dir + "/b.csv"));
}

// FormatDouble is std::to_chars' shortest round-trip text (its zero shortcut included) on any
// finite double: random bit patterns cover subnormals, huge and tiny exponents, both zeros.
TEST(Csv, FormatDoubleIsToCharsShortestOnRandomBitPatterns) {
  RandomStream rng(5, "csv_format_bits");
  std::vector<double> values = {0.0, -0.0, 1.0, -1.0, 1e5, 1e-5, 123456.0, 1e22, 5e-324, -5e-324,
                                std::numeric_limits<double>::max(), std::numeric_limits<double>::min()};
  for (int k = 0; k < 200000; ++k) {
    const auto bits = (static_cast<std::uint64_t>(rng.Uniform(0, 4294967296.0)) << 32) |
                      static_cast<std::uint64_t>(rng.Uniform(0, 4294967296.0));
    values.push_back(std::bit_cast<double>(bits));
  }
  // Where fixed and scientific trade places, integers with trailing zeros, and a run's values.
  for (int e = -325; e <= 308; ++e) {
    for (double m : {1.0, 1.5, 2.5, 9.999999999999999, 1.2345678901234567, 5.0}) values.push_back(m * std::pow(10.0, e));
  }
  for (int k = 0; k < 100000; ++k) values.push_back(static_cast<double>(k) * (k % 2 ? 1.0 : -10.0));
  for (int k = 0; k < 100000; ++k) values.push_back(rng.Normal() * std::pow(10.0, rng.Uniform(-6, 4)));
  for (int k = 0; k < 2000; ++k) values.push_back(std::nextafter(std::pow(10.0, k % 40 - 20), k % 3 ? 0.0 : 1e300));
  std::size_t checked = 0;
  for (double x : values) {
    if (!std::isfinite(x)) continue;
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), x);
    ASSERT_EQ(FormatDouble(x), std::string(buf, r.ptr)) << std::bit_cast<std::uint64_t>(x);
    ++checked;
  }
  EXPECT_GT(checked, 390000u);
}

// Rows built with CsvRow, with and without a stream's column memory, interleaving two streams
// and crossing many write chunks, are byte for byte what TextRow writes. The memory compares
// bits: 0 and -0 (equal as doubles) alternating in one column must still print as 0 and -0.
TEST(Csv, CsvRowsWithColumnMemoryMatchTextRowsByteForByte) {
  const std::string dir = adt::test::FreshTempDir("adt_core_csv_row_memory");
  RandomStream rng(7, "csv_row_memory");
  const std::vector<std::string> words = {"fix", "float", "a,b", "#x", ""};
  {
    CsvWriter a(dir + "/a.csv", {"x", "zero", "slow", "n", "word"});
    CsvWriter b(dir + "/b.csv", {"x", "zero", "slow", "n", "word"});
    for (int k = 0; k < 20000; ++k) {
      const int stream = k % 2;
      const double x = rng.Normal() * 1e-3;
      const double zero = (k / 2) % 3 == 0 ? -0.0 : 0.0;
      const double slow = stream == 0 ? std::floor(k / 50.0) * 0.1 : std::nan("");  // repeats 50 rows
      const long long n = k % 7 - 3;
      const std::string& word = words[static_cast<std::size_t>(k) % words.size()];
      a.TextRow({FormatDouble(x), FormatDouble(zero), FormatDouble(slow), std::to_string(n), word});
      CsvRow row = k % 5 == 0 ? b.NewRow() : b.NewRow(static_cast<std::size_t>(stream));
      row.Number(x);
      row.Number(zero);
      row.Number(slow);
      row.Integer(n);
      row.Text(word);
      EXPECT_EQ(row.cells(), 5u);
      b.EndRow(row);
    }
    a.Commit();
    b.Commit();
  }
  const std::string text = ReadFileText(dir + "/b.csv");
  EXPECT_GT(text.size(), 4u * 64 * 1024);  // several write chunks
  EXPECT_NE(text.find(",-0,"), std::string::npos);
  EXPECT_EQ(ReadFileText(dir + "/a.csv"), text);
}

TEST(CsvDeathTest, RowWithTheWrongNumberOfCellsAborts) {
  const std::string dir = adt::test::FreshTempDir("adt_core_csv_row_count");
  EXPECT_DEATH(
      {
        CsvWriter w(dir + "/w.csv", {"a", "b"});
        CsvRow row = w.NewRow();
        row.Number(1.0);
        w.EndRow(row);
      },
      "");
}

TEST(Csv, UnclosedQuoteIsAnErrorNamingTheLine) {
  try {
    CsvTable::Parse("a,b\n1,\"open\n2,3\n", "mem.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mem.csv:2: quoted cell is not closed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvTable::Parse("a,b\n\"x\"y,3\n", "mem.csv"), InputError);
}

TEST(Csv, ReadingADirectoryIsAnErrorSayingSo) {
  const std::string dir = adt::test::FreshTempDir("adt_core_csv_dir");
  try {
    ReadTextFile(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adt
