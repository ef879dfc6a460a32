#pragma once
// Line plots as inline SVG for the reports: signals over time with gaps (NaN), shaded phases,
// labelled event lines and a limit line — drawn by mrqp itself, so that report.html needs
// neither Python nor the network.

#include <optional>
#include <string>
#include <vector>

namespace mrqp::report {

/// One line: y over x; NaN values break it (a contact that does not exist then).
struct PlotLine {
  std::string label;
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  std::string color;
  bool dashed = false;
  double scale = 1;  ///< Multiplies y (m -> mm).
};

/// A shaded span of x (an FSM phase) with its label.
struct PlotBand {
  double x0 = 0, x1 = 0;
  std::string label;
};

/// A labelled vertical line (a contact event).
struct PlotMarker {
  double x = 0;
  std::string label;
};

/// What to draw.
struct PlotSpec {
  std::string id;     ///< The <svg> element's id.
  std::string title;  ///< Drawn in the panel.
  std::string xLabel = "time (s)", yLabel;
  std::vector<PlotLine> lines;
  std::vector<PlotBand> bands;
  std::vector<PlotMarker> markers;
  std::optional<double> limit;  ///< A horizontal dashed red line (a torque limit).
  std::string limitLabel;
  int width = 960, height = 300;
};

/// A distinct colour for line `i` (a 10-colour cycle).
std::string lineColor(std::size_t i);
/// The plot as one <svg> element (with the legend below the axes).
std::string svgPlot(const PlotSpec& spec);

}  // namespace mrqp::report
