// QP dumps: the first failing tick's QP to <out>/failed_qp.json (re-solve it with `mrqp qp`),
// and, with --dump-qp T, the QP of the tick at time T.

#include <fmt/format.h>

#include <cmath>

#include "mrqp/qp/qp_file.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

class QpDumps final : public RunObserver {
 public:
  void afterSolve(Run& run) override {
    const RunOptions& o = run.options();
    if (o.out.empty()) return;
    if (!run.solved() && !dumpedFailure_ && o.dumpQpOnFailure) {
      dumpedFailure_ = true;
      write(run, o.out / "failed_qp.json",
            fmt::format("{}: failing tick at t = {:.3f} s", run.scenario().name(), run.time()));
    }
    if (o.dumpQpAt && std::abs(run.time() - *o.dumpQpAt) < 0.5 * run.dt())
      write(run, o.out / fmt::format("qp_{:.3f}s.json", run.time()),
            fmt::format("{}: tick at t = {:.3f} s", run.scenario().name(), run.time()));
  }

 private:
  static void write(Run& run, const std::filesystem::path& file, const std::string& title) {
    const QpAssembler& a = run.qp().assembler();
    writeQpFile(file, QpFile{a.problem(), a.description(), run.qp().solution(), title});
  }

  bool dumpedFailure_ = false;
};

}  // namespace

std::unique_ptr<RunObserver> makeQpDumps() {
  return std::make_unique<QpDumps>();
}

}  // namespace mrqp::observers
