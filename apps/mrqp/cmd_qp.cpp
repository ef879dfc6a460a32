// `mrqp qp FILE`: re-solves a QP file written by a run (--dump-qp, or failed_qp.json) with
// any solver plugin, to debug a failing tick outside the run.

#include <fmt/format.h>

#include <iostream>

#include "command.hpp"
#include "mrqp/config/config.hpp"
#include "mrqp/plugin/registry.hpp"
#include "mrqp/qp/qp_file.hpp"
#include "mrqp/qp/qp_solver.hpp"

namespace mrqp::app {
namespace {

struct QpOptions {
  std::string file;
  std::string solver = "dense-active-set";
  std::vector<std::string> paths;
};

int run(const QpOptions& o) {
  const QpFile f = readQpFile(o.file);
  PluginRegistry registry;
  for (const auto& p : o.paths) registry.addSearchPath(p);
  registry.loadAll();
  std::unique_ptr<QpSolver> solver =
      registry.createSolver(ConfigNode::loadString("type: " + o.solver + "\n", "--solver"));
  const QpProblem& qp = f.problem;
  std::cout << fmt::format("{}: {}\n  {} variables, {} equalities, {} inequalities; solver {}\n",
                           o.file, f.comment, qp.H.rows(), qp.A.rows(), qp.C.rows(),
                           solver->typeName());
  QpSolution sol;
  solver->solve(qp, sol);
  std::cout << fmt::format("  status {}, {} iterations, objective {:.9g}\n", toString(sol.status),
                           sol.iterations, sol.objective);
  if (sol.status == QpStatus::Optimal) {
    const KktResiduals r = kktResiduals(qp, sol);
    std::cout << fmt::format(
        "  KKT residuals: stationarity {:.1e}, equality {:.1e}, inequality {:.1e}, dual sign "
        "{:.1e}, "
        "complementarity {:.1e}\n",
        r.stationarity, r.primalEquality, r.primalInequality, r.dualSign, r.complementarity);
    if (f.solution && f.solution->x.size() == sol.x.size())
      std::cout << fmt::format("  distance to the file's solution: {:.3e}\n",
                               (f.solution->x - sol.x).lpNorm<Eigen::Infinity>());
    return kExitSuccess;
  }
  if (!sol.conflict.empty()) {
    std::cout << "  rows that cannot hold together:\n";
    for (const QpRowRef& row : sol.conflict)
      std::cout << "    " << f.description.describe(row) << "\n";
  }
  return kExitFailure;
}

void addQpCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<QpOptions>();
  CLI::App* cmd = app.add_subcommand(
      "qp", "Re-solve a QP file (a run's failed_qp.json or --dump-qp) with a chosen solver");
  cmd->add_option("file", o->file, "QP file (format: docs/solvers.md, section QP files)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--solver", o->solver, "Solver type (see mrqp plugins)")->capture_default_str();
  cmd->add_option("--plugin-path", o->paths, "Extra folder to search (repeatable)");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(80, addQpCommand);

}  // namespace mrqp::app
