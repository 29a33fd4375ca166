#include "bench/run_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <xxhash.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "bench/eval/json.h"
#include "core/csv.h"
#include "core/error.h"

namespace adt::bench {

namespace fs = std::filesystem;

bool IsSafePathName(std::string_view name, std::string* why) {
  if (name.empty() || name.size() > 100) {
    *why = "must have 1 to 100 characters";
    return false;
  }
  if (name.front() == '.' || name.front() == '-') {
    *why = "must not start with '.' or '-'";
    return false;
  }
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-' || c == '+';
    if (!ok) {
      *why = "may use only letters, digits and . _ - + (it names files and columns)";
      return false;
    }
  }
  return true;
}

namespace {

bool SafeRelativeName(const std::string& name) {
  const fs::path p(name);
  if (p.is_absolute() || name.empty()) return false;
  std::string why;
  for (const auto& part : p) {
    if (!IsSafePathName(part.string(), &why)) return false;
  }
  return true;
}

}  // namespace

namespace {

int OpenLockFile(const std::string& dir) {
  const std::string path = (fs::path(dir) / kLockFile).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError("cannot lock output directory '" + dir + "': " + std::strerror(errno));
  return fd;
}

int ReadHolderPid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  return n > 0 ? std::atoi(buf) : 0;
}

void WriteHolderPid(int fd) {
  const std::string pid = std::to_string(::getpid()) + "\n";
  // For messages only: a failure here does not weaken the lock.
  if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, pid.data(), pid.size(), 0);
}

}  // namespace

RunDirLock::RunDirLock(const std::string& dir, Wait wait) {
  const int fd = OpenLockFile(dir);
  if (::flock(fd, LOCK_EX | (wait == Wait::kNo ? LOCK_NB : 0)) != 0) {
    const int holder = ReadHolderPid(fd);
    ::close(fd);
    throw RunError("output directory '" + dir + "' is being written by another adtbench process" +
                   (holder > 0 ? " (pid " + std::to_string(holder) + ")" : std::string()) +
                   "; wait for it or use another directory");
  }
  fd_ = fd;
  WriteHolderPid(fd_);
}

bool RunDirLock::TryAcquire(const std::string& dir, RunDirLock* lock, int* holder_pid) {
  const int fd = OpenLockFile(dir);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (holder_pid != nullptr) *holder_pid = ReadHolderPid(fd);
    ::close(fd);
    return false;
  }
  *lock = RunDirLock();
  lock->fd_ = fd;
  WriteHolderPid(fd);
  return true;
}

RunDirLock::~RunDirLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last reference releases the lock
}

RunDirLock::RunDirLock(RunDirLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

RunDirLock& RunDirLock::operator=(RunDirLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void RunDirLock::CloseInChild() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool IsBenchDirectory(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return true;  // not ours to judge: creating it fails with a RunError
  if (fs::is_empty(dir, ec)) return true;
  if (fs::exists(fs::path(dir) / kLockFile, ec)) return true;
  // Runs written before the lock file existed: a run.json with the bench's scenario hash.
  const fs::path marker = fs::path(dir) / "run.json";
  if (!fs::is_regular_file(marker, ec)) return false;
  try {
    const nlohmann::json j = eval::ReadJsonFile(marker.string());
    return j.is_object() && j.contains("scenario_hash");
  } catch (const std::exception&) {
    return false;
  }
}

namespace {

std::string Hex(XXH128_hash_t h) {
  char buf[33];
  std::snprintf(buf, sizeof(buf), "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                static_cast<unsigned long long>(h.low64));
  return buf;
}

struct XxhState {
  XXH3_state_t* state = XXH3_createState();
  ~XxhState() { XXH3_freeState(state); }
};

}  // namespace

std::string ContentHash(std::string_view bytes) { return Hex(XXH3_128bits(bytes.data(), bytes.size())); }

FileDigest DigestFile(const std::string& dir, const std::string& name) {
  const std::string path = (fs::path(dir) / name).string();
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw RunError("cannot read '" + path + "': " + std::strerror(errno));
  XxhState xxh;
  if (xxh.state == nullptr || XXH3_128bits_reset(xxh.state) != XXH_OK) {
    std::fclose(f);
    throw RunError("cannot hash '" + path + "': out of memory");
  }
  std::vector<char> buf(1 << 16);
  FileDigest d;
  d.name = name;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) {
    XXH3_128bits_update(xxh.state, buf.data(), n);
    d.bytes += n;
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw RunError("cannot read '" + path + "'");
  d.checksum = Hex(XXH3_128bits_digest(xxh.state));
  return d;
}

void RemoveNamedFiles(const std::string& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  for (const auto& name : names) {
    if (!SafeRelativeName(name)) continue;
    const fs::path file = fs::path(dir) / name;
    fs::remove(file, ec);
    const std::string stem = file.filename().string() + ".";
    for (fs::directory_iterator it(file.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
      const std::string entry = it->path().filename().string();
      if (entry.size() > stem.size() + 3 && entry.rfind(stem, 0) == 0 && entry.substr(entry.size() - 4) == ".tmp") {
        std::error_code ignored;
        fs::remove(it->path(), ignored);
      }
    }
  }
}

std::string RunManifestJson(const RunManifest& m) {
  eval::Json j;
  j["status"] = m.status;
  j["scenario"] = m.scenario;
  j["scenario_hash"] = m.scenario_hash;
  j["seed"] = m.seed;
  j["epochs"] = m.epochs;
  j["simulated_sec"] = m.simulated_sec;
  if (!m.sweep_manifest_hash.empty()) j["sweep_manifest_hash"] = m.sweep_manifest_hash;
  eval::Json files = eval::Json::array();
  for (const auto& f : m.files) {
    files.push_back({{"name", f.name}, {"bytes", f.bytes}, {"xxh3_128", f.checksum}});
  }
  j["files"] = std::move(files);
  // One file per line (inline from depth 2): a long list of figures stays readable and diffable.
  return eval::JsonText(j, /*inline_depth=*/2);
}

bool ReadRunManifest(const std::string& dir, RunManifest* m, std::string* why) {
  const fs::path path = fs::path(dir) / "run.json";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    *why = "no run.json";
    return false;
  }
  try {
    const nlohmann::json j = eval::ReadJsonFile(path.string());
    m->status = j.at("status").get<std::string>();
    m->scenario = j.at("scenario").get<std::string>();
    m->scenario_hash = j.at("scenario_hash").get<std::string>();
    m->seed = j.at("seed").get<std::uint64_t>();
    m->epochs = j.value("epochs", std::uint64_t{0});
    m->simulated_sec = j.value("simulated_sec", 0.0);
    m->sweep_manifest_hash = j.value("sweep_manifest_hash", std::string());
    m->files.clear();
    for (const auto& f : j.at("files")) {
      FileDigest d;
      d.name = f.at("name").get<std::string>();
      d.bytes = f.at("bytes").get<std::uint64_t>();
      d.checksum = f.at("xxh3_128").get<std::string>();
      if (!SafeRelativeName(d.name)) {
        *why = "run.json lists an unsafe file name '" + d.name + "'";
        return false;
      }
      m->files.push_back(std::move(d));
    }
  } catch (const std::exception& e) {
    // nlohmann's parse/type errors and an unreadable file: all mean "not a manifest we wrote".
    *why = std::string("run.json is not a bench run manifest (") + e.what() + ")";
    return false;
  }
  return true;
}

bool VerifyRunManifest(const std::string& dir, RunManifest* m, std::string* why) {
  if (!ReadRunManifest(dir, m, why)) return false;
  if (m->status != "complete") {
    *why = "run.json status is '" + m->status + "'";
    return false;
  }
  for (const auto& expected : m->files) {
    std::error_code ec;
    if (!fs::is_regular_file(fs::path(dir) / expected.name, ec)) {
      *why = expected.name + " is missing";
      return false;
    }
    FileDigest actual;
    try {
      actual = DigestFile(dir, expected.name);
    } catch (const RunError& e) {
      *why = e.what();
      return false;
    }
    if (actual.bytes != expected.bytes) {
      *why = expected.name + " has " + std::to_string(actual.bytes) + " bytes, run.json says " +
             std::to_string(expected.bytes);
      return false;
    }
    if (actual.checksum != expected.checksum) {
      *why = expected.name + " does not match its checksum in run.json";
      return false;
    }
  }
  return true;
}

}  // namespace adt::bench
