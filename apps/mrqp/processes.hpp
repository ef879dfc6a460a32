#pragma once
// Child processes of the `mrqp` command: running a helper script (matplotlib plots) or a run
// of its own (sweeps), and finding the python3 and the scripts they need.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace mrqp::app {

/// Runs `args` (argv[0] looked up on PATH) and waits; its exit status, 127 when it cannot be
/// started, 128 + the signal when one ended it. `quiet`: its output goes to /dev/null.
int runProcess(const std::vector<std::string>& args, bool quiet);
/// Starts `args` with its standard output and error written to `output`; its pid, or -1.
pid_t startProcess(const std::vector<std::string>& args, const std::filesystem::path& output);
/// What a waitpid status says: "exit 2", "signal 11 (Segmentation fault)".
std::string describeStatus(int status);

/// A python3 that can import matplotlib: MRQP_PYTHON, python3 on PATH, then the system's
/// (a pyenv or venv python3 first on PATH often lacks Debian's python3-matplotlib). Throws
/// Error saying what `command` needs and what was tried.
std::string findPython(const std::string& command);
/// The helper script `name` (e.g. plot_signals.py): `$<envVar>`, the install's share/mrqp,
/// the source tree's scripts/ (for a build-tree binary). Throws Error listing where it looked.
std::filesystem::path findScript(const std::string& name, const char* envVar);

}  // namespace mrqp::app
