// Schemas: one declaration reads a YAML node into a struct, checks it (unknown keys, types,
// bounds, choices, required keys) with located errors, and documents it with the struct's
// own defaults.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mrqp/config/schema.hpp"
#include "mrqp/error.hpp"

namespace mrqp {
namespace {

using ::testing::HasSubstr;

enum class Mode { Slow, Fast };

struct Inner {
  double gain = 2.5;
  bool on = true;
};

struct Settings {
  std::string name = "thing";
  double weight = 10;
  double speed = 1;
  int count = 3;
  std::optional<double> height;
  Eigen::Vector3d offset = Eigen::Vector3d(0, 0, 1);
  std::vector<std::string> links{"a", "b"};
  std::map<std::string, double> weights;
  Mode mode = Mode::Fast;
  Inner inner;
  std::string file;
};

const Binding<Settings>& binding() {
  static const Binding<Inner> inner =
      std::move(Binding<Inner>("inner", "a nested section")
                    .field("gain", &Inner::gain, {.doc = "a gain", .unit = "1/s", .min = 0.0})
                    .field("on", &Inner::on, {.doc = "a switch"}));
  static const Binding<Settings> b = std::move(
      Binding<Settings>("settings", "what a test configures")
          .field("name", &Settings::name, {.doc = "its name"})
          .field("weight", &Settings::weight, {.doc = "a weight", .min = 0.0})
          .field("speed", &Settings::speed,
                 {.doc = "a speed", .unit = "m/s", .min = 0.0, .exclusiveMin = true})
          .field("count", &Settings::count, {.doc = "a count", .min = 1.0, .max = 9.0})
          .field("height", &Settings::height, {.doc = "a height", .unit = "m"})
          .field("offset", &Settings::offset, {.doc = "an offset", .unit = "m"})
          .field("links", &Settings::links, {.doc = "links"})
          .field("weights", &Settings::weights,
                 {.doc = "per-link weights", .min = 0.0, .expected = "a non-negative weight"})
          .choice("mode", &Settings::mode, {{"slow", Mode::Slow}, {"fast", Mode::Fast}},
                  {.doc = "how fast"})
          .section("inner", &Settings::inner, inner, {.doc = "nested"})
          .field("file", &Settings::file, {.doc = "a file", .required = true, .format = "path"}));
  return b;
}

Settings load(const std::string& yaml) {
  return binding().load(ConfigNode::loadString(yaml, "s.yaml"));
}

std::string error(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Schema, ReadsPresentKeysAndKeepsTheStructDefaultsForTheOthers) {
  const Settings s = load(
      "file: x.bvh\nweight: 3\ncount: 4\nheight: 0.5\noffset: [1, 2, 3]\nlinks: [c]\n"
      "weights: {c: 2}\nmode: slow\ninner: {gain: 7}\n");
  EXPECT_EQ(s.file, "x.bvh");
  EXPECT_EQ(s.name, "thing");
  EXPECT_EQ(s.weight, 3);
  EXPECT_EQ(s.speed, 1);
  EXPECT_EQ(s.count, 4);
  ASSERT_TRUE(s.height);
  EXPECT_EQ(*s.height, 0.5);
  EXPECT_EQ(s.offset, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.links, std::vector<std::string>{"c"});
  EXPECT_EQ(s.weights.at("c"), 2);
  EXPECT_EQ(s.mode, Mode::Slow);
  EXPECT_EQ(s.inner.gain, 7);
  EXPECT_TRUE(s.inner.on);
}

TEST(Schema, BadValuesAreNamedWhereTheyAreWritten) {
  EXPECT_THAT(error("file: f\nwieght: 3\n"),
              HasSubstr("s.yaml:2:1: wieght: unknown key 'wieght' (expected one of: name, weight, "
                        "speed, count"));
  EXPECT_EQ(error("weight: 3\n"), "s.yaml:1:1: file: missing required key");
  EXPECT_EQ(error("file: f\nweight: -1\n"),
            "s.yaml:2:9: weight: expected a non-negative number, got -1");
  EXPECT_EQ(error("file: f\nspeed: 0\n"), "s.yaml:2:8: speed: expected a positive number, got 0");
  EXPECT_EQ(error("file: f\ncount: 12\n"),
            "s.yaml:2:8: count: expected an integer in [1, 9], got 12");
  EXPECT_EQ(error("file: f\ncount: 1.5\n"), "s.yaml:2:8: count: expected an integer, got '1.5'");
  EXPECT_EQ(error("file: f\noffset: [1, 2]\n"),
            "s.yaml:2:9: offset: expected a list of 3 numbers, got 2");
  EXPECT_EQ(error("file: f\nweights: {c: -2}\n"),
            "s.yaml:2:14: weights.c: expected a non-negative weight");
  EXPECT_EQ(error("file: f\nmode: medium\n"),
            "s.yaml:2:7: mode: expected one of slow, fast, got 'medium'");
  EXPECT_EQ(error("file: f\ninner: {gain: -1}\n"),
            "s.yaml:2:15: inner.gain: expected a non-negative number, got -1");
  EXPECT_THAT(error("file: f\ninner: {gian: 1}\n"), HasSubstr("inner.gian: unknown key 'gian'"));
}

TEST(Schema, DocumentsTheStructDefaultsTypesUnitsAndBounds) {
  const Schema& s = *binding().schema();
  ASSERT_NE(s.find("speed"), nullptr);
  EXPECT_EQ(s.find("speed")->defaultValue, "1");
  EXPECT_EQ(s.find("offset")->defaultValue, "[0, 0, 1]");
  EXPECT_EQ(s.find("links")->defaultValue, "[a, b]");
  EXPECT_EQ(s.find("mode")->defaultValue, "fast");
  EXPECT_EQ(s.find("height")->defaultValue, "");
  EXPECT_EQ(boundsText(*s.find("speed")), "> 0");
  EXPECT_EQ(boundsText(*s.find("count")), "[1, 9]");
  const std::string table = markdownTable(s);
  EXPECT_THAT(table, HasSubstr("| `speed` | number | m/s | `1` | > 0 | a speed |"));
  EXPECT_THAT(table, HasSubstr("| `file` | path |  | required |  | a file |"));
  EXPECT_THAT(table, HasSubstr("| `mode` | one of slow, fast |  | `fast` |  | how fast |"));
  // The nested section follows with its keys prefixed.
  EXPECT_THAT(table, HasSubstr("| `inner.gain` | number | 1/s | `2.5` | >= 0 | a gain |"));
}

TEST(Schema, ExactlyOneKeyOfAOneOfSection) {
  Schema s("goal", "one of two");
  SchemaField a, b;
  a.key = "reach";
  a.kind = ValueKind::Any;
  b.key = "hold";
  b.kind = ValueKind::Any;
  s.add(a);
  s.add(b);
  s.setExactlyOne(true);
  EXPECT_NO_THROW(s.validate(ConfigNode::loadString("reach: 1\n")));
  EXPECT_THROW(s.validate(ConfigNode::loadString("reach: 1\nhold: 2\n")), ConfigError);
  EXPECT_THROW(s.validate(ConfigNode::loadString("{}\n")), ConfigError);
  EXPECT_THROW(s.add(a), Error);  // a key declared twice
}

TEST(ConfigNode, WithoutHidesKeysFromEveryLookup) {
  const ConfigNode n = ConfigNode::loadString("type: com\nweight: 3\n", "t.yaml");
  const ConfigNode v = n.without({"type"});
  EXPECT_FALSE(v.has("type"));
  EXPECT_FALSE(v["type"].isDefined());
  EXPECT_EQ(v.keys(), std::vector<std::string>{"weight"});
  EXPECT_EQ(v.size(), 1u);
  EXPECT_NO_THROW(v.checkKeys({"weight"}));
  EXPECT_THROW(n.checkKeys({"weight"}), ConfigError);
  EXPECT_EQ(v["weight"].as<double>(), 3);
}

}  // namespace
}  // namespace mrqp

namespace mrqp {
namespace {

TEST(ConfigNodeSet, AnIndexSetsOneElementOfAList) {
  ConfigNode n =
      ConfigNode::loadString("box: {position: [0.42, 0.0], poses: [{x: 1}]}\n", "s.yaml");
  n.set("box.position[1]", "0.03");
  n.set("box.poses[0].x", "2");
  EXPECT_EQ(n["box"]["position"].as<Eigen::Vector2d>(), Eigen::Vector2d(0.42, 0.03));
  EXPECT_EQ(n["box"]["poses"][0]["x"].as<double>(), 2.0);
  EXPECT_THROW(n.set("box.position[2]", "1"), ConfigError);  // no such element
  EXPECT_THROW(n.set("box.position[x]", "1"), ConfigError);
  EXPECT_THROW(n.set("box.size[0]", "1"), ConfigError);  // no list there
}

}  // namespace
}  // namespace mrqp
