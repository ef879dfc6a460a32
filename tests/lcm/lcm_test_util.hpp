#pragma once
// Helpers of the LCM tests: child processes, temporary folders, per-test multicast URLs and
// the multicast route.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace mrqp::testing {

/// A fresh folder under the system's temporary folder, removed at the end of the scope.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("mrqp-lcm-test-" + std::to_string(getpid()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    // MRQP_LCM_TEST_KEEP=1 keeps the files (logs, plots) for a look after the test.
    if (const char* keep = std::getenv("MRQP_LCM_TEST_KEEP"); keep && *keep) {
      std::fprintf(stderr, "kept %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// What a finished child process did.
struct ProcessResult {
  int status = -1;  ///< Exit status; -1 when killed by the timeout or a signal.
  std::string out, err;
};

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A child process started with fork + exec, its stdout and stderr going to files (and its
/// stdout readable line by line while it runs).
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
    outFile_ = dir_ / "stdout";
    errFile_ = dir_ / "stderr";
    // Everything the child needs is prepared before fork: other threads (an LCM receiver)
    // may hold the allocator's lock, so the child only makes system calls until exec.
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::vector<std::string> envStrings;
    // The given variables replace the inherited ones of the same name.
    auto overridden = [&](const std::string& kv) {
      for (const auto& o : env)
        if (kv.compare(0, o.find('=') + 1, o, 0, o.find('=') + 1) == 0) return true;
      return false;
    };
    for (char** e = environ; *e; ++e)
      if (!overridden(*e)) envStrings.emplace_back(*e);
    envStrings.insert(envStrings.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (const auto& kv : envStrings) envp.push_back(const_cast<char*>(kv.c_str()));
    envp.push_back(nullptr);
    const int err = open(errFile_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    int fds[2];
    if (err < 0 || pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      close(fds[0]);
      dup2(fds[1], STDOUT_FILENO);
      dup2(err, STDERR_FILENO);
      execvpe(argv[0], argv.data(), envp.data());
      _exit(127);
    }
    close(err);
    close(fds[1]);
    out_ = fds[0];
  }
  ~ChildProcess() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }

  /// The next stdout line, waiting up to `timeout` seconds.
  std::optional<std::string> readLine(double timeout) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    for (;;) {
      if (auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || !fill(static_cast<int>(left.count()))) return std::nullopt;
    }
  }

  /// Waits for the end (killing the child after `timeout` seconds) and collects its output.
  ProcessResult wait(double timeout) {
    ProcessResult r;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    int status = 0;
    for (;;) {
      fill(20);  // keep the pipe drained so that the child never blocks on it
      const pid_t w = waitpid(pid_, &status, WNOHANG);
      if (w == pid_) break;
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        reaped_ = true;
        r.out = buffer_;
        r.err = readFile(errFile_) + "\n[killed after the test's timeout]";
        return r;
      }
    }
    reaped_ = true;
    while (fill(0)) {
    }
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = buffer_;
    r.err = readFile(errFile_);
    return r;
  }

 private:
  bool fill(int timeoutMs) {
    if (out_ < 0) return false;
    pollfd p{out_, POLLIN, 0};
    if (poll(&p, 1, timeoutMs) <= 0) return false;
    char buf[4096];
    const ssize_t n = read(out_, buf, sizeof buf);
    if (n <= 0) return false;
    buffer_.append(buf, static_cast<std::size_t>(n));
    return true;
  }

  TempDir dir_;
  std::filesystem::path outFile_, errFile_;
  pid_t pid_ = -1;
  int out_ = -1;
  bool reaped_ = false;
  std::string buffer_;
};

/// Runs a command to its end (at most `timeout` seconds).
inline ProcessResult runCommand(const std::vector<std::string>& args, double timeout = 30,
                                const std::vector<std::string>& env = {}) {
  ChildProcess p(args, env);
  return p.wait(timeout);
}

/// A udpm URL no other test uses: its own group and port, ttl=0 (never leaves the host),
/// and a receive buffer large enough for a burst of telemetry.
inline std::string uniqueUdpmUrl(int salt) {
  const int id = static_cast<int>(getpid() % 4000) * 8 + salt;
  return "udpm://239.255." + std::to_string(100 + id % 100) + "." +
         std::to_string(1 + (id / 100) % 250) + ":" + std::to_string(30000 + id % 30000) +
         "?ttl=0&recv_buf_size=4194304";
}

/// Why UDP multicast cannot be tested here, or nullopt when it can. As root with no
/// multicast route it adds `224.0.0.0/4 dev lo` (the one route LCM on loopback needs) and
/// touches no other route; the route is left in place for the other tests.
inline std::optional<std::string> multicastUnavailable() {
  const std::string probe = "udpm://239.255.76.99:7699?ttl=0";
  if (lcm::LCM(probe).good()) return std::nullopt;
  if (geteuid() != 0)
    return std::string(
        "LCM cannot open UDP multicast (no multicast route) and the test is not root; run "
        "'sudo ip route add 224.0.0.0/4 dev lo' to enable it");
  const ProcessResult show = runCommand({"ip", "route", "show", "224.0.0.0/4"}, 10);
  if (show.status != 0)
    return std::string("no multicast route and the 'ip' command failed: ") + show.err;
  if (show.out.find("224.0.0.0/4") == std::string::npos) {
    const ProcessResult add = runCommand({"ip", "route", "add", "224.0.0.0/4", "dev", "lo"}, 10);
    if (add.status != 0)
      return std::string("no multicast route, and adding one failed: ") + add.err;
  }
  if (lcm::LCM(probe).good()) return std::nullopt;
  return std::string(
      "LCM still cannot open UDP multicast after adding the loopback multicast route");
}

}  // namespace mrqp::testing
