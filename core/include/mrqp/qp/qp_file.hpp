#pragma once
/// @file
/// Saving and loading assembled QPs in a documented, tool-neutral JSON format
/// (docs/solvers.md, "QP files"), so a failing tick can be inspected and re-solved elsewhere.

#include <filesystem>
#include <optional>

#include "mrqp/qp/assembler.hpp"
#include "mrqp/qp/qp_problem.hpp"

namespace mrqp {

/// Contents of a QP file.
struct QpFile {
  QpProblem problem;
  QpDescription description;           ///< Names; filled with defaults when absent.
  std::optional<QpSolution> solution;  ///< The solution that came with it, if any.
  std::string comment;                 ///< Free text (scenario, time of the tick).
};

/// Writes `file` as JSON with full double precision; infinite sides are "inf" / "-inf".
void writeQpFile(const std::filesystem::path& path, const QpFile& file);
/// Reads a QP file; throws DataError naming the file and the offending field.
QpFile readQpFile(const std::filesystem::path& path);

}  // namespace mrqp
