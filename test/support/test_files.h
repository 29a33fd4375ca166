// File helpers shared by the tests: a fresh scratch directory and whole-file reads. Tests write
// only below the GoogleTest temporary directory.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace adt::test {

// This process's own root below the GoogleTest temporary directory, `adtbench_test.<pid>`: two
// test processes at once (two checkouts, a CI run beside a developer's) never share a scratch
// directory, nor delete each other's. Removed when the process that made it exits (a forked child
// that exits does not remove it).
inline const std::filesystem::path& ProcessTempRoot() {
  struct Root {
    std::filesystem::path path;
    pid_t owner;
    Root()
        : path(std::filesystem::path(::testing::TempDir()) / ("adtbench_test." + std::to_string(::getpid()))),
          owner(::getpid()) {
      std::filesystem::remove_all(path);  // a crashed process of the same pid left it
      std::filesystem::create_directories(path);
    }
    ~Root() {
      if (::getpid() != owner) return;
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}

// An empty directory `<ProcessTempRoot()>/<name>`, removed first if this process made it before.
inline std::string FreshTempDir(const std::string& name) {
  const std::filesystem::path dir = ProcessTempRoot() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// The whole file as bytes ("" if it cannot be read).
inline std::string ReadFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace adt::test
