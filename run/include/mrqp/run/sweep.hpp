#pragma once
/// @file
/// Sweeps: many runs of one scenario over a grid of `--set` values and/or random draws in
/// ranges, each its own process (`mrqp sweep`, docs/sweeps.md). This is the plan — which run
/// gets which overrides, which shard runs which — and the table of their outcomes.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace mrqp {

/// What to sweep.
struct SweepSpec {
  /// `KEY=V1,V2,...`: every combination of the grids' values.
  std::vector<std::string> grids;
  /// `KEY=LO:HI`: uniform draws, `random` of them for each grid combination.
  std::vector<std::string> ranges;
  int random = 0;
  unsigned long seed = 1;
};

/// One run of a sweep: its index (0.., over the whole sweep) and its overrides.
struct SweepRun {
  int index = 0;
  std::vector<std::pair<std::string, std::string>> values;  ///< key, YAML value
};

/// The swept keys, in order (grids first), and every run. Throws Error naming the bad
/// `--grid` or `--range` (no '=', no values, LO > HI, a key swept twice, random without ranges).
struct SweepPlan {
  std::vector<std::string> keys;
  std::vector<SweepRun> runs;
};
SweepPlan planSweep(const SweepSpec& spec);

/// `K/N` (0 <= K < N) as (K, N); throws Error otherwise.
std::pair<int, int> parseShard(const std::string& text);
/// The runs of shard K of N: those whose index is K modulo N (disjoint, their union is all).
std::vector<SweepRun> shardOf(const std::vector<SweepRun>& runs, int k, int n);

/// One row of the table: a run's overrides and what its summary.json says.
struct SweepRow {
  SweepRun run;
  std::string outcome;  ///< "success", "failure" (the scenario failed), "error" (no summary).
  std::string reason;
  std::vector<std::string> figures;  ///< The table's figure columns, "" when absent.
};

/// The figure columns every table has (from summary.json), then `extra` dotted paths into it
/// (e.g. "free_excursion_x.RightFoot.min_x_m", "goals.0.value").
std::vector<std::string> sweepFigureColumns(const std::vector<std::string>& extra);
/// The row of `run` from its folder (summary.json; `exitText` describes the process's end
/// when there is none).
SweepRow readSweepRow(const SweepRun& run, const std::filesystem::path& dir,
                      const std::vector<std::string>& figures, const std::string& exitText);

/// Writes the table as CSV: index, the keys, outcome, reason, the figures (quoted as needed).
void writeSweepCsv(const std::filesystem::path& file, const std::vector<std::string>& keys,
                   const std::vector<std::string>& figures, const std::vector<SweepRow>& rows);
/// Reads such a table back (the header gives keys and figures); throws DataError naming the
/// file and line of a malformed one.
std::vector<std::vector<std::string>> readCsv(const std::filesystem::path& file);
/// One CSV field, quoted when it holds a comma, a quote or a newline.
std::string csvField(const std::string& s);

}  // namespace mrqp
