#include "io/gnss_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "sim/gnss/gnss_emulator.h"

namespace adt::io {
namespace {

namespace fs = std::filesystem;

class GnssCsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("adt_gnss_csv_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void WriteText(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
  }
  fs::path dir_;
};

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameBits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return SameBits(a.x(), b.x()) && SameBits(a.y(), b.y()) && SameBits(a.z(), b.z());
}
bool SameBits(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (!SameBits(a(r, c), b(r, c))) return false;
    }
  }
  return true;
}

// Emulator output over two minutes with faults, so every status and NaN rows occur.
void Simulate(std::vector<GnssEpoch>* epochs, std::vector<GnssErrorTruth>* errors) {
  gnss::GnssOptions o;
  o.clas.environment = gnss::Environment::kSuburban;
  gnss::ScheduledFault f;
  f.kind = FaultKind::kPairWrongFix;
  f.target = "1-3";
  f.start_sec = 1030.0;
  o.faults.scheduled.push_back(f);
  f.kind = FaultKind::kLatency;
  f.target = "2";
  o.faults.scheduled.push_back(f);
  f.kind = FaultKind::kStaleBase;
  f.target = "2";
  f.start_sec = 1070.0;
  o.faults.scheduled.push_back(f);
  o.faults.outages.push_back({1050.0, 5.0, 0, 0, 0});
  gnss::GnssEmulator emulator(o, 99);
  for (int k = 0; k < 20 * 120; ++k) {
    TruthSample t;
    t.t_sec = 1000.0 + k * 0.05;  // times that are not exact in binary
    for (int i = 0; i < kNumAntennas; ++i) t.p_WA_W[i] = Eigen::Vector3d(1.0 / 3.0 * k + i, -0.1 * i, 3.5);
    t.v_WF_W = Eigen::Vector3d(6.67, 0, 0);
    GnssEpoch e;
    GnssErrorTruth r;
    emulator.Measure(t, &e, &r);
    // Satellite counts and unreported ages as a receiver log would carry them.
    for (int i = 0; i < kNumAntennas; ++i) e.clas[i].num_satellites = (k + i) % 15 - 1;
    for (int m = 0; m < kNumPairs; ++m) {
      e.moving_base[m].num_satellites = (k + m) % 12;
      if (k % 7 == 0) e.moving_base[m].age_sec = std::nan("");
    }
    epochs->push_back(e);
    errors->push_back(r);
  }
}

TEST_F(GnssCsvTest, RoundTripIsBitExact) {
  std::vector<GnssEpoch> epochs;
  std::vector<GnssErrorTruth> errors;
  Simulate(&epochs, &errors);
  {
    GnssCsvWriter w(Path("gnss.csv"));
    GnssErrorCsvWriter we(Path("gnss_errors.csv"));
    for (std::size_t k = 0; k < epochs.size(); ++k) {
      w.Write(epochs[k]);
      we.Write(errors[k]);
    }
    w.Commit();
    we.Commit();
  }
  const auto back = ReadGnssCsv(Path("gnss.csv"));
  const auto back_errors = ReadGnssErrorCsv(Path("gnss_errors.csv"));
  ASSERT_EQ(back.size(), epochs.size());
  ASSERT_EQ(back_errors.size(), errors.size());
  std::array<int, 4> statuses{};
  int wrong = 0, stale = 0, stamped = 0;
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    ASSERT_TRUE(SameBits(back[k].t_sec, epochs[k].t_sec));
    for (int i = 0; i < kNumAntennas; ++i) {
      for (auto member : {&GnssEpoch::clas, &GnssEpoch::rtk}) {
        const PositionSolution& a = (epochs[k].*member)[i];
        const PositionSolution& b = (back[k].*member)[i];
        ASSERT_TRUE(SameBits(a.p_W, b.p_W)) << k;
        ASSERT_TRUE(SameBits(a.cov_W, b.cov_W)) << k;
        ASSERT_EQ(a.status, b.status);
        ASSERT_TRUE(SameBits(a.age_sec, b.age_sec));
        ASSERT_EQ(a.num_satellites, b.num_satellites);
        ++statuses[static_cast<int>(a.status)];
      }
    }
    for (int m = 0; m < kNumPairs; ++m) {
      const BaselineSolution& a = epochs[k].moving_base[m];
      const BaselineSolution& b = back[k].moving_base[m];
      ASSERT_TRUE(SameBits(a.b_W, b.b_W));
      ASSERT_TRUE(SameBits(a.cov_W, b.cov_W));
      ASSERT_EQ(a.status, b.status);
      ASSERT_TRUE(SameBits(a.ratio, b.ratio));
      ASSERT_EQ(a.num_satellites, b.num_satellites);
      ASSERT_TRUE(SameBits(a.age_sec, b.age_sec));
      stale += a.age_sec > 0.0;
    }
    auto same_error = [](const InjectedError& a, const InjectedError& b) {
      return SameBits(a.true_value, b.true_value) && SameBits(a.common, b.common) &&
             SameBits(a.independent, b.independent) && SameBits(a.white, b.white) && SameBits(a.fault, b.fault) &&
             SameBits(a.total, b.total) && a.is_wrong_fix == b.is_wrong_fix && a.fault_id == b.fault_id &&
             a.fault_kind == b.fault_kind;
    };
    for (int i = 0; i < kNumAntennas; ++i) {
      ASSERT_TRUE(same_error(errors[k].clas[i], back_errors[k].clas[i]));
      ASSERT_TRUE(same_error(errors[k].rtk[i], back_errors[k].rtk[i]));
    }
    for (int m = 0; m < kNumPairs; ++m) {
      ASSERT_TRUE(same_error(errors[k].moving_base[m], back_errors[k].moving_base[m]));
      wrong += errors[k].moving_base[m].is_wrong_fix;
      stamped += errors[k].moving_base[m].fault_id != 0;
    }
  }
  EXPECT_GT(stale, 0);
  EXPECT_GT(stamped, 0);
  // The sample exercised every status and a wrong fix (otherwise the test proves less).
  for (int s = 0; s < 4; ++s) EXPECT_GT(statuses[s], 0) << s;
  EXPECT_GT(wrong, 0);
}

// Header + one row; the header can be edited to build malformed files.
std::string OneEpochText(const std::vector<std::string>& header, const std::vector<std::string>& row) {
  std::string text;
  for (std::size_t i = 0; i < header.size(); ++i) text += (i ? "," : "") + header[i];
  text += "\n";
  for (std::size_t i = 0; i < row.size(); ++i) text += (i ? "," : "") + row[i];
  return text + "\n";
}

std::vector<std::string> CleanRow(double t) {
  std::vector<std::string> row;
  for (const auto& c : GnssCsvColumns()) {
    if (c == "t_sec") {
      row.push_back(FormatDouble(t));
    } else if (c.ends_with("_status")) {
      row.push_back("fix");
    } else if (c.ends_with("_ns")) {
      row.push_back("12");
    } else {
      row.push_back("0.5");
    }
  }
  return row;
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(GnssCsvTest, ADirectoryIsRefusedAsADirectoryNotReadAsAnEmptyFile) {
  fs::create_directories(Path("logs"));
  const std::string m = Message([&] { ReadGnssCsv(Path("logs")); });
  EXPECT_NE(m.find("it is a directory, expected a file"), std::string::npos) << m;
}

TEST_F(GnssCsvTest, ReaderErrorsNameFileLineAndColumn) {
  const auto header = GnssCsvColumns();
  auto index = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::string text = OneEpochText(header, CleanRow(1.0));
  {  // A valid file reads.
    const std::string second = OneEpochText(header, CleanRow(1.5));
    WriteText("ok.csv", "# a comment line\n" + text + second.substr(second.find('\n') + 1));
    const auto epochs = ReadGnssCsv(Path("ok.csv"));
    ASSERT_EQ(epochs.size(), 2u);
    EXPECT_EQ(epochs[1].t_sec, 1.5);
    EXPECT_EQ(epochs[0].moving_base[5].status, FixStatus::kFix);
  }
  {  // Non-numeric cell.
    auto row = CleanRow(1.0);
    row[index("clas3_n_m")] = "abc";
    WriteText("a.csv", OneEpochText(header, row));
    const std::string m = Message([&] { ReadGnssCsv(Path("a.csv")); });
    EXPECT_NE(m.find(Path("a.csv") + ":2: column 'clas3_n_m'"), std::string::npos) << m;
  }
  {  // Bad status name, and single on a baseline.
    auto row = CleanRow(1.0);
    row[index("clas2_status")] = "fixed";
    WriteText("b.csv", OneEpochText(header, row));
    std::string m = Message([&] { ReadGnssCsv(Path("b.csv")); });
    EXPECT_NE(m.find(Path("b.csv") + ":2: column 'clas2_status': 'fixed' is not a status"), std::string::npos) << m;
    row = CleanRow(1.0);
    row[index("mb24_status")] = "single";
    WriteText("b2.csv", OneEpochText(header, row));
    m = Message([&] { ReadGnssCsv(Path("b2.csv")); });
    EXPECT_NE(m.find(":2: column 'mb24_status'"), std::string::npos) << m;
  }
  {  // Time not increasing: the second data row is line 4 (comment, header, row).
    WriteText("c.csv", "#x\n" + text + text.substr(text.find('\n') + 1));
    const std::string m = Message([&] { ReadGnssCsv(Path("c.csv")); });
    EXPECT_NE(m.find(Path("c.csv") + ":4: column 't_sec': time 1 does not increase"), std::string::npos) << m;
  }
  {  // A partial group: header line and the missing column.
    auto h = header;
    auto row = CleanRow(1.0);
    const std::size_t k = index("rtk4_cov_nu_m2");
    h.erase(h.begin() + k);
    row.erase(row.begin() + k);
    WriteText("d.csv", "# comment\n" + OneEpochText(h, row));
    const std::string m = Message([&] { ReadGnssCsv(Path("d.csv")); });
    EXPECT_NE(m.find(Path("d.csv") + ":2: missing column 'rtk4_cov_nu_m2'"), std::string::npos) << m;
  }
  {  // Missing t_sec.
    auto h = header;
    auto row = CleanRow(1.0);
    h.erase(h.begin());
    row.erase(row.begin());
    WriteText("e.csv", OneEpochText(h, row));
    const std::string m = Message([&] { ReadGnssCsv(Path("e.csv")); });
    EXPECT_NE(m.find(Path("e.csv") + ":1: missing column 't_sec'"), std::string::npos) << m;
  }
  {  // Whole group absent: reads as none.
    std::vector<std::string> h, row;
    const auto full = CleanRow(2.0);
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (header[k].rfind("rtk", 0) == 0) continue;
      h.push_back(header[k]);
      row.push_back(full[k]);
    }
    WriteText("f.csv", OneEpochText(h, row));
    const auto epochs = ReadGnssCsv(Path("f.csv"));
    ASSERT_EQ(epochs.size(), 1u);
    EXPECT_EQ(epochs[0].rtk[2].status, FixStatus::kNone);
    EXPECT_TRUE(std::isnan(epochs[0].rtk[2].p_W.x()));
    EXPECT_EQ(epochs[0].clas[2].status, FixStatus::kFix);
  }
  {  // Errors file: bad wrong_fix flag.
    std::vector<std::string> row;
    for (const auto& c : GnssErrorCsvColumns()) {
      row.push_back(c.ends_with("_wrong_fix") || c.ends_with("_fault_id") ? "0"
                    : c.ends_with("_fault_kind")                          ? "none"
                                                                          : "0.25");
    }
    row[0] = "3";
    const auto eh = GnssErrorCsvColumns();
    row[static_cast<std::size_t>(std::find(eh.begin(), eh.end(), "mb34_wrong_fix") - eh.begin())] = "yes";
    WriteText("g.csv", OneEpochText(eh, row));
    const std::string m = Message([&] { ReadGnssErrorCsv(Path("g.csv")); });
    EXPECT_NE(m.find(Path("g.csv") + ":2: column 'mb34_wrong_fix'"), std::string::npos) << m;
  }
  {  // Errors file: a fault kind that does not exist, and an id without its kind.
    const auto eh = GnssErrorCsvColumns();
    std::vector<std::string> row;
    for (const auto& c : eh) {
      row.push_back(c.ends_with("_wrong_fix") || c.ends_with("_fault_id") ? "0"
                    : c.ends_with("_fault_kind")                          ? "none"
                                                                          : "0.25");
    }
    row[0] = "3";
    auto at = [&](const std::string& n) { return static_cast<std::size_t>(std::find(eh.begin(), eh.end(), n) - eh.begin()); };
    auto bad = row;
    bad[at("mb13_fault_id")] = "4";
    bad[at("mb13_fault_kind")] = "stale";
    WriteText("h.csv", OneEpochText(eh, bad));
    std::string m = Message([&] { ReadGnssErrorCsv(Path("h.csv")); });
    EXPECT_NE(m.find(Path("h.csv") + ":2: column 'mb13_fault_kind': 'stale' is not a fault kind"), std::string::npos) << m;
    bad[at("mb13_fault_kind")] = "none";
    WriteText("h2.csv", OneEpochText(eh, bad));
    m = Message([&] { ReadGnssErrorCsv(Path("h2.csv")); });
    EXPECT_NE(m.find(":2: column 'mb13_fault_kind'"), std::string::npos) << m;
    bad[at("mb13_fault_kind")] = "stale_base";
    WriteText("h3.csv", OneEpochText(eh, bad));
    EXPECT_EQ(ReadGnssErrorCsv(Path("h3.csv"))[0].moving_base[1].fault_kind, FaultKind::kStaleBase);
  }
  EXPECT_NE(Message([&] { ReadGnssCsv(Path("does_not_exist.csv")); }).find("does_not_exist.csv"), std::string::npos);
}

// Files written before the satellite-count, base-age and fault-id columns existed still read:
// absent optional columns read as not reported (ns -1, base age NaN, fault id 0 / none). A column
// the format does not know is an error, so a misspelt optional column is never silently ignored.
TEST_F(GnssCsvTest, AbsentOptionalColumnsReadAsUnknownAndUnknownColumnsAreErrors) {
  auto drop_optional = [](const std::vector<std::string>& names, const std::vector<std::string>& full,
                          std::vector<std::string>* h, std::vector<std::string>* row) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string& c = names[k];
      if (c.ends_with("_ns") || (c.rfind("mb", 0) == 0 && c.ends_with("_age_sec")) || c.ends_with("_fault_id") ||
          c.ends_with("_fault_kind")) {
        continue;
      }
      h->push_back(c);
      row->push_back(full[k]);
    }
  };
  std::vector<std::string> h, row;
  drop_optional(GnssCsvColumns(), CleanRow(1.0), &h, &row);
  WriteText("old.csv", OneEpochText(h, row));
  const auto epochs = ReadGnssCsv(Path("old.csv"));
  ASSERT_EQ(epochs.size(), 1u);
  EXPECT_EQ(epochs[0].clas[1].num_satellites, -1);
  EXPECT_EQ(epochs[0].moving_base[2].num_satellites, -1);
  EXPECT_TRUE(std::isnan(epochs[0].moving_base[2].age_sec));
  EXPECT_EQ(epochs[0].moving_base[2].status, FixStatus::kFix);

  const auto eh = GnssErrorCsvColumns();
  std::vector<std::string> full;
  for (const auto& c : eh) full.push_back(c.ends_with("_wrong_fix") ? "1" : "0.25");
  full[0] = "2";
  std::vector<std::string> eh_old, erow;
  drop_optional(eh, full, &eh_old, &erow);
  WriteText("old_errors.csv", OneEpochText(eh_old, erow));
  const auto errors = ReadGnssErrorCsv(Path("old_errors.csv"));
  EXPECT_EQ(errors[0].moving_base[0].fault_id, 0u);
  EXPECT_EQ(errors[0].moving_base[0].fault_kind, FaultKind::kNone);
  EXPECT_TRUE(errors[0].moving_base[0].is_wrong_fix);

  h.push_back("mb12_nss");
  row.push_back("9");
  WriteText("typo.csv", OneEpochText(h, row));
  const std::string m = Message([&] { ReadGnssCsv(Path("typo.csv")); });
  EXPECT_NE(m.find(Path("typo.csv") + ":1: unknown column 'mb12_nss'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'mb12_ns'?"), std::string::npos) << m;
}

// A misnamed or partly misnamed group is an error naming the header line, the column and what
// was probably meant: never read as "group absent, status none throughout".
TEST_F(GnssCsvTest, UnknownColumnGroupsAreErrorsWithDidYouMean) {
  const auto header = GnssCsvColumns();
  const auto row = CleanRow(1.0);
  // Renames the columns for which `pick` holds by `rename`, writes the file after one comment line
  // (so the header is line 2) and returns the reader's message.
  auto message = [&](const std::string& file, auto pick, auto rename) {
    auto h = header;
    for (auto& c : h) {
      if (pick(c)) c = rename(c);
    }
    WriteText(file, "# a receiver log\n" + OneEpochText(h, row));
    return Message([&] { ReadGnssCsv(Path(file)); });
  };
  auto column_of = [&](const std::string& name) {
    return std::to_string(std::find(header.begin(), header.end(), name) - header.begin() + 1);
  };
  auto group = [](const std::string& g) { return [g](const std::string& c) { return c.rfind(g + "_", 0) == 0; }; };
  auto regroup = [](const std::string& to) {
    return [to](const std::string& c) { return to + c.substr(c.find('_')); };
  };
  {  // The pair written base-last: mb21 for mb12. Edit distance alone would say mb23.
    const std::string m = message("mb21.csv", group("mb12"), regroup("mb21"));
    EXPECT_EQ(m, Path("mb21.csv") + ":2: unknown column 'mb21_e_m' (column " + column_of("mb12_e_m") +
                     " of the header): pairs are named with the lower antenna number first (mb12 is antenna 2 minus "
                     "antenna 1; negate a baseline from 2 to 1); did you mean 'mb12_e_m'? (12 more unknown columns follow)");
  }
  {  // An antenna the bench does not have.
    const std::string m = message("clas5.csv", group("clas4"), regroup("clas5"));
    EXPECT_NE(m.find(Path("clas5.csv") + ":2: unknown column 'clas5_e_m' (column " + column_of("clas4_e_m") +
                     " of the header): there is no antenna 5: antennas are numbered 1 to 4 (clas1_ .. clas4_)"),
              std::string::npos) << m;
  }
  {  // A pair that does not exist.
    const std::string m = message("mb11.csv", group("mb34"), regroup("mb33"));
    EXPECT_NE(m.find("unknown column 'mb33_e_m' (column " + column_of("mb34_e_m") +
                     " of the header): there is no pair 'mb33': the pairs are mb12, mb13, mb14, mb23, mb24 and mb34"),
              std::string::npos) << m;
  }
  {  // A typo'd suffix inside a known group: one column of an otherwise complete group.
    const std::string m = message(
        "suffix.csv", [](const std::string& c) { return c == "clas2_cov_ee_m2"; },
        [](const std::string&) { return std::string("clas2_cov_ee_m"); });
    EXPECT_EQ(m, Path("suffix.csv") + ":2: unknown column 'clas2_cov_ee_m' (column " + column_of("clas2_cov_ee_m2") +
                     " of the header): did you mean 'clas2_cov_ee_m2'?");
  }
  {  // A typo'd suffix in the baseline vector, and a misspelt group name.
    const std::string up = message(
        "up.csv", [](const std::string& c) { return c == "mb24_u_m"; }, [](const std::string&) { return std::string("mb24_up_m"); });
    EXPECT_NE(up.find("unknown column 'mb24_up_m' (column " + column_of("mb24_u_m") + " of the header): did you mean 'mb24_u_m'?"),
              std::string::npos) << up;
    const std::string clsa = message("clsa.csv", group("clas2"), regroup("clsa2"));
    EXPECT_NE(clsa.find("unknown column 'clsa2_e_m' (column " + column_of("clas2_e_m") +
                        " of the header): did you mean 'clas2_e_m'?"),
              std::string::npos) << clsa;
  }
  {  // Nothing close: says so instead of guessing.
    const std::string m = message(
        "far.csv", [](const std::string& c) { return c == "rtk3_ns"; }, [](const std::string&) { return std::string("speed_mps"); });
    EXPECT_NE(m.find("unknown column 'speed_mps' (column " + column_of("rtk3_ns") +
                     " of the header): not a column of this format (see io/GNSS_CSV.md)"),
              std::string::npos) << m;
  }
}

// io/GNSS_CSV.md documents every column (indices written as <i> and <ab>).
TEST(GnssCsvDocTest, EveryColumnIsDocumented) {
  std::ifstream in(std::string(ADT_SOURCE_DIR) + "/io/GNSS_CSV.md");
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::regex antenna("^(clas|rtk)[1-4]_");
  const std::regex pair("^mb[1-4][1-4]_");
  for (const auto& c : GnssCsvColumns()) {
    std::string pattern = std::regex_replace(c, antenna, "$1<i>_");
    pattern = std::regex_replace(pattern, pair, "mb<ab>_");
    // Covariance and rtk columns are documented as ranges; check the distinctive suffix.
    const bool listed = doc.find("`" + pattern + "`") != std::string::npos ||
                        (c.find("_cov_") != std::string::npos && doc.find(pattern.substr(pattern.find("_cov_"))) != std::string::npos) ||
                        (c.rfind("rtk", 0) == 0 && doc.find("`clas<i>" + pattern.substr(6) + "`") != std::string::npos);
    EXPECT_TRUE(listed) << c << " as " << pattern;
  }
  for (const char* part : {"true", "common", "independent", "white", "fault", "total"}) {
    EXPECT_NE(doc.find(std::string("`<p>_") + part + "_e_m`"), std::string::npos) << part;
  }
  EXPECT_NE(doc.find("`<p>_wrong_fix`"), std::string::npos);
  EXPECT_NE(doc.find("`<p>_fault_id`"), std::string::npos);
  EXPECT_NE(doc.find("`<p>_fault_kind`"), std::string::npos);
}

}  // namespace
}  // namespace adt::io
