#include "sim/gnss_obs/rtklib_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <sstream>

#include "core/error.h"

namespace adt::gnss_obs {

namespace fs = std::filesystem;

std::string RtklibOptionsText(const ObservationOptions& o, RtklibMode mode) {
  const RtklibOptions& r = o.rtklib;
  std::ostringstream s;
  s.setf(std::ios::fixed);
  auto opt = [&](const char* key, const std::string& value) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%-19s=", key);
    s << buf << value << "\n";
  };
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6g", v);
    return std::string(buf);
  };
  s << "# rnx2rtkp options written by adtbench (RTKLIB 2.4.3 b34: enum values as numbers)\n";
  opt("pos1-posmode", std::to_string(static_cast<int>(mode)));  // 0 single, 4 moving base
  opt("pos1-frequency", o.dual_frequency ? "2" : "1");         // 1 L1, 2 L1+L2 (Galileo E1+E5b)
  opt("pos1-soltype", "0");                                    // forward
  opt("pos1-elmask", num(r.elevation_mask_deg));
  opt("pos1-snrmask_r", "0");
  opt("pos1-snrmask_b", "0");
  opt("pos1-dynamics", "0");
  opt("pos1-tidecorr", "0");
  opt("pos1-ionoopt", "1");  // broadcast
  opt("pos1-tropopt", "1");  // Saastamoinen
  opt("pos1-sateph", "0");   // broadcast
  opt("pos1-posopt1", "0");
  opt("pos1-posopt2", "0");
  opt("pos1-posopt3", "0");
  opt("pos1-posopt4", "0");
  opt("pos1-posopt5", "0");
  opt("pos1-exclsats", "");
  opt("pos1-navsys", std::to_string((o.gps ? 1 : 0) | (o.galileo ? 8 : 0)));
  opt("pos2-armode", std::to_string(static_cast<int>(r.ar_mode)));
  opt("pos2-gloarmode", "0");
  opt("pos2-bdsarmode", "0");
  opt("pos2-arthres", num(r.ratio_threshold));
  opt("pos2-arlockcnt", std::to_string(r.min_lock_to_fix));
  opt("pos2-arelmask", "0");
  opt("pos2-arminfix", "10");
  opt("pos2-elmaskhold", "0");
  opt("pos2-aroutcnt", "5");
  opt("pos2-maxage", num(r.max_age_sec));
  opt("pos2-syncsol", "0");
  opt("pos2-slipthres", num(r.slip_threshold_m));
  opt("pos2-rejionno", "30");
  opt("pos2-rejgdop", "30");
  opt("pos2-niter", "1");
  opt("pos2-baselen", "0");
  opt("pos2-basesig", "0");
  opt("out-solformat", mode == RtklibMode::kMovingBase ? "2" : "1");  // 2 enu, 1 xyz
  opt("out-outhead", "1");
  opt("out-outopt", "1");
  opt("out-timesys", "0");   // GPST
  opt("out-timeform", "0");  // week + time of week
  opt("out-timendec", "3");
  opt("out-degform", "0");
  opt("out-fieldsep", "");
  opt("out-height", "0");
  opt("out-geoid", "0");
  opt("out-solstatic", "0");
  opt("out-nmeaintv1", "0");
  opt("out-nmeaintv2", "0");
  opt("out-outstat", "0");
  opt("stats-eratio1", num(r.code_error_ratio));
  opt("stats-eratio2", num(r.code_error_ratio));
  opt("stats-errphase", num(r.phase_sigma_m));
  opt("stats-errphaseel", num(r.phase_sigma_m));
  opt("stats-errphasebl", "0");
  opt("stats-errdoppler", "1");
  opt("stats-stdbias", "30");
  opt("stats-stdiono", "0.03");
  opt("stats-stdtrop", "0.3");
  opt("stats-prnaccelh", "10");
  opt("stats-prnaccelv", "10");
  opt("stats-prnbias", "0.0001");
  opt("stats-prniono", "0.001");
  opt("stats-prntrop", "0.0001");
  opt("stats-clkstab", "5e-12");
  opt("ant1-postype", "0");
  opt("ant2-postype", "0");
  opt("misc-timeinterp", "0");
  opt("misc-sbasatsel", "0");
  return s.str();
}

std::string FindProgram(const std::string& program) {
  auto executable = [](const fs::path& p) { return ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p); };
  if (program.find('/') != std::string::npos) {
    if (executable(program)) return program;
  } else if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    std::size_t start = 0;
    while (start <= dirs.size()) {
      const std::size_t colon = dirs.find(':', start);
      const std::string d = dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
      if (!d.empty() && executable(fs::path(d) / program)) return (fs::path(d) / program).string();
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  throw RunError("RTKLIB's '" + program + "' was not found (install the Debian package 'rtklib', e.g. tools/bootstrap.sh, or set observation.rtklib.program)");
}

namespace {

// A child process that is killed and reaped if it is still running when the owner goes away.
class ChildProcess {
 public:
  ChildProcess(const std::string& program, const std::vector<std::string>& args, const std::string& dir,
               const std::string& log_path) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0) throw RunError(std::string("cannot start '") + program + "': " + std::strerror(errno));
    if (pid_ == 0) {
      if (::chdir(dir.c_str()) != 0) ::_exit(126);
      const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, STDOUT_FILENO);
        ::dup2(fd, STDERR_FILENO);
        ::close(fd);
      }
      ::execv(program.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  // Waits for the child; returns its exit code (128 + signal when killed by one).
  int Wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0) {
      if (errno != EINTR) {
        pid_ = -1;
        return -1;
      }
    }
    pid_ = -1;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return -1;
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace

void RunRnx2rtkp(const std::string& program_path, const std::string& dir, const std::string& options_file,
                 const std::string& nav_file, const std::vector<RtklibJob>& jobs, int max_parallel) {
  struct Running {
    const RtklibJob* job;
    std::unique_ptr<ChildProcess> child;
  };
  std::deque<Running> running;
  auto finish_oldest = [&]() {
    Running r = std::move(running.front());
    running.pop_front();
    const int code = r.child->Wait();
    const std::string log = (fs::path(dir) / r.job->log_file).string();
    if (code == 127 || code == 126) {
      throw RunError("cannot execute '" + program_path + "' for " + r.job->label + " (see " + log + ")");
    }
    if (code != 0) {
      throw RunError("rnx2rtkp failed on " + r.job->label + " (exit " + std::to_string(code) + "; see " + log + ")");
    }
    const fs::path pos = fs::path(dir) / r.job->pos_file;
    std::error_code ec;
    if (!fs::exists(pos, ec) || fs::file_size(pos, ec) == 0) {
      throw RunError("rnx2rtkp wrote no solution for " + r.job->label + " (" + pos.string() + "; see " + log + ")");
    }
  };
  for (const RtklibJob& job : jobs) {
    while (static_cast<int>(running.size()) >= std::max(1, max_parallel)) finish_oldest();
    std::error_code ec;
    fs::remove(fs::path(dir) / job.pos_file, ec);
    std::vector<std::string> args = {"-k", options_file, "-o", job.pos_file, job.rover_obs};
    if (!job.base_obs.empty()) args.push_back(job.base_obs);
    args.push_back(nav_file);
    running.push_back({&job, std::make_unique<ChildProcess>(program_path, args, dir, (fs::path(dir) / job.log_file).string())});
  }
  while (!running.empty()) finish_oldest();
}

}  // namespace adt::gnss_obs
