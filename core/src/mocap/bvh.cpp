#include "mrqp/mocap/bvh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "mrqp/error.hpp"
#include "mrqp/mocap/human_model.hpp"

namespace mrqp {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

constexpr std::array<const char*, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                      "Xrotation", "Yrotation", "Zrotation"};

std::optional<BvhChannel> channelFromName(std::string_view s) {
  for (std::size_t i = 0; i < kChannelNames.size(); ++i)
    if (s == kChannelNames[i]) return static_cast<BvhChannel>(i);
  return std::nullopt;
}

bool isRotation(BvhChannel c) {
  return c >= BvhChannel::Xrotation;
}
int axisOf(BvhChannel c) {
  return static_cast<int>(c) % 3;
}

Eigen::Matrix3d axisRotation(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// Parses a whole token as a number; accepts a leading '+', which from_chars does not.
std::optional<double> toNumber(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// Tokens of the hierarchy part, with their line; switches to line mode for the motion.
class Cursor {
 public:
  Cursor(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  struct Token {
    std::string_view text;
    int line = 0;
  };

  Token next() {
    skipSpace();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
    return {text_.substr(start, pos_ - start), line_};
  }
  Token peek() {
    const std::size_t p = pos_;
    const int l = line_;
    Token t = next();
    pos_ = p;
    line_ = l;
    return t;
  }
  int line() const { return line_; }

  // The rest of the current line (after the last token read), then moves to the next line.
  std::string_view restOfLine() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::string_view rest = text_.substr(start, pos_ - start);
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
    return rest;
  }
  bool atEnd() const { return pos_ >= text_.size(); }
  /// Bytes not read yet.
  std::size_t remaining() const { return text_.size() - pos_; }

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw DataError(fmt::format("{}:{}: {}", source_, line, what));
  }
  // "expected X, got 'tok'" (or "got the end of the file").
  [[noreturn]] void expected(const Token& t, std::string_view what) const {
    if (t.text.empty()) fail(t.line, fmt::format("expected {}, got the end of the file", what));
    fail(t.line, fmt::format("expected {}, got '{}'", what, t.text));
  }
  double number(std::string_view what) {
    const Token t = next();
    const auto v = toNumber(t.text);
    if (!v) expected(t, what);
    if (!std::isfinite(*v)) fail(t.line, fmt::format("{} is not finite ('{}')", what, t.text));
    return *v;
  }

 private:
  static bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
  }
  void skipSpace() {
    while (pos_ < text_.size() && isSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// A human skeleton is 10-30 joints deep (a hand adds 4); a deeper hierarchy is a damaged or
// generated file, and each level costs the recursive parser a stack frame.
constexpr int kMaxBvhDepth = 256;

void parseJoint(Cursor& c, BvhData& data, int parent, const std::string& name, int line,
                int depth) {
  if (depth > kMaxBvhDepth)
    c.fail(line, fmt::format("joint '{}' is nested {} levels deep; mrqp reads hierarchies of up "
                             "to {} levels",
                             name, depth, kMaxBvhDepth));
  const int self = static_cast<int>(data.joints.size());
  {
    BvhJoint j;
    j.name = name;
    j.parent = parent;
    j.line = line;
    data.joints.push_back(std::move(j));
  }
  const auto open = c.next();
  if (open.text != "{") c.expected(open, fmt::format("'{{' after '{}'", name));
  bool hasOffset = false, hasChannels = false;
  for (;;) {
    const auto t = c.next();
    if (t.text == "}") break;
    if (t.text == "OFFSET") {
      if (hasOffset) c.fail(t.line, fmt::format("second OFFSET in joint '{}'", name));
      hasOffset = true;
      Eigen::Vector3d o;
      for (int k = 0; k < 3; ++k) o[k] = c.number("a number (OFFSET x y z)");
      data.joints[self].offset = o;
    } else if (t.text == "CHANNELS") {
      if (hasChannels) c.fail(t.line, fmt::format("second CHANNELS in joint '{}'", name));
      hasChannels = true;
      const auto n = c.next();
      const auto count = toNumber(n.text);
      if (!count || (*count != 3 && *count != 6))
        c.expected(n, "a channel count of 3 or 6 after CHANNELS");
      std::vector<BvhChannel> channels;
      for (int k = 0; k < static_cast<int>(*count); ++k) {
        const auto ct = c.next();
        const auto ch = channelFromName(ct.text);
        if (!ch) c.expected(ct, "a channel name (Xposition .. Zrotation)");
        for (BvhChannel prev : channels)
          if (prev == *ch)
            c.fail(ct.line, fmt::format("channel {} appears twice in joint '{}'", ct.text, name));
        channels.push_back(*ch);
      }
      data.joints[self].channels = std::move(channels);
    } else if (t.text == "JOINT") {
      if (!hasChannels)
        c.fail(t.line, fmt::format("joint '{}' has children but no CHANNELS", name));
      const auto childName = c.next();
      if (childName.text.empty() || childName.text == "{")
        c.expected(childName, "a joint name after JOINT");
      parseJoint(c, data, self, std::string(childName.text), t.line, depth + 1);
    } else if (t.text == "End") {
      const auto site = c.next();
      if (site.text != "Site") c.expected(site, "'Site' after 'End'");
      const auto o = c.next();
      if (o.text != "{") c.expected(o, "'{' after 'End Site'");
      const auto kw = c.next();
      if (kw.text != "OFFSET") c.expected(kw, "OFFSET in End Site");
      Eigen::Vector3d e;
      for (int k = 0; k < 3; ++k) e[k] = c.number("a number (OFFSET x y z)");
      const auto close = c.next();
      if (close.text != "}") c.expected(close, "'}' closing End Site");
      data.joints[self].endSite = e;
    } else if (t.text.empty()) {
      c.fail(t.line,
             fmt::format("the file ends inside joint '{}' (line {}): expected '}}'", name, line));
    } else {
      c.expected(t, fmt::format("OFFSET, CHANNELS, JOINT, End Site or '}}' in joint '{}'", name));
    }
  }
  if (!hasOffset) c.fail(line, fmt::format("joint '{}' has no OFFSET", name));
  if (!hasChannels) c.fail(line, fmt::format("joint '{}' has no CHANNELS", name));
}

std::string formatNumber(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

}  // namespace

const char* toString(BvhChannel channel) {
  return kChannelNames[static_cast<std::size_t>(channel)];
}

int BvhData::jointIndex(std::string_view name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

void BvhData::layoutChannels() {
  int n = 0;
  for (auto& j : joints) {
    j.firstChannel = n;
    n += static_cast<int>(j.channels.size());
  }
  numChannels = n;
}

void BvhData::globalTransforms(std::size_t i, std::vector<SE3>& out) const {
  out.resize(joints.size());
  const double* v = frame(i);
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const BvhJoint& j = joints[k];
    Eigen::Vector3d p = j.offset;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
      const double x = v[j.firstChannel + static_cast<int>(c)];
      const BvhChannel ch = j.channels[c];
      if (isRotation(ch))
        R = R * axisRotation(axisOf(ch), x * kDegToRad);
      else
        p[axisOf(ch)] += x;
    }
    const SE3 local(R, p);
    out[k] = j.parent < 0 ? local : out[static_cast<std::size_t>(j.parent)] * local;
  }
}

BvhData parseBvh(std::string_view text, const std::string& sourceName) {
  BvhData data;
  data.source = sourceName;
  Cursor c(text, sourceName);
  const auto h = c.next();
  if (h.text != "HIERARCHY") c.expected(h, "'HIERARCHY' at the start of the file");
  const auto root = c.next();
  if (root.text != "ROOT") c.expected(root, "'ROOT'");
  const auto rootName = c.next();
  if (rootName.text.empty() || rootName.text == "{")
    c.expected(rootName, "a joint name after ROOT");
  parseJoint(c, data, -1, std::string(rootName.text), root.line, 1);
  data.layoutChannels();

  const auto motion = c.next();
  if (motion.text == "ROOT")
    c.fail(motion.line, "a second ROOT is not supported; expected 'MOTION'");
  if (motion.text != "MOTION")
    c.expected(motion, "'MOTION' after the hierarchy (unbalanced braces?)");
  const auto framesKw = c.next();
  if (framesKw.text != "Frames:") c.expected(framesKw, "'Frames:'");
  const auto framesTok = c.next();
  const auto frames = toNumber(framesTok.text);
  if (!frames || *frames < 0 || *frames != std::floor(*frames))
    c.expected(framesTok, "a frame count (integer >= 0) after 'Frames:'");
  const int framesLine = framesTok.line;
  const auto frameKw = c.next();
  const auto timeKw = c.next();
  if (frameKw.text != "Frame" || timeKw.text != "Time:") c.expected(frameKw, "'Frame Time:'");
  const auto dtTok = c.next();
  const auto dt = toNumber(dtTok.text);
  if (!dt) c.expected(dtTok, "a number after 'Frame Time:'");
  if (!std::isfinite(*dt) || *dt <= 0)
    c.fail(dtTok.line, fmt::format("frame time {} s, expected a positive number", dtTok.text));
  data.frameTime = *dt;
  if (c.restOfLine().find_first_not_of(" \t\r") != std::string_view::npos)
    c.fail(dtTok.line, "unexpected text after the frame time, expected the end of the line");
  // Where the first missing frame would be, for the truncation message.
  int nextFrameLine = dtTok.line + 1;

  // Each value takes at least two characters ("0 "): a count the rest of the file cannot hold
  // is refused before anything is allocated for it.
  const double capacity = static_cast<double>(c.remaining()) / 2.0 / std::max(data.numChannels, 1);
  if (*frames > capacity + 1)
    c.fail(framesLine, fmt::format("'Frames: {}' declares more frames than the rest of the file "
                                   "({} bytes) can hold",
                                   framesTok.text, c.remaining()));
  const auto numFrames = static_cast<std::size_t>(*frames);
  data.values.reserve(numFrames * static_cast<std::size_t>(data.numChannels));
  std::size_t read = 0;
  while (!c.atEnd()) {
    const int line = c.line();
    const std::string_view s = c.restOfLine();
    std::size_t p = s.find_first_not_of(" \t\r");
    if (p == std::string_view::npos) continue;  // blank lines are harmless
    if (read == numFrames)
      c.fail(line, fmt::format("more motion lines than the {} frames declared on line {}",
                               numFrames, framesLine));
    int count = 0;
    while (p != std::string_view::npos) {
      const std::size_t e = std::min(s.find_first_of(" \t\r", p), s.size());
      const std::string_view tok = s.substr(p, e - p);
      ++count;
      const auto v = toNumber(tok);
      if (!v)
        c.fail(line,
               fmt::format("frame {}: value {} is '{}', expected a number", read, count, tok));
      if (!std::isfinite(*v))
        c.fail(line, fmt::format("frame {}: value {} is '{}', expected a finite number", read,
                                 count, tok));
      if (count <= data.numChannels) data.values.push_back(*v);
      p = s.find_first_not_of(" \t\r", e);
    }
    if (count != data.numChannels)
      c.fail(line,
             fmt::format("frame {} has {} values, expected {} (the channels of the hierarchy)",
                         read, count, data.numChannels));
    ++read;
    nextFrameLine = line + 1;
  }
  if (read < numFrames)
    c.fail(nextFrameLine,
           fmt::format("the motion ends after {} frames, expected {} (declared on line {})", read,
                       numFrames, framesLine));
  return data;
}

BvhData readBvh(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(fmt::format("{}: cannot open the BVH file", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parseBvh(ss.str(), file.string());
}

std::string formatBvh(const BvhData& data, int decimals) {
  std::string out = "HIERARCHY\n";
  std::vector<std::vector<int>> children(data.joints.size());
  for (std::size_t i = 0; i < data.joints.size(); ++i)
    if (data.joints[i].parent >= 0)
      children[static_cast<std::size_t>(data.joints[i].parent)].push_back(static_cast<int>(i));
  const auto vec = [&](const Eigen::Vector3d& v) {
    return fmt::format("{} {} {}", formatNumber(v.x(), decimals), formatNumber(v.y(), decimals),
                       formatNumber(v.z(), decimals));
  };
  // Recursion depth is the skeleton's depth (tens), so a lambda calling itself is fine.
  const auto write = [&](const auto& self, int j, int depth) -> void {
    const BvhJoint& joint = data.joints[static_cast<std::size_t>(j)];
    const std::string ind(static_cast<std::size_t>(2 * depth), ' ');
    out +=
        fmt::format("{}{} {}\n{}{{\n", ind, joint.parent < 0 ? "ROOT" : "JOINT", joint.name, ind);
    out += fmt::format("{}  OFFSET {}\n", ind, vec(joint.offset));
    out += fmt::format("{}  CHANNELS {}", ind, joint.channels.size());
    for (BvhChannel ch : joint.channels) out += fmt::format(" {}", toString(ch));
    out += "\n";
    for (int child : children[static_cast<std::size_t>(j)]) self(self, child, depth + 1);
    if (joint.endSite)
      out += fmt::format("{0}  End Site\n{0}  {{\n{0}    OFFSET {1}\n{0}  }}\n", ind,
                         vec(*joint.endSite));
    out += fmt::format("{}}}\n", ind);
  };
  for (std::size_t i = 0; i < data.joints.size(); ++i)
    if (data.joints[i].parent < 0) write(write, static_cast<int>(i), 0);
  out += fmt::format("MOTION\nFrames: {}\nFrame Time: {:.17g}\n", data.numFrames(), data.frameTime);
  for (std::size_t f = 0; f < data.numFrames(); ++f) {
    const double* v = data.frame(f);
    for (int k = 0; k < data.numChannels; ++k) {
      if (k > 0) out += ' ';
      out += formatNumber(v[k], decimals);
    }
    out += '\n';
  }
  return out;
}

void writeBvh(const std::filesystem::path& file, const BvhData& data, int decimals) {
  std::ofstream outFile(file, std::ios::binary);
  if (!outFile) throw Error(fmt::format("{}: cannot write the BVH file", file.string()));
  outFile << formatBvh(data, decimals);
  if (!outFile) throw Error(fmt::format("{}: writing the BVH file failed", file.string()));
}

Eigen::Matrix3d eulerToMatrix(const std::array<BvhChannel, 3>& order, const Eigen::Vector3d& a) {
  return axisRotation(axisOf(order[0]), a[0]) * axisRotation(axisOf(order[1]), a[1]) *
         axisRotation(axisOf(order[2]), a[2]);
}

Eigen::Vector3d matrixToEuler(const std::array<BvhChannel, 3>& order, const Eigen::Matrix3d& R) {
  const int i = axisOf(order[0]), j = axisOf(order[1]), k = axisOf(order[2]);
  if (i == j || j == k || i == k) throw Error("matrixToEuler: the three axes must differ");
  // +1 for cyclic orders (XYZ, YZX, ZXY), -1 for the others; the formulas of the XYZ case
  // hold for every order up to this sign.
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sb = std::clamp(s * R(i, k), -1.0, 1.0);
  Eigen::Vector3d a;
  a[1] = std::asin(sb);
  if (std::abs(sb) < 1.0 - 1e-12) {
    a[0] = std::atan2(-s * R(j, k), R(k, k));
    a[2] = std::atan2(-s * R(i, j), R(i, i));
  } else {
    // Gimbal lock: only a[0] +- a[2] is defined; put it all in the first angle.
    a[2] = 0;
    a[0] = std::atan2(s * R(k, j), R(j, j));
  }
  return a;
}

namespace {

BvhMapping::Entry parseMappingEntry(const ConfigNode& e) {
  BvhMapping::Entry entry;
  entry.location = e.location();
  if (e.isScalar()) {
    entry.joint = e.as<std::string>();
  } else if (e.isMap()) {
    e.checkKeys({"joint", "rpy", "xyz"});
    entry.joint = e.get<std::string>("joint");
    if (e.has("rpy")) {
      entry.offset =
          SE3::fromRpyXyz(e["rpy"].as<Eigen::Vector3d>(), Eigen::Vector3d::Zero()).rotation();
      entry.hasOffset = true;
    }
    if (e.has("xyz")) entry.position = e["xyz"].as<Eigen::Vector3d>();
  } else {
    e.fail("expected a joint name or {joint: NAME, rpy: [r, p, y], xyz: [x, y, z]}");
  }
  if (entry.joint.empty()) e.fail("expected a non-empty joint name");
  return entry;
}

}  // namespace

BvhMapping parseBvhMapping(const ConfigNode& node) {
  node.checkKeys({"up_axis", "units", "heading", "calibration", "floor", "segments"});
  BvhMapping m;
  m.source = node.file();
  m.upAxis = node.getChoice("up_axis", {"y", "z"}, "z") == "y" ? BvhMapping::UpAxis::Y
                                                               : BvhMapping::UpAxis::Z;
  const std::string units = node.getChoice("units", {"m", "cm", "mm"}, "m");
  m.scale = units == "cm" ? 0.01 : units == "mm" ? 0.001 : 1.0;
  if (node.has("heading") && node["heading"].isScalar() &&
      node["heading"].as<std::string>() == "auto")
    m.autoHeading = true;
  else
    m.heading = node.get<double>("heading", 0.0);
  if (node.has("calibration")) {
    const ConfigNode c = node["calibration"];
    c.checkKeys({"frame", "pose"});
    BvhMapping::Calibration cal;
    cal.location = c.location();
    cal.frame = c.get<int>("frame", 0);
    if (cal.frame < 0) c["frame"].fail("expected a frame index >= 0");
    cal.pose = c.getChoice("pose", {"n-pose", "t-pose"}) == "t-pose"
                   ? BvhMapping::CalibrationPose::TPose
                   : BvhMapping::CalibrationPose::NPose;
    m.calibration = cal;
  }
  if (node.has("floor")) {
    if (node["floor"].isScalar() && node["floor"].as<std::string>() == "auto")
      m.autoFloor = true;
    else
      m.floor = node.get<double>("floor");
  }
  const ConfigNode segs = node.required("segments");
  if (!segs.isMap()) segs.fail("expected a map from segment names to BVH joint names");
  for (const std::string& key : segs.keys()) {
    const ConfigNode e = segs[key];
    const auto s = segmentFromName(key);
    if (!s) {
      std::string names;
      for (Segment x : allSegments())
        names += fmt::format("{}{}", names.empty() ? "" : ", ", segmentName(x));
      e.fail(fmt::format("unknown segment '{}' (segments: {})", key, names));
    }
    m.segments[static_cast<std::size_t>(*s)] = parseMappingEntry(e);
  }
  return m;
}

BvhMapping loadBvhMapping(const std::filesystem::path& file) {
  return parseBvhMapping(ConfigNode::loadFile(file));
}

BvhMapping xsensBvhMapping() {
  BvhMapping m;
  m.source = "<built-in xsens23 mapping>";
  for (Segment s : allSegments()) {
    BvhMapping::Entry e;
    e.joint = segmentName(s);
    e.location = m.source;
    e.optional = true;
    m.segments[static_cast<std::size_t>(s)] = std::move(e);
  }
  return m;
}

namespace {

// The BVH joint of each mapped segment (-1: not mapped), refusing a mapping that maps nothing
// of this file: a skeleton of other names would otherwise give frames with no segment.
// The file's joint names, for messages.
std::string jointNames(const BvhData& data) {
  std::string names;
  for (const auto& joint : data.joints)
    names += fmt::format("{}{}", names.empty() ? "" : ", ", joint.name);
  return names;
}

std::array<int, kNumSegments> mappedJoints(const BvhData& data, const BvhMapping& mapping) {
  std::array<int, kNumSegments> jointOf{};
  jointOf.fill(-1);
  for (std::size_t s = 0; s < kNumSegments; ++s) {
    if (!mapping.segments[s]) continue;
    const auto& e = *mapping.segments[s];
    const int j = data.jointIndex(e.joint);
    if (j < 0 && e.optional) continue;
    if (j < 0)
      throw ConfigError(fmt::format("{}: segments.{}: no joint '{}' in {} (joints: {})", e.location,
                                    segmentName(static_cast<Segment>(s)), e.joint, data.source,
                                    jointNames(data)));
    jointOf[s] = j;
  }
  if (std::all_of(jointOf.begin(), jointOf.end(), [](int j) { return j < 0; })) {
    const std::string names = jointNames(data);
    throw DataError(fmt::format(
        "{}: no joint of the file is a segment of {} (its {} joints: {}{}); give a mapping "
        "(mrqp mapping --propose {} writes one for the rigs it knows; docs/mocap.md)",
        data.source, mapping.source, data.joints.size(), names.substr(0, 300),
        names.size() > 300 ? ", ..." : "", data.source));
  }
  return jointOf;
}

// The actor's heading (rad about the world vertical) at a frame, from its thighs' joints: the
// direction 90 degrees right of the right-to-left hip line.
double hipHeading(const std::array<int, kNumSegments>& jointOf, const std::vector<SE3>& global,
                  const Eigen::Matrix3d& A, const std::string& what) {
  const int l = jointOf[static_cast<std::size_t>(Segment::LeftUpperLeg)];
  const int r = jointOf[static_cast<std::size_t>(Segment::RightUpperLeg)];
  if (l < 0 || r < 0)
    throw ConfigError(fmt::format(
        "{}: the heading comes from the hips: map LeftUpperLeg and RightUpperLeg", what));
  const Eigen::Vector3d lateral = A * (global[static_cast<std::size_t>(l)].translation() -
                                       global[static_cast<std::size_t>(r)].translation());
  return std::atan2(-lateral.x(), lateral.y());
}

// A segment's orientation in a calibration pose, the actor facing +x.
Eigen::Matrix3d calibrationRotation(BvhMapping::CalibrationPose pose, Segment s) {
  if (pose == BvhMapping::CalibrationPose::NPose) return Eigen::Matrix3d::Identity();
  const bool left =
      s == Segment::LeftUpperArm || s == Segment::LeftForeArm || s == Segment::LeftHand;
  const bool right =
      s == Segment::RightUpperArm || s == Segment::RightForeArm || s == Segment::RightHand;
  const double angle = left ? std::numbers::pi / 2 : right ? -std::numbers::pi / 2 : 0.0;
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// The floor's height (world z, m) under `mapping.autoFloor`: where the kinematic human's
// soles are when it stands, i.e. the median sole-centre height of the feet that are flat
// (within 20 deg of level) and at rest (slower than 0.1 m/s), its lower half weighed (a
// foot resting on a step is no floor); without such frames, the lowest heel or toe tip
// (5th percentile).
double estimatedFloor(const std::vector<HumanFrame>& frames) {
  const HumanDimensions d;
  const Eigen::Vector3d sole((d.ankleToHeel.x() + d.ankleToBall.x() + d.ballToToeTip.x()) / 2, 0,
                             d.ankleToHeel.z());
  std::vector<double> standing, lowest;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    const HumanFrame &f = frames[i], &g = frames[i + 1];
    double z = std::numeric_limits<double>::infinity();
    for (Segment foot : {Segment::LeftFoot, Segment::RightFoot}) {
      if (!f.has(foot) || !g.has(foot)) continue;
      const SE3& p = f.pose(foot);
      const double dt = std::max(1e-6, g.time - f.time);
      const double speed = (g.pose(foot).translation() - p.translation()).norm() / dt;
      if (p.rotation()(2, 2) > std::cos(20 * kDegToRad) && speed < 0.1)
        standing.push_back(p.actPoint(sole).z());
      z = std::min(
          {z, p.actPoint(d.ankleToHeel).z(), p.actPoint(d.ankleToBall + d.ballToToeTip).z()});
    }
    if (std::isfinite(z)) lowest.push_back(z);
  }
  std::vector<double>& use = standing.empty() ? lowest : standing;
  if (use.empty()) return 0;
  auto at = use.begin() + static_cast<std::ptrdiff_t>(use.size() / (standing.empty() ? 20 : 4));
  std::nth_element(use.begin(), at, use.end());
  return *at;
}

// The file's axes turned to the world's (a proper rotation: Y-up files become Z-up).
Eigen::Matrix3d axisChange(const BvhMapping& mapping) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  if (mapping.upAxis == BvhMapping::UpAxis::Y) A << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return A;
}

// The turn about the world vertical applied after the axis change: mapping.heading, or
// under autoHeading the one that turns the actor to +x at `frame`.
Eigen::Matrix3d headingTurn(const BvhData& data, const BvhMapping& mapping,
                            const std::array<int, kNumSegments>& jointOf, int frame) {
  double heading = mapping.heading;
  if (mapping.autoHeading && data.numFrames() > 0) {
    std::vector<SE3> global;
    data.globalTransforms(static_cast<std::size_t>(frame), global);
    heading = -hipHeading(jointOf, global, axisChange(mapping), mapping.source + ": heading: auto");
  }
  return Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

void checkFrame(const BvhData& data, int frame, const std::string& location) {
  if (frame < 0 || static_cast<std::size_t>(frame) >= data.numFrames())
    throw ConfigError(fmt::format("{}: calibration frame {} is not one of the {} frames of {}",
                                  location, frame, data.numFrames(), data.source));
}

// Each segment's orientation offset: the mapping's `rpy` where it has one, else the one that
// gives it `pose`'s orientation at `frame` (the actor's facing kept), the axis change A and
// heading turn H as the motion's.
std::array<Eigen::Matrix3d, kNumSegments> offsetsAt(const BvhData& data, const BvhMapping& mapping,
                                                    const std::array<int, kNumSegments>& jointOf,
                                                    const Eigen::Matrix3d& A,
                                                    const Eigen::Matrix3d& H, int frame,
                                                    BvhMapping::CalibrationPose pose) {
  std::vector<SE3> global;
  data.globalTransforms(static_cast<std::size_t>(frame), global);
  // The actor's facing in the world at that frame (none under autoHeading).
  const Eigen::Matrix3d facing =
      H * Eigen::AngleAxisd(hipHeading(jointOf, global, A, mapping.source + ": calibration"),
                            Eigen::Vector3d::UnitZ())
              .toRotationMatrix();
  std::array<Eigen::Matrix3d, kNumSegments> offset;
  for (std::size_t s = 0; s < kNumSegments; ++s) {
    offset[s] = mapping.segments[s] ? mapping.segments[s]->offset : Eigen::Matrix3d::Identity();
    if (jointOf[s] >= 0 && !mapping.segments[s]->hasOffset)
      offset[s] = (H * A * global[static_cast<std::size_t>(jointOf[s])].rotation() * A.transpose())
                      .transpose() *
                  facing * calibrationRotation(pose, static_cast<Segment>(s));
  }
  return offset;
}

}  // namespace

std::array<Eigen::Matrix3d, kNumSegments> calibrationOffsets(const BvhData& data,
                                                             const BvhMapping& mapping, int frame,
                                                             BvhMapping::CalibrationPose pose) {
  const std::array<int, kNumSegments> jointOf = mappedJoints(data, mapping);
  checkFrame(data, frame, mapping.calibration ? mapping.calibration->location : mapping.source);
  return offsetsAt(data, mapping, jointOf, axisChange(mapping),
                   headingTurn(data, mapping, jointOf, frame), frame, pose);
}

HumanMotion toHumanMotion(const BvhData& data, const BvhMapping& mapping, std::string name) {
  const std::array<int, kNumSegments> jointOf = mappedJoints(data, mapping);
  const int first = mapping.calibration ? mapping.calibration->frame : 0;
  if (mapping.calibration) checkFrame(data, first, mapping.calibration->location);
  // A segment's world orientation is H * A * R_joint * A^T * offset: the joint's rotation in
  // world-aligned local axes (A^T), turned by the heading H on the world side only.
  const Eigen::Matrix3d A = axisChange(mapping);
  const Eigen::Matrix3d H = headingTurn(data, mapping, jointOf, first);
  const Eigen::Matrix3d HA = H * A;
  std::array<Eigen::Matrix3d, kNumSegments> offset;
  if (mapping.calibration)
    offset = offsetsAt(data, mapping, jointOf, A, H, first, mapping.calibration->pose);
  else
    for (std::size_t s = 0; s < kNumSegments; ++s)
      offset[s] = mapping.segments[s] ? mapping.segments[s]->offset : Eigen::Matrix3d::Identity();

  std::vector<HumanFrame> frames(data.numFrames());
  std::vector<SE3> global;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    data.globalTransforms(i, global);
    HumanFrame& f = frames[i];
    f.index = static_cast<long>(i);
    f.time = static_cast<double>(i) * data.frameTime;
    for (std::size_t s = 0; s < kNumSegments; ++s) {
      if (jointOf[s] < 0) continue;
      const SE3& g = global[static_cast<std::size_t>(jointOf[s])];
      const Eigen::Matrix3d R = HA * g.rotation() * A.transpose() * offset[s];
      f.poses[s] =
          SE3(R, mapping.scale * (HA * g.translation()) + R * mapping.segments[s]->position);
      f.valid.set(s);
    }
  }
  const double floor =
      mapping.autoFloor ? estimatedFloor(frames) : mapping.scale * mapping.floor.value_or(0.0);
  if (floor != 0)
    for (HumanFrame& f : frames)
      for (std::size_t s = 0; s < kNumSegments; ++s)
        if (f.valid.test(s))
          f.poses[s] = SE3(f.poses[s].rotation(),
                           f.poses[s].translation() - floor * Eigen::Vector3d::UnitZ());
  return HumanMotion(std::move(name), data.frameTime > 0 ? 1.0 / data.frameTime : 0.0,
                     std::move(frames));
}

BvhData toBvh(const HumanMotion& motion,
              const std::array<std::optional<Eigen::Vector3d>, kNumSegments>& endSites,
              const std::array<BvhChannel, 3>& order) {
  if (motion.frames().empty())
    throw DataError(fmt::format("{}: no frames to write", motion.name()));
  for (const HumanFrame& f : motion.frames())
    if (!f.valid.all())
      for (Segment s : allSegments())
        if (!f.has(s))
          throw DataError(
              fmt::format("{}: frame {} lacks segment {}, which the 23-segment BVH needs",
                          motion.name(), f.index, segmentName(s)));
  BvhData data;
  data.source = motion.name();
  data.frameTime = motion.frameRate() > 0 ? 1.0 / motion.frameRate() : 1.0 / 60.0;
  const HumanFrame& first = motion.frames().front();
  const auto hasChild = [](Segment s) {
    for (Segment c : allSegments())
      if (segmentParent(c) == s) return true;
    return false;
  };
  // MVNX order lists every parent before its children, so it is a valid BVH order.
  for (Segment s : allSegments()) {
    BvhJoint j;
    j.name = segmentName(s);
    const auto parent = segmentParent(s);
    j.parent = parent ? static_cast<int>(*parent) : -1;
    j.offset = parent ? first.pose(*parent).actInvPoint(first.pose(s).translation())
                      : Eigen::Vector3d::Zero();
    if (!parent) j.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
    j.channels.insert(j.channels.end(), order.begin(), order.end());
    if (!hasChild(s)) {
      const std::size_t k = static_cast<std::size_t>(s);
      j.endSite = endSites[k]                                         ? *endSites[k]
                  : s == Segment::Head                                ? Eigen::Vector3d(0, 0, 0.15)
                  : (s == Segment::LeftToe || s == Segment::RightToe) ? Eigen::Vector3d(0.06, 0, 0)
                                                                      : Eigen::Vector3d(0, 0, -0.1);
    }
    data.joints.push_back(std::move(j));
  }
  data.layoutChannels();
  data.values.reserve(motion.frames().size() * static_cast<std::size_t>(data.numChannels));
  for (const HumanFrame& f : motion.frames()) {
    for (Segment s : allSegments()) {
      const auto parent = segmentParent(s);
      const Eigen::Matrix3d R =
          parent ? Eigen::Matrix3d(f.pose(*parent).rotation().transpose() * f.pose(s).rotation())
                 : f.pose(s).rotation();
      if (!parent)
        for (int k = 0; k < 3; ++k) data.values.push_back(f.pose(s).translation()[k]);
      const Eigen::Vector3d a = matrixToEuler(order, R) / kDegToRad;
      for (int k = 0; k < 3; ++k) data.values.push_back(a[k]);
    }
  }
  return data;
}

}  // namespace mrqp
