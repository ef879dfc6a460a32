#pragma once
/// @file
/// HTML reports, single self-contained files (no network): one per run
/// (report.html: outcome and reason, the FSM timeline, the video, the snapshots, plots of
/// torques, contact forces and objects planned against sensed, the support margin and the
/// tracking errors, and the summary's tables) and one per sweep (the success map over the
/// swept keys, linking each run's report). A small script reports media that do not load on
/// the browser's console. docs/reports.md.

#include <filesystem>
#include <string>
#include <vector>

#include "mrqp/run/summary.hpp"
#include "mrqp/run/sweep.hpp"

namespace mrqp {

/// Writes the report of a run to `file`; the snapshots and the video named in `summary` are
/// embedded (a video over 64 MB is linked instead). Throws DataError when it cannot write.
void writeRunReport(const std::filesystem::path& file, const RunSummary& summary);

/// What a sweep's report shows.
struct SweepReport {
  std::string config;
  std::vector<std::string> keys, figures;
  std::vector<SweepRow> rows;
  /// Each run's folder relative to the report (its report.html is linked when it exists).
  std::vector<std::filesystem::path> runDirs;
  std::filesystem::path plot;  ///< sweep.png to embed, when it exists.
};
/// Writes the sweep's report to `file`: a success map (one key: a row of cells; two: a grid;
/// otherwise one cell per run), the table of runs with links, and sweep.png.
void writeSweepReport(const std::filesystem::path& file, const SweepReport& report);

}  // namespace mrqp
