// Ownership and integrity of the directories the bench writes.
//
//  - One writer per run directory: RunDirLock holds an advisory lock (flock) on `<dir>/.adtbench.lock`
//    for its lifetime. The lock belongs to the open file, so a forked child inherits it and the
//    kernel releases it when the last holder exits, kill -9 included: a lock is never stale.
//  - A directory is the bench's if it is empty, or holds the lock file or a run.json the bench
//    wrote. Anything else is refused (unless forced), so `--out` never deletes or overwrites files
//    a user put there.
//  - run.json (the run manifest) lists every output it vouches for with size and checksum (XXH3
//    128-bit from Debian's libxxhash: integrity against truncation, NUL-filled or half-written
//    files, not against tampering; ~50x faster than SHA-256, so a run's throughput is unchanged);
//    VerifyRunManifest re-reads them, so a file changed, truncated or NUL-filled after the run is
//    noticed by resume and merge.
//
//   PrepareOutputDirectory(dir);             // create or check ownership (bench/pipeline.h)
//   RunDirLock lock(dir);                    // throws RunError if another process writes there
//   ... write outputs ...
//   std::string why;
//   if (!VerifyRunManifest(dir, &manifest, &why)) ...
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace adt::bench {

inline constexpr const char* kLockFile = ".adtbench.lock";

// True if `name` can be one component of a path on every platform: 1..100 characters from
// [A-Za-z0-9._+-], not starting with '.' or '-'. Otherwise false with *why.
bool IsSafePathName(std::string_view name, std::string* why);

class RunDirLock {
 public:
  enum class Wait { kNo, kYes };
  // Locks `dir` (which must exist). kNo: throws RunError naming the holder's pid if the directory
  // is locked; kYes: blocks until it is free.
  explicit RunDirLock(const std::string& dir, Wait wait = Wait::kNo);
  // Non-throwing try: false (and *holder_pid, 0 if unknown) when another process holds it.
  static bool TryAcquire(const std::string& dir, RunDirLock* lock, int* holder_pid);
  RunDirLock() = default;
  ~RunDirLock();
  RunDirLock(RunDirLock&& other) noexcept;
  RunDirLock& operator=(RunDirLock&& other) noexcept;
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

  bool held() const { return fd_ >= 0; }
  // In a forked child: drops this process's reference without unlocking (the lock stays with the
  // other holders). Never flock(LOCK_UN) here: that would release it for the parent too.
  void CloseInChild();

 private:
  int fd_ = -1;
};

// True if `dir` is empty, missing, or written by the bench (lock file or a bench run.json).
bool IsBenchDirectory(const std::string& dir);

// Removes `<dir>/<name>` for each name and its temporaries (`<name>.tmp`, `<name>.<pid>-<n>.tmp`);
// nothing else. Names must be safe relative paths (checked: others are skipped).
void RemoveNamedFiles(const std::string& dir, const std::vector<std::string>& names);

struct FileDigest {
  std::string name;  // relative to the run directory ("truth.csv", "plots/errors.png")
  std::uint64_t bytes = 0;
  std::string checksum;  // XXH3-128, 32 lowercase hex digits
};

// Checksum and size of a file; throws RunError if it cannot be read.
FileDigest DigestFile(const std::string& dir, const std::string& name);
// The same checksum of a text (sweep manifests, base scenarios).
std::string ContentHash(std::string_view bytes);

struct RunManifest {
  std::string status;  // "complete"
  std::string scenario;
  std::string scenario_hash;
  std::string sweep_manifest_hash;  // ContentHash of the sweep manifest; empty outside sweeps
  std::uint64_t seed = 0;
  std::uint64_t epochs = 0;
  double simulated_sec = 0.0;
  std::vector<FileDigest> files;
};

// run.json text (one writer: nlohmann-json, keys in the order above).
std::string RunManifestJson(const RunManifest& manifest);

// Reads `<dir>/run.json` (nlohmann-json). False with *why if it is missing, not JSON, or lacks a
// field; names listed must be safe relative paths (no "..", no absolute paths).
bool ReadRunManifest(const std::string& dir, RunManifest* manifest, std::string* why);
// ReadRunManifest, status "complete", and every listed file present with its size and checksum.
bool VerifyRunManifest(const std::string& dir, RunManifest* manifest, std::string* why);

}  // namespace adt::bench
