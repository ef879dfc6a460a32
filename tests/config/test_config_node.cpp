// Reading YAML into ConfigNodes: a key given twice in one map is an error naming both places
// (yaml-cpp would keep both and every lookup would see the first), at any depth.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mrqp/config/config.hpp"
#include "mrqp/error.hpp"

namespace mrqp {
namespace {

using ::testing::HasSubstr;

std::string loadError(const std::string& text) {
  try {
    ConfigNode::loadString(text, "scenario.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigNode, AKeyGivenTwiceIsNamedWithBothLines) {
  EXPECT_THAT(loadError("duration: 5\nscenario: a\nduration: 7\n"),
              HasSubstr("scenario.yaml:3:1: key 'duration' is given twice (first at line 1, "
                        "column 1)"));
  // In a nested map and in a map inside a list.
  EXPECT_THAT(loadError("sim:\n  dt: 0.001\n  backend: ode\n  dt: 0.002\n"),
              HasSubstr("scenario.yaml:4:3: key 'dt' is given twice (first at line 2"));
  EXPECT_THAT(loadError("tasks:\n  - {type: com, weight: 1, weight: 2}\n"),
              HasSubstr("key 'weight' is given twice"));
  // The same key in two different maps is fine.
  EXPECT_EQ(loadError("a: {x: 1}\nb: {x: 2}\nc: [{x: 1}, {x: 2}]\n"), "");
  EXPECT_EQ(ConfigNode::loadString("a: {x: 1}\nb: {x: 2}\n", "s.yaml")["b"]["x"].as<int>(), 2);
}

}  // namespace
}  // namespace mrqp
