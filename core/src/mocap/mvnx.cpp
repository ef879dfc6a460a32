#include "mrqp/mocap/mvnx.hpp"

#include <fmt/format.h>
#include <tinyxml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "../xml_depth.hpp"
#include "mrqp/error.hpp"

namespace mrqp {
namespace {

[[noreturn]] void fail(const std::string& source, int line, const std::string& what) {
  throw DataError(fmt::format("{}:{}: {}", source, line, what));
}

const TiXmlElement* child(const std::string& source, const TiXmlElement* parent, const char* name) {
  const TiXmlElement* e = parent->FirstChildElement(name);
  if (!e)
    fail(source, parent->Row(),
         fmt::format("<{}> has no <{}>, expected one", parent->Value(), name));
  return e;
}

// Whitespace-separated finite numbers of an element's text.
std::vector<double> numbers(const std::string& source, const TiXmlElement* e,
                            std::string_view what) {
  std::vector<double> out;
  const char* text = e->GetText();
  if (!text) return out;
  const std::string_view s(text);
  std::size_t p = s.find_first_not_of(" \t\r\n");
  while (p != std::string_view::npos) {
    const std::size_t end = std::min(s.find_first_of(" \t\r\n", p), s.size());
    const std::string_view tok = s.substr(p, end - p);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || ptr != tok.data() + tok.size())
      fail(source, e->Row(),
           fmt::format("{}: value {} is '{}', expected a number", what, out.size() + 1, tok));
    if (!std::isfinite(v))
      fail(
          source, e->Row(),
          fmt::format("{}: value {} is '{}', expected a finite number", what, out.size() + 1, tok));
    out.push_back(v);
    p = s.find_first_not_of(" \t\r\n", end);
  }
  return out;
}

double attributeNumber(const std::string& source, const TiXmlElement* e, const char* name) {
  const char* v = e->Attribute(name);
  if (!v)
    fail(source, e->Row(), fmt::format("<{}> has no {} attribute, expected one", e->Value(), name));
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (end == v || *end != '\0' || !std::isfinite(x))
    fail(source, e->Row(), fmt::format("<{}> {}=\"{}\", expected a number", e->Value(), name, v));
  return x;
}

// The segment poses of one frame element (orientation + position lists).
HumanFrame readFrame(const std::string& source, const TiXmlElement* f,
                     const std::vector<MvnxSegment>& segments, long index) {
  const std::size_t n = segments.size();
  const TiXmlElement* oe = child(source, f, "orientation");
  const TiXmlElement* pe = child(source, f, "position");
  const std::string what = fmt::format("frame {}", index);
  const std::vector<double> q = numbers(source, oe, what + " <orientation>");
  const std::vector<double> p = numbers(source, pe, what + " <position>");
  if (q.size() != 4 * n)
    fail(source, oe->Row(),
         fmt::format("{} <orientation> has {} values, expected {} (w x y z for each "
                     "of the {} segments)",
                     what, q.size(), 4 * n, n));
  if (p.size() != 3 * n)
    fail(source, pe->Row(),
         fmt::format("{} <position> has {} values, expected {} (x y z for each of "
                     "the {} segments)",
                     what, p.size(), 3 * n, n));
  HumanFrame frame;
  frame.index = index;
  for (std::size_t i = 0; i < n; ++i) {
    if (!segments[i].segment) continue;
    Eigen::Quaterniond quat(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
    const double norm = quat.norm();
    if (norm < 0.5 || norm > 1.5)
      fail(source, oe->Row(),
           fmt::format("{}: the quaternion of {} has norm {}, expected 1", what, segments[i].label,
                       norm));
    quat.normalize();
    const std::size_t s = static_cast<std::size_t>(*segments[i].segment);
    frame.poses[s] =
        SE3(quat.toRotationMatrix(), Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]));
    frame.valid.set(s);
  }
  return frame;
}

}  // namespace

MvnxData parseMvnx(const std::string& text, const std::string& sourceName) {
  MvnxData data;
  data.source = sourceName;
  int deepLine = 0;
  if (detail::xmlNestingDepth(text, detail::kMaxXmlDepth, deepLine) > detail::kMaxXmlDepth)
    fail(sourceName, deepLine,
         fmt::format("XML elements nested more than {} levels deep (MVNX nests 5)",
                     detail::kMaxXmlDepth));
  TiXmlDocument doc;
  doc.Parse(text.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error())
    throw DataError(fmt::format("{}:{}:{}: malformed XML: {}", sourceName, doc.ErrorRow(),
                                doc.ErrorCol(), doc.ErrorDesc()));
  const TiXmlElement* root = doc.RootElement();
  if (!root || std::string_view(root->Value()) != "mvnx")
    fail(sourceName, root ? root->Row() : 1, "expected the root element <mvnx>");
  if (root->Attribute("version"))
    data.version = static_cast<int>(attributeNumber(sourceName, root, "version"));
  const TiXmlElement* subject = child(sourceName, root, "subject");
  if (subject->Attribute("label")) data.label = subject->Attribute("label");
  data.frameRate = attributeNumber(sourceName, subject, "frameRate");
  if (!(data.frameRate > 0)) fail(sourceName, subject->Row(), "frameRate must be positive");

  const TiXmlElement* segs = child(sourceName, subject, "segments");
  for (const TiXmlElement* s = segs->FirstChildElement("segment"); s;
       s = s->NextSiblingElement("segment")) {
    MvnxSegment seg;
    const char* label = s->Attribute("label");
    if (!label) fail(sourceName, s->Row(), "<segment> has no label attribute, expected one");
    seg.label = label;
    seg.segment = segmentFromName(seg.label);
    if (const TiXmlElement* points = s->FirstChildElement("points")) {
      for (const TiXmlElement* pt = points->FirstChildElement("point"); pt;
           pt = pt->NextSiblingElement("point")) {
        const TiXmlElement* pos = pt->FirstChildElement("pos_s");
        if (!pos || !pt->Attribute("label")) continue;
        const std::vector<double> v =
            numbers(sourceName, pos, fmt::format("point {}", pt->Attribute("label")));
        if (v.size() != 3)
          fail(sourceName, pos->Row(), fmt::format("<pos_s> has {} values, expected 3", v.size()));
        seg.points.emplace_back(pt->Attribute("label"), Eigen::Vector3d(v[0], v[1], v[2]));
      }
    }
    data.segments.push_back(std::move(seg));
  }
  if (data.segments.empty()) fail(sourceName, segs->Row(), "<segments> lists no <segment>");
  for (const MvnxSegment& a : data.segments)
    for (const MvnxSegment& b : data.segments)
      if (&a != &b && a.label == b.label)
        fail(sourceName, segs->Row(), fmt::format("segment '{}' is listed twice", a.label));

  const TiXmlElement* frames = child(sourceName, subject, "frames");
  std::vector<HumanFrame> normal;
  std::optional<long> firstIndex;
  for (const TiXmlElement* f = frames->FirstChildElement("frame"); f;
       f = f->NextSiblingElement("frame")) {
    const char* type = f->Attribute("type");
    const std::string kind = type ? type : "normal";
    const long index = f->Attribute("index")
                           ? static_cast<long>(attributeNumber(sourceName, f, "index"))
                           : static_cast<long>(normal.size());
    if (kind != "normal") {
      data.calibration[kind] = readFrame(sourceName, f, data.segments, index);
      continue;
    }
    HumanFrame frame = readFrame(sourceName, f, data.segments, index);
    if (!firstIndex) firstIndex = index;
    frame.time = f->Attribute("index") ? static_cast<double>(index - *firstIndex) / data.frameRate
                                       : attributeNumber(sourceName, f, "time") / 1000.0;
    if (!normal.empty() && !(frame.time > normal.back().time))
      fail(sourceName, f->Row(),
           fmt::format("frame {} does not come after frame {}", index, normal.back().index));
    normal.push_back(frame);
    std::optional<Eigen::Vector3d> com;
    if (const TiXmlElement* c = f->FirstChildElement("centerOfMass")) {
      const std::vector<double> v =
          numbers(sourceName, c, fmt::format("frame {} <centerOfMass>", index));
      if (v.size() != 3)
        fail(sourceName, c->Row(),
             fmt::format("<centerOfMass> has {} values, expected 3", v.size()));
      com = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    data.centerOfMass.push_back(com);
  }
  const std::string name = std::filesystem::path(sourceName).stem().string();
  data.motion = HumanMotion(name.empty() ? sourceName : name, data.frameRate, std::move(normal));
  return data;
}

MvnxData readMvnx(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(fmt::format("{}: cannot open the MVNX file", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parseMvnx(ss.str(), file.string());
}

}  // namespace mrqp
