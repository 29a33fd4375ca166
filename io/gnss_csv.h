// The bench's GNSS file formats: `gnss.csv` (what the receivers reported, one row per epoch:
// CLAS and reference RTK per antenna, moving-base baselines per pair, each with its reported
// covariance and status) and `gnss_errors.csv` (the emulator's side stream of injected errors,
// read only by evaluation). Column names carry units (`clas1_e_m`, `mb12_cov_ee_m2`); numbers
// are written shortest-round-trip so re-reading reproduces a run bit for bit; status none is
// written with `nan` values. The full column list is in io/GNSS_CSV.md; gnss.csv is also the
// input format of `adtbench estimate gnss.csv` for users' own receiver logs.
//
// Readers are strict: a non-numeric cell, an unknown status name or a time that does not increase
// throws adt::InputError naming file, line and column. A measurement group (all columns of e.g.
// `rtk3_` or `mb34_`) may be left out entirely and then reads as status none; a group with only
// some of its columns is an error naming the first missing one. `t_sec` is required.
//
// Usage:
//   adt::io::GnssCsvWriter writer(dir + "/gnss.csv");
//   for (const adt::GnssEpoch& e : epochs) writer.Write(e);
//   writer.Commit();                                   // atomic: file appears complete or not at all
//   std::vector<adt::GnssEpoch> back = adt::io::ReadGnssCsv(dir + "/gnss.csv");
#pragma once

#include <string>
#include <vector>

#include "core/csv.h"
#include "core/types.h"

namespace adt::io {

// Header of gnss.csv / gnss_errors.csv in file order.
std::vector<std::string> GnssCsvColumns();
std::vector<std::string> GnssErrorCsvColumns();

class GnssCsvWriter {
 public:
  // Throws RunError if the file cannot be created.
  explicit GnssCsvWriter(std::string path);
  void Write(const GnssEpoch& epoch);
  // Renames the finished file into place; without it the partial file is removed.
  void Commit() { csv_.Commit(); }

 private:
  CsvWriter csv_;
};

class GnssErrorCsvWriter {
 public:
  explicit GnssErrorCsvWriter(std::string path);
  void Write(const GnssErrorTruth& errors);
  void Commit() { csv_.Commit(); }

 private:
  CsvWriter csv_;
};

// Throws InputError (file:line: column 'x': what) on any malformed content.
std::vector<GnssEpoch> ReadGnssCsv(const std::string& path);
std::vector<GnssErrorTruth> ReadGnssErrorCsv(const std::string& path);

}  // namespace adt::io
