#include "processes.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "mrqp/error.hpp"

namespace fs = std::filesystem;

namespace mrqp::app {
namespace {

// What the parent has buffered is written now: a child reopening its streams would write it
// again.
void flushAll() {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
}

std::vector<char*> argvOf(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

}  // namespace

int runProcess(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv = argvOf(args);
  flushAll();
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    if (quiet) {
      if (FILE* f = std::freopen("/dev/null", "w", stderr)) (void)f;
      if (FILE* f = std::freopen("/dev/null", "w", stdout)) (void)f;
    }
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

pid_t startProcess(const std::vector<std::string>& args, const fs::path& output) {
  std::vector<char*> argv = argvOf(args);
  flushAll();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int fd = open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  execvp(argv[0], argv.data());
  _exit(127);
}

std::string describeStatus(int status) {
  if (WIFSIGNALED(status))
    return fmt::format("signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("exit {}", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

std::string findPython(const std::string& command) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("MRQP_PYTHON"); env && *env) candidates.emplace_back(env);
  candidates.emplace_back("python3");
  candidates.emplace_back("/usr/bin/python3");
  std::string tried;
  for (const auto& py : candidates) {
    const int rc = runProcess({py, "-c", "import matplotlib"}, true);
    if (rc == 0) return py;
    tried += fmt::format("{}{} ({})", tried.empty() ? "" : ", ", py,
                         rc == 127 ? "not found" : "no matplotlib");
  }
  throw Error(
      fmt::format("{} needs python3 with matplotlib (Debian: apt-get install "
                  "python3-matplotlib, which scripts/deps installs); tried {}",
                  command, tried));
}

fs::path findScript(const std::string& name, const char* envVar) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv(envVar); env && *env) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / "share/mrqp" / name);  // installed
    candidates.push_back(exe.parent_path().parent_path().parent_path() / "scripts" /
                         name);  // build/x/bin
  }
  candidates.push_back(fs::path(MRQP_SCRIPTS_DIR) / name);
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return c;
  std::string tried;
  for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
  throw Error(fmt::format("cannot find {} (set {}); looked at {}", name, envVar, tried));
}

}  // namespace mrqp::app
