// The run's report and video, from a real run of the door opening in Bullet: the report
// (report.html) draws the door angle and the gripper force, planned against simulated,
// against the FSM's events; the video decodes with the frames the run rendered, and its first
// frame is the snapshot at t = 0; headless Chromium opens the report without a console error
// and its screenshot shows the outcome line and the first plot.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "mrqp/run/report.hpp"
#include "mrqp/run/run.hpp"
#include "mrqp/sim/renderer.hpp"
#include "mrqp/sim/video.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using ::testing::HasSubstr;

constexpr int kWidth = 640, kHeight = 480, kFps = 10;

fs::path tempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("mrqp_report_" + std::to_string(::getpid())) / name;
  fs::create_directories(d);
  return d;
}

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct DoorRun {
  fs::path out;
  RunSummary summary;
  std::string html;
};

// The door run with a video and a snapshot at t = 0 of the same size, and its report.
const DoorRun& doorRun() {
  static const DoorRun run = [] {
    DoorRun r;
    r.out = tempDir("door");
    const std::string size = std::to_string(kWidth) + "x" + std::to_string(kHeight);
    auto s = loadScenario(
        fs::path(MRQP_SOURCE_DIR) / "configs" / "door_open.yaml",
        {"video.enabled=true", "video.width=" + std::to_string(kWidth),
         "video.height=" + std::to_string(kHeight), "video.fps=" + std::to_string(kFps),
         "video.shadows=true", "video.antialias=true", "snapshots.width=" + std::to_string(kWidth),
         "snapshots.height=" + std::to_string(kHeight), "snapshots.times=[0]"});
    RunOptions o;
    o.out = r.out;
    r.summary = runScenario(*s, o);
    writeRunReport(r.out / "report.html", r.summary);
    r.html = readText(r.out / "report.html");
    return r;
  }();
  return run;
}

// Whether `text` holds `part`, saying which part is missing without printing all of `text`.
::testing::AssertionResult holds(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "no \"" << part << "\" in " << text.size()
                                       << " characters starting " << text.substr(0, 60);
}

// The <svg id="ID"> element of the report.
std::string svgElement(const std::string& html, const std::string& id) {
  const auto start = html.find("<svg id=\"" + id + "\"");
  if (start == std::string::npos) return "";
  return html.substr(start, html.find("</svg>", start) - start);
}

// Each check below is a function: ctest runs every TEST in its own process, and the door run
// they share takes a while, so one TEST runs it once and makes every check.
void expectSignalsSampledAtTheirPeriod(const DoorRun& r) {
  const RunSeries& s = r.summary.series;
  ASSERT_GT(s.time.size(), 100u);
  EXPECT_NEAR(s.time[1] - s.time[0], s.period, 1e-9);
  for (const auto& [name, sig] : s.signals) EXPECT_EQ(sig.values.size(), s.time.size()) << name;
  EXPECT_NE(s.find("support_margin"), nullptr);
  int torques = 0;
  for (const auto& [name, sig] : s.signals) torques += name.rfind("torque/", 0) == 0;
  EXPECT_GT(torques, 10);
}

void expectDoorAngleAndGripperForcePlannedAgainstSensed(const DoorRun& r) {
  ASSERT_TRUE(r.summary.success) << r.summary.reason;
  // The hinge: planned and simulated, and they differ somewhere (two signals, not one twice).
  const RunSeries& s = r.summary.series;
  std::string hinge;
  for (const auto& [name, sig] : s.signals)
    if (name.rfind("object_planned/door/", 0) == 0) hinge = name.substr(15);
  ASSERT_FALSE(hinge.empty()) << "no door coordinate in the series";
  const RunSeries::Signal* sensed = s.find("object_sensed/" + hinge);
  ASSERT_NE(sensed, nullptr);
  double opened = 0;
  for (double v : sensed->values)
    if (std::isfinite(v)) opened = std::max(opened, std::abs(v));
  EXPECT_GT(opened, 0.3) << "the simulated door opened " << opened << " rad";

  const std::string objects = svgElement(r.html, "plot-objects");
  EXPECT_TRUE(holds(objects, hinge + " planned</text>"));
  EXPECT_TRUE(holds(objects, hinge + " sensed</text>"));
  EXPECT_TRUE(holds(objects, "<polyline"));
  // The gripper's contact with the door, planned and simulated.
  std::string gripper;
  for (const auto& [name, sig] : s.signals)
    if (name.rfind("force_planned/", 0) == 0 && name.find("/door") != std::string::npos)
      gripper = name.substr(14);
  ASSERT_FALSE(gripper.empty()) << "no contact with the door in the series";
  const std::string forces = svgElement(r.html, "plot-forces");
  EXPECT_TRUE(holds(forces, gripper + " planned</text>"));
  EXPECT_TRUE(holds(forces, gripper + " sensed</text>"));
  // The events: a numbered line where the grasp began, in both plots, the number the FSM
  // timeline gives the grasp, and its span named.
  const std::string grasp = "make-contact " + gripper.substr(0, gripper.find('/'));
  const std::string timeline = r.html.substr(r.html.find("<svg id=\"timeline\""));
  const auto at = timeline.find(grasp);
  ASSERT_NE(at, std::string::npos) << "the grasp is not in the FSM timeline";
  const std::string number =
      timeline.substr(timeline.rfind('>', at) + 1, at - timeline.rfind('>', at) - 3);
  for (const std::string& plot : {objects, forces}) {
    EXPECT_TRUE(holds(plot, "stroke-dasharray=\"4 3\""));
    EXPECT_TRUE(holds(plot, "fill=\"#57606a\">" + number + "</text>"));
    EXPECT_TRUE(holds(plot, "<title>" + number + " " + grasp));
  }
  EXPECT_TRUE(holds(r.html, "id=\"outcome\" class=\"success\""));
  EXPECT_TRUE(holds(r.html, "id=\"timeline\""));
  EXPECT_TRUE(holds(r.html, "<video id=\"video\""));
  EXPECT_TRUE(holds(r.html, "data:video/mp4;base64,"));
  EXPECT_EQ(r.html.find("http://"), r.html.find("http://www.w3.org/2000/svg"))
      << "the report refers to the network";
}

void expectVideoWithTheFramesTheRunRendered(const DoorRun& r) {
  ASSERT_FALSE(r.summary.video.empty()) << "no video written";
  const VideoInfo info = probeVideo(r.summary.video);
  EXPECT_EQ(info.width, kWidth);
  EXPECT_EQ(info.height, kHeight);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_NEAR(info.fps, kFps, 1e-6);
  // A frame at every 1/fps of simulated time, from the first tick to the last.
  const double expected = std::floor(r.summary.simulatedTime * kFps + 1e-6) + 1;
  EXPECT_NEAR(info.frames, expected, 1) << r.summary.simulatedTime << " s";
}

// The part of an image below its caption (the top `rows` rows are left out).
Image below(const Image& in, int rows) {
  Image out{in.width, in.height - rows, {}};
  out.rgba.assign(in.rgba.begin() + static_cast<std::ptrdiff_t>(rows) * in.width * 4,
                  in.rgba.end());
  return out;
}

void expectFirstFrameIsTheSnapshotAtTimeZero(const DoorRun& r) {
  ASSERT_FALSE(r.summary.snapshots.empty());
  const Image first = readPng(r.summary.snapshots.front());
  const Image last = readPng(r.summary.snapshots.back());
  const std::vector<Image> frames = readVideoFrames(r.summary.video, 1);
  ASSERT_EQ(frames.size(), 1u);
  // The caption (time, demonstration time, FSM state) covers the top rows of the frame, so
  // what lies below it is compared, with the video tolerance of tests/render/test_video.cpp
  // (channel threshold 24, 0.5 % of the pixels): H.264's 4:2:0 colour planes halve the colour
  // resolution, so coloured edges differ by more than the PNG goldens' 16 levels.
  const int captionRows = 48;
  const ImageDiff same =
      compareImages(below(first, captionRows), below(frames[0], captionRows), 24);
  const ImageDiff moved =
      compareImages(below(last, captionRows), below(frames[0], captionRows), 24);
  std::printf("first frame vs snapshot at t = 0: %.4f of the pixels differ; vs the last: %.4f\n",
              same.fractionDiffering, moved.fractionDiffering);
  EXPECT_LT(same.fractionDiffering, 0.005)
      << "max channel difference " << same.maxChannelDifference;
  // The same comparison with the end of the run fails: the door is open, the arm elsewhere.
  EXPECT_GT(moved.fractionDiffering, 0.005);
}

// Headless Chromium (Debian's package) on a report: the lines it printed on its console, and
// a screenshot. Skips when Chromium is not installed (scripts/deps installs it).
struct Browser {
  std::vector<std::string> console;
  Image screenshot;
};

std::string chromium() {
  for (const char* c : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (fs::exists(c)) return c;
  return "";
}

Browser openInChromium(const fs::path& html, int width, int height) {
  Browser b;
  const fs::path dir = tempDir("chromium");
  const fs::path png = dir / (html.stem().string() + ".png"), log = dir / "stderr.txt";
  const std::string cmd =
      "timeout 120 " + chromium() +
      " --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars"
      " --enable-logging=stderr --v=0 --virtual-time-budget=5000"
      " --user-data-dir=" +
      (dir / "profile").string() + " --window-size=" + std::to_string(width) + "," +
      std::to_string(height) + " --screenshot=" + png.string() + " file://" +
      fs::absolute(html).string() + " 2> " + log.string() + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find(":CONSOLE") != std::string::npos) b.console.push_back(line);
  if (fs::exists(png)) b.screenshot = readPng(png);
  return b;
}

// Pixels of `img` within `tol` of colour (r, g, b), and their bounding box.
struct ColourHits {
  int count = 0, minX = 1 << 30, minY = 1 << 30, maxX = -1, maxY = -1;
};
ColourHits find(const Image& img, int r, int g, int b, int tol = 6) {
  ColourHits h;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = &img.rgba[static_cast<std::size_t>(y * img.width + x) * 4];
      if (std::abs(p[0] - r) > tol || std::abs(p[1] - g) > tol || std::abs(p[2] - b) > tol)
        continue;
      ++h.count;
      h.minX = std::min(h.minX, x), h.maxX = std::max(h.maxX, x);
      h.minY = std::min(h.minY, y), h.maxY = std::max(h.maxY, y);
    }
  return h;
}

void expectChromiumShowsTheOutcomeAndFirstPlot(const DoorRun& r) {
  if (chromium().empty()) {
    std::printf("not checked in a browser: Chromium is not installed (scripts/deps installs it)\n");
    return;
  }
  const Browser b = openInChromium(r.out / "report.html", 1100, 1000);
  EXPECT_TRUE(b.console.empty()) << b.console.front();
  ASSERT_EQ(b.screenshot.width, 1100);
  // The outcome line: the success banner's green, across the top of the page.
  const ColourHits banner = find(b.screenshot, 0x1e, 0x8e, 0x3e);
  EXPECT_GT(banner.count, 20000);
  EXPECT_LT(banner.maxY, 200);
  EXPECT_GT(banner.maxX - banner.minX, 500);
  // The first plot (the torques): its first line's blue and the limit's red, below the banner.
  const ColourHits line = find(b.screenshot, 0x1f, 0x77, 0xb4, 20);
  const ColourHits limit = find(b.screenshot, 0xcf, 0x22, 0x2e, 20);
  EXPECT_GT(line.count, 200);
  EXPECT_GT(limit.count, 200);
  EXPECT_GT(line.minY, banner.maxY);
  EXPECT_LT(line.maxY, b.screenshot.height);
}

TEST(RunReport, DoorRunReportVideoAndBrowser) {
  const DoorRun& r = doorRun();
  {
    SCOPED_TRACE("series");
    expectSignalsSampledAtTheirPeriod(r);
  }
  {
    SCOPED_TRACE("report");
    expectDoorAngleAndGripperForcePlannedAgainstSensed(r);
  }
  {
    SCOPED_TRACE("video");
    expectVideoWithTheFramesTheRunRendered(r);
    expectFirstFrameIsTheSnapshotAtTimeZero(r);
  }
  {
    SCOPED_TRACE("chromium");
    expectChromiumShowsTheOutcomeAndFirstPlot(r);
  }
}

// The console check can fail: a report whose image is broken says so on the console.
TEST(RunReportInChromium, ABrokenImageIsReportedOnTheConsole) {
  if (chromium().empty()) GTEST_SKIP() << "Chromium is not installed (scripts/deps installs it)";
  RunSummary s;
  s.scenario = "broken";
  s.reason = "completed";
  s.success = true;
  const fs::path dir = tempDir("broken");
  std::ofstream(dir / "snapshot.png") << "not a png";
  s.snapshots.push_back((dir / "snapshot.png").string());
  writeRunReport(dir / "report.html", s);
  const Browser b = openInChromium(dir / "report.html", 800, 600);
  ASSERT_EQ(b.console.size(), 1u);
  EXPECT_THAT(b.console.front(), HasSubstr("an image did not load: snapshot.png"));
}

}  // namespace
}  // namespace mrqp
