#include "svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "html.hpp"

namespace mrqp::report {
namespace {

constexpr double kLeft = 70, kRight = 16, kTop = 28, kBottom = 40, kLegendRow = 18;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // A range that shows something: a flat or empty signal gets a unit around it.
  void settle() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
  }
};

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `count` ticks.
double tickStep(double span, int count) {
  const double raw = span / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

struct Frame {
  Range x, y;
  double w = 0, h = 0;  // plot area
  double px(double v) const { return kLeft + (v - x.lo) / (x.hi - x.lo) * w; }
  double py(double v) const { return kTop + (y.hi - v) / (y.hi - y.lo) * h; }
};

Frame frameOf(const PlotSpec& spec) {
  Frame f;
  for (const PlotLine& l : spec.lines) {
    for (double v : *l.x) f.x.add(v);
    for (double v : *l.y) f.y.add(v * l.scale);
  }
  for (const PlotBand& b : spec.bands) f.x.add(b.x0), f.x.add(b.x1);
  if (spec.limit) f.y.add(*spec.limit);
  f.x.settle();
  f.y.settle();
  const double pad = 0.05 * (f.y.hi - f.y.lo);
  f.y.lo -= pad, f.y.hi += pad;
  f.w = spec.width - kLeft - kRight;
  f.h = spec.height - kTop - kBottom;
  return f;
}

std::string axes(const PlotSpec& spec, const Frame& f) {
  std::string s =
      fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="#ffffff" stroke="#8c959f"/>)",
                  kLeft, kTop, f.w, f.h);
  for (const auto& [range, vertical] : {std::pair{f.x, true}, std::pair{f.y, false}}) {
    const double step = tickStep(range.hi - range.lo, vertical ? 10 : 5);
    for (double v = std::ceil(range.lo / step) * step; v <= range.hi + 1e-9 * step; v += step) {
      const std::string text = fmt::format("{:g}", std::abs(v) < 1e-9 * step ? 0.0 : v);
      if (vertical)
        s += fmt::format(
            R"(<line x1="{0:.1f}" x2="{0:.1f}" y1="{1}" y2="{2}" stroke="#eaeef2"/>)"
            R"(<text x="{0:.1f}" y="{3}" font-size="11" text-anchor="middle">{4}</text>)",
            f.px(v), kTop, kTop + f.h, kTop + f.h + 14, text);
      else
        s += fmt::format(R"(<line x1="{0}" x2="{1}" y1="{2:.1f}" y2="{2:.1f}" stroke="#eaeef2"/>)"
                         R"(<text x="{3}" y="{4:.1f}" font-size="11" text-anchor="end">{5}</text>)",
                         kLeft, kLeft + f.w, f.py(v), kLeft - 5, f.py(v) + 4, text);
    }
  }
  s += fmt::format(R"(<text x="{}" y="{}" font-size="12" text-anchor="middle">{}</text>)",
                   kLeft + f.w / 2, kTop + f.h + 30, escape(spec.xLabel));
  s += fmt::format(
      R"~(<text transform="translate(14 {}) rotate(-90)" font-size="12" text-anchor="middle">{}</text>)~",
      kTop + f.h / 2, escape(spec.yLabel));
  s += fmt::format(R"(<text x="{}" y="18" font-size="14" font-weight="bold">{}</text>)", kLeft,
                   escape(spec.title));
  return s;
}

std::string bandsAndMarkers(const PlotSpec& spec, const Frame& f) {
  std::string s;
  for (std::size_t i = 0; i < spec.bands.size(); ++i) {
    const PlotBand& b = spec.bands[i];
    const double x0 = f.px(std::max(b.x0, f.x.lo)), x1 = f.px(std::min(b.x1, f.x.hi));
    s += fmt::format(
        R"(<rect x="{:.1f}" y="{}" width="{:.1f}" height="{}" fill="{}" opacity="0.10"><title>{}</title></rect>)",
        x0, kTop, std::max(0.5, x1 - x0), f.h, i % 2 ? "#8250df" : "#0969da", escape(b.label));
  }
  for (std::size_t i = 0; i < spec.markers.size(); ++i) {
    const PlotMarker& m = spec.markers[i];
    if (m.x < f.x.lo || m.x > f.x.hi) continue;
    // Labels alternate between two heights so that the numbers of close events stay apart.
    s += fmt::format(
        R"(<line x1="{0:.1f}" x2="{0:.1f}" y1="{1}" y2="{2}" stroke="#57606a" stroke-dasharray="4 3"/>)"
        R"(<text x="{3:.1f}" y="{4}" font-size="10" fill="#57606a">{5}</text>)",
        f.px(m.x), kTop, kTop + f.h, f.px(m.x) + 2, kTop + 10 + 10 * static_cast<double>(i % 2),
        escape(m.label));
  }
  if (spec.limit)
    s += fmt::format(
        R"(<line x1="{0}" x2="{1}" y1="{2:.1f}" y2="{2:.1f}" stroke="#cf222e" stroke-width="1.5" stroke-dasharray="6 4"/>)"
        R"(<text x="{3}" y="{4:.1f}" font-size="11" fill="#cf222e" text-anchor="end">{5}</text>)",
        kLeft, kLeft + f.w, f.py(*spec.limit), kLeft + f.w - 4, f.py(*spec.limit) - 4,
        escape(spec.limitLabel));
  return s;
}

// The line as polylines between its NaN gaps.
std::string line(const PlotLine& l, const Frame& f) {
  std::string s, points;
  const auto flush = [&] {
    if (!points.empty())
      s += fmt::format(R"(<polyline fill="none" stroke="{}" stroke-width="1.6"{} points="{}"/>)",
                       l.color, l.dashed ? R"( stroke-dasharray="5 3")" : "", points);
    points.clear();
  };
  const std::size_t n = std::min(l.x->size(), l.y->size());
  for (std::size_t i = 0; i < n; ++i) {
    const double x = (*l.x)[i], y = (*l.y)[i] * l.scale;
    if (!std::isfinite(x) || !std::isfinite(y)) {
      flush();
      continue;
    }
    points += fmt::format("{:.1f},{:.1f} ", f.px(x), f.py(std::clamp(y, f.y.lo, f.y.hi)));
  }
  flush();
  return s;
}

// Room for a legend entry: its stroke and its label at about 7.5 px per character of an
// 11 px sans-serif (upper case is wider than lower case; err wide).
double legendWidth(const PlotLine& l) {
  return 40 + 7.5 * static_cast<double>(l.label.size());
}

std::string legend(const PlotSpec& spec, const Frame& f) {
  std::string s;
  double x = kLeft, y = kTop + f.h + kBottom + 4;
  for (const PlotLine& l : spec.lines) {
    const double w = legendWidth(l);
    if (x + w > spec.width) x = kLeft, y += kLegendRow;
    s += fmt::format(
        R"(<line x1="{0:.0f}" x2="{1:.0f}" y1="{2:.0f}" y2="{2:.0f}" stroke="{3}" stroke-width="2"{4}/>)"
        R"(<text x="{5:.0f}" y="{6:.0f}" font-size="11">{7}</text>)",
        x, x + 22, y, l.color, l.dashed ? R"( stroke-dasharray="5 3")" : "", x + 26, y + 4,
        escape(l.label));
    x += w;
  }
  return s;
}

int legendRows(const PlotSpec& spec) {
  int rows = spec.lines.empty() ? 0 : 1;
  double x = kLeft;
  for (const PlotLine& l : spec.lines) {
    const double w = legendWidth(l);
    if (x + w > spec.width) x = kLeft, ++rows;
    x += w;
  }
  return rows;
}

}  // namespace

std::string lineColor(std::size_t i) {
  static constexpr const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                            "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kColors[i % 10];
}

std::string svgPlot(const PlotSpec& spec) {
  const Frame f = frameOf(spec);
  const double height = spec.height + kLegendRow * legendRows(spec) + 4;
  return fmt::format(
      R"(<svg id="{}" xmlns="http://www.w3.org/2000/svg" width="{}" height="{:.0f}" viewBox="0 0 {} {:.0f}">)"
      "{}{}{}{}</svg>\n",
      escape(spec.id), spec.width, height, spec.width, height, axes(spec, f),
      bandsAndMarkers(spec, f),
      [&] {
        std::string s;
        for (const PlotLine& l : spec.lines) s += line(l, f);
        return s;
      }(),
      legend(spec, f));
}

}  // namespace mrqp::report
