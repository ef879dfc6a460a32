// report.html of one run: a single self-contained page (no network, no script) with what a
// researcher looks at first — did it work and why not, when the contact events happened, the
// video and snapshots, then the plots against the events and the summary's tables.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "html.hpp"
#include "mrqp/error.hpp"
#include "mrqp/run/report.hpp"
#include "svg_plot.hpp"

namespace mrqp {
namespace {

using report::escape;

// One transition of the FSM: from its first record to its last (Done or Failed).
struct Span {
  double start = 0, end = 0;
  std::string label, reason;
  bool failed = false;
};

std::vector<Span> transitionSpans(const RunSummary& s) {
  std::map<int, Span> byEvent;
  for (const TransitionRecord& r : s.transitions) {
    if (r.eventId < 0) continue;
    auto [it, fresh] = byEvent.try_emplace(r.eventId);
    Span& span = it->second;
    if (fresh) {
      span.start = r.time;
      span.label = fmt::format("{} {}", toString(r.kind), r.contact);
    }
    span.end = r.time;
    if (r.phase == TransitionPhase::Failed) span.failed = true, span.reason = r.reason;
  }
  std::vector<Span> out;
  for (auto& [id, span] : byEvent) out.push_back(span);
  std::sort(out.begin(), out.end(), [](const Span& a, const Span& b) { return a.start < b.start; });
  return out;
}

report::PlotSpec basePlot(const RunSummary& s, const std::vector<Span>& spans, std::string id,
                          std::string title, std::string yLabel) {
  report::PlotSpec p;
  p.id = std::move(id);
  p.title = std::move(title);
  p.yLabel = std::move(yLabel);
  // Transitions close in time would pile their names up over the curves: the lines carry
  // the transition's number in the FSM timeline, the shaded spans its name (as a tooltip).
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const Span& sp = spans[i];
    const std::string number = std::to_string(i + 1);
    p.bands.push_back(
        {sp.start, std::max(sp.end, sp.start + s.series.period), number + " " + sp.label});
    p.markers.push_back({sp.start, number});
  }
  return p;
}

// The signals under `prefix`, by their largest absolute value (largest first), at most `n`.
std::vector<std::string> largest(const RunSeries& series, const std::string& prefix,
                                 std::size_t n) {
  std::vector<std::pair<double, std::string>> found;
  for (const auto& [name, sig] : series.signals) {
    if (name.rfind(prefix, 0) != 0) continue;
    double peak = 0;
    for (double v : sig.values)
      if (std::isfinite(v)) peak = std::max(peak, std::abs(v));
    found.emplace_back(peak, name.substr(prefix.size()));
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> out;
  for (std::size_t i = 0; i < found.size() && i < n; ++i) out.push_back(found[i].second);
  return out;
}

std::string torquePlot(const RunSummary& s, const std::vector<Span>& spans) {
  report::PlotSpec p =
      basePlot(s, spans, "plot-torques", "Joint torques against their limits (the 6 nearest)",
               "|torque| (% of limit)");
  const std::vector<std::string> joints = largest(s.series, "torque/", 6);
  for (std::size_t i = 0; i < joints.size(); ++i)
    p.lines.push_back({joints[i], &s.series.time, &s.series.find("torque/" + joints[i])->values,
                       report::lineColor(i), false, 100.0});
  p.limit = 100.0;
  p.limitLabel = "limit";
  return report::svgPlot(p);
}

// Planned (solid) against sensed (dashed) for the largest names under `base` (one of the two
// prefixes), each with whichever of the two exists.
std::string plannedVsSensed(const RunSummary& s, const std::string& base,
                            const std::string& planned, const std::string& sensed,
                            report::PlotSpec p, std::size_t maxLines) {
  const std::vector<std::string> names = largest(s.series, base, maxLines);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (const RunSeries::Signal* a = s.series.find(planned + names[i]))
      p.lines.push_back({names[i] + " planned", &s.series.time, &a->values, report::lineColor(i)});
    if (const RunSeries::Signal* b = s.series.find(sensed + names[i]))
      p.lines.push_back(
          {names[i] + " sensed", &s.series.time, &b->values, report::lineColor(i), true});
  }
  return p.lines.empty() ? "" : report::svgPlot(p);
}

std::string plots(const RunSummary& s) {
  if (s.series.time.empty()) return "<p>No samples: the run ended before its first tick.</p>\n";
  const std::vector<Span> spans = transitionSpans(s);
  std::string html =
      "<h2>Plots</h2>\n<p class=\"meta\">Shaded: the FSM's transitions; dashed "
      "lines: when each began, numbered as in the FSM timeline.</p>\n";
  html += torquePlot(s, spans);
  html += plannedVsSensed(
      s, "force_planned/", "force_planned/", "force_sensed/",
      basePlot(s, spans, "plot-forces",
               "Contact normal forces: planned (solid) and simulated (dashed)", "normal force (N)"),
      5);
  html += plannedVsSensed(s, "object_sensed/", "object_planned/", "object_sensed/",
                          basePlot(s, spans, "plot-objects",
                                   "Objects: the controller's plan (solid) and the simulated "
                                   "object (dashed)",
                                   "position (rad or m)"),
                          4);
  if (const RunSeries::Signal* m = s.series.find("support_margin")) {
    report::PlotSpec p =
        basePlot(s, spans, "plot-margin", "CoM margin inside the support polygon", "margin (mm)");
    p.lines.push_back(
        {"simulated CoM", &s.series.time, &m->values, report::lineColor(0), false, 1000.0});
    p.limit = 0.0;
    p.limitLabel = "edge of the support";
    html += report::svgPlot(p);
  }
  report::PlotSpec p = basePlot(s, spans, "plot-tracking", "Task errors (the 6 largest)",
                                "error (mm; orientation tasks mrad)");
  const std::vector<std::string> tasks = largest(s.series, "task_error/", 6);
  for (std::size_t i = 0; i < tasks.size(); ++i)
    p.lines.push_back({tasks[i], &s.series.time, &s.series.find("task_error/" + tasks[i])->values,
                       report::lineColor(i), false, 1000.0});
  if (!p.lines.empty()) html += report::svgPlot(p);
  return html;
}

std::string header(const RunSummary& s) {
  std::string html = fmt::format("<h1>{} <span class=\"meta\">({})</span></h1>\n",
                                 escape(s.scenario), escape(s.backend));
  html += fmt::format("<div id=\"outcome\" class=\"{}\">{}: {}</div>\n",
                      s.success ? "success" : "failure", s.success ? "SUCCESS" : "FAILURE",
                      escape(s.reason));
  std::string overrides;
  for (const std::string& o : s.overrides) overrides += (overrides.empty() ? "" : " ") + o;
  html += fmt::format(
      "<p class=\"meta\">{:.2f} s simulated in {:.1f} s{}; demonstration time {:.2f} s; "
      "{} QP failure(s){}</p>\n",
      s.simulatedTime, s.wallSeconds,
      s.wallSeconds > 0 ? fmt::format(" ({:.2f}x real time)", s.simulatedTime / s.wallSeconds) : "",
      s.demoTime, s.qpFailures,
      overrides.empty() ? "" : "; overrides: <code>" + escape(overrides) + "</code>");
  return html;
}

// A Gantt strip of the transitions and the table of the FSM's records.
std::string timeline(const RunSummary& s) {
  const std::vector<Span> spans = transitionSpans(s);
  if (spans.empty() && s.transitions.empty()) return "";
  // The same time axis as the plots below (their margins), so that a bar sits above the
  // span it shades there; each label beside its bar, on the side with room.
  const double end = std::max(s.simulatedTime, 1e-3), left = 70, right = 944, row = 18;
  const double scale = (right - left) / end, height = row * static_cast<double>(spans.size());
  std::string html = fmt::format(
      "<h2>FSM timeline</h2>\n"
      R"(<svg id="timeline" xmlns="http://www.w3.org/2000/svg" width="960" height="{}">)",
      height + 24);
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const Span& sp = spans[i];
    const double y = row * static_cast<double>(i) + 4, x0 = left + sp.start * scale;
    const double w = std::max(2.0, (sp.end - sp.start) * scale);
    const bool after = x0 < left + 0.6 * (right - left);
    html += fmt::format(
        R"(<rect x="{:.1f}" y="{}" width="{:.1f}" height="{}" fill="{}"><title>{:.2f} - {:.2f} s</title></rect>)"
        R"(<text x="{:.1f}" y="{}" font-size="11"{}>{}</text>)",
        x0, y + 2, w, row - 5, sp.failed ? "#c5221f" : "#0969da", sp.start, sp.end,
        after ? x0 + w + 4 : x0 - 4, y + 12, after ? "" : R"( text-anchor="end")",
        escape(fmt::format("{}  {}", i + 1, sp.label)));
  }
  html += fmt::format(
      R"(<line x1="{0}" x2="{1}" y1="{2}" y2="{2}" stroke="#8c959f"/>)"
      R"(<text x="{0}" y="{3}" font-size="11">0 s</text>)"
      R"(<text x="{1}" y="{3}" font-size="11" text-anchor="end">{4:.2f} s</text></svg>)",
      left, right, height + 6, height + 20, end);
  return html + "\n";
}

std::string records(const RunSummary& s) {
  if (s.transitions.empty()) return "";
  std::string html =
      "<h2>FSM records</h2>\n<table id=\"records\"><tr><th>t (s)</th><th>demo "
      "(s)</th><th>event</th><th>step</th>"
      "<th>why</th><th>figure</th></tr>\n";
  for (const TransitionRecord& r : s.transitions)
    html += fmt::format(
        "<tr{}><td class=\"num\">{:.3f}</td><td class=\"num\">{:.3f}</td><td>{}</td><td>{}</td>"
        "<td>{}</td><td>{}</td></tr>\n",
        r.phase == TransitionPhase::Failed ? " class=\"bad\"" : "", r.time, r.demoTime,
        escape(r.eventText()), toString(r.phase), escape(r.reason),
        r.unit.empty() && r.subject.empty()
            ? ""
            : escape(fmt::format("{} {:.4g} {}", r.subject, r.value, r.unit)));
  return html + "</table>\n";
}

std::string media(const RunSummary& s) {
  std::string html;
  if (!s.video.empty()) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(s.video, ec);
    const std::string src = !ec && size < (64u << 20)
                                ? report::dataUri(s.video, "video/mp4")
                                : std::filesystem::path(s.video).filename().string();
    html += fmt::format(
        "<h2>Video</h2>\n<video id=\"video\" controls preload=\"metadata\" "
        "src=\"{}\"></video>\n",
        src);
  }
  if (s.snapshots.empty()) return html;
  html += "<h2>Snapshots</h2>\n<div class=\"snapshots\">";
  for (const std::string& file : s.snapshots) {
    const std::string uri = report::dataUri(file, "image/png");
    if (uri.empty()) continue;
    const std::string name = std::filesystem::path(file).filename().string();
    html +=
        fmt::format("<figure><img alt=\"{0}\" src=\"{1}\"><figcaption>{0}</figcaption></figure>",
                    escape(name), uri);
  }
  return html + "</div>\n";
}

std::string row(std::initializer_list<std::string> cells, const char* tag = "td") {
  std::string html = "<tr>";
  for (const std::string& c : cells) html += fmt::format("<{0}>{1}</{0}>", tag, c);
  return html + "</tr>\n";
}

std::string tables(const RunSummary& s) {
  std::string html = "<h2>Summary</h2>\n<table id=\"figures\">\n";
  html += row({"minimum CoM support margin", fmt::format("{:.1f} mm", 1000 * s.minSupportMargin)});
  html += row({"largest tilt", fmt::format("{:.3f} rad", s.maxTilt)});
  html +=
      row({"largest base error (sim vs plan)", fmt::format("{:.1f} mm", 1000 * s.maxBaseError)});
  html +=
      row({"QP solve p50 / p99 / max", fmt::format("{:.0f} / {:.0f} / {:.0f} us", 1e6 * s.solveP50,
                                                   1e6 * s.solveP99, 1e6 * s.solveMax)});
  html += "</table>\n<h3>Peak torques (the 8 nearest their limits)</h3>\n<table>";
  html += row({"joint", "peak (N m)", "limit (N m)", "% of limit"}, "th");
  for (std::size_t i = 0; i < s.torques.size() && i < 8; ++i) {
    const TorquePeak& t = s.torques[i];
    html += row({escape(t.joint), fmt::format("{:.1f}", t.peak), fmt::format("{:.0f}", t.limit),
                 fmt::format("{:.0f}", 100 * t.peak / t.limit)});
  }
  html += "</table>\n<h3>Contact loads</h3>\n<table>";
  html += row({"contact", "s", "planned mean / max (N)", "simulated mean / max (N)",
               "|planned - sim| while holding (N)"},
              "th");
  for (const auto& [name, l] : s.contactLoads)
    html += row({escape(name), fmt::format("{:.2f}", l.seconds),
                 fmt::format("{:.1f} / {:.1f}", l.plannedMean, l.plannedMax),
                 fmt::format("{:.1f} / {:.1f}", l.simMean, l.simMax),
                 l.heldSeconds > 0 ? fmt::format("{:.1f}", l.errorMeanHeld) : "-"});
  html += "</table>\n";
  if (!s.goals.empty()) {
    html += "<h3>Goals</h3>\n<table>";
    for (const auto& g : s.goals)
      html += row({g.met ? "met" : "<span class=\"bad\">not met</span>", escape(g.text)});
    html += "</table>\n";
  }
  return html;
}

std::string events(const RunSummary& s) {
  if (s.events.empty()) return "";
  std::string html = "<h2>Events</h2>\n<ul>";
  for (const std::string& e : s.events) html += "<li>" + escape(e) + "</li>";
  return html + "</ul>\n";
}

}  // namespace

void writeRunReport(const std::filesystem::path& file, const RunSummary& s) {
  std::ofstream out(file);
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>mrqp: "
      << escape(s.scenario) << "</title>\n"
      << report::styleSheet() << "</head><body>\n"
      << header(s) << timeline(s) << plots(s) << media(s) << tables(s) << records(s) << events(s)
      << report::selfCheckScript() << "</body></html>\n";
  out.close();
  if (!out) throw DataError(fmt::format("{}: cannot write the report", file.string()));
}

}  // namespace mrqp
