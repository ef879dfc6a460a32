// The contact-event schema: a valid file, and located errors for everything else.

#include <gtest/gtest.h>

#include "mocap_test_util.hpp"
#include "mrqp/mocap/contact_events.hpp"

namespace mrqp {
namespace {

using testing::messageOf;

ContactEventFile parse(const std::string& yaml) {
  return parseContactEvents(ConfigNode::loadString(yaml, "events.yaml"));
}

TEST(ContactEvents, ParsesEveryPair) {
  const ContactEventFile f = parse(R"(# a comment
motion: box_lift.bvh
initial:
  - {pair: robot-environment, link: LeftFoot, environment: ground}
  - {pair: object-environment, object: box, surface: Bottom, environment: ground}
events:
  - {time: 3.10, type: make,  pair: robot-object, link: LeftHand,  object: box, surface: Left}
  - {time: 3.10, type: make,  pair: robot-object, link: RightHand, object: box, surface: Right}
  - {time: 3.20, type: break, pair: object-environment, object: box, surface: Bottom, environment: ground}
  - {time: 7.50, type: break, pair: robot-environment, link: RightFoot, environment: ground}
  - {time: 9.00, type: make, pair: object-environment, object: box, surface: Bottom, environment: table, environment_surface: Top}
)");
  EXPECT_EQ(f.motion, "box_lift.bvh");
  ASSERT_EQ(f.initial.size(), 2u);
  ASSERT_EQ(f.events.size(), 5u);
  const ContactEvent& e = f.events[0];
  EXPECT_EQ(e.pair, ContactPair::RobotObject);
  EXPECT_TRUE(e.isMake());
  EXPECT_EQ(e.firstSurface(), "LeftHand");
  EXPECT_EQ(e.secondSurface(), "Left");
  EXPECT_EQ(e.location.rfind("events.yaml:7:", 0), 0u) << e.location;
  EXPECT_EQ(f.events[2].firstSurface(), "Bottom");
  EXPECT_EQ(f.events[3].type, ContactEventType::Break);
  EXPECT_EQ(f.events[4].secondSurface(), "Top");
  // formatContactEvents writes what parseContactEvents reads.
  const ContactEventFile again = parse(formatContactEvents(f, "header"));
  ASSERT_EQ(again.events.size(), f.events.size());
  for (std::size_t i = 0; i < f.events.size(); ++i)
    EXPECT_EQ(again.events[i].describe(), f.events[i].describe());
}

struct BadCase {
  const char* name;
  const char* yaml;
  const char* where;
  const char* what;
};

class BadContactEvents : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadContactEvents, AreConfigErrorsWithTheirLine) {
  const BadCase& c = GetParam();
  const std::string msg = messageOf<ConfigError>([&] { parse(c.yaml); });
  EXPECT_NE(msg.find(c.where), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadContactEvents,
    ::testing::Values(
        BadCase{"Unsorted",
                "events:\n  - {time: 2, type: make, pair: robot-object, link: LeftHand, object: "
                "box, surface: Left}\n"
                "  - {time: 1, type: break, pair: robot-object, link: LeftHand, object: box, "
                "surface: Left}\n",
                "events.yaml:3", "sorted by time"},
        BadCase{"UnknownLink",
                "events:\n  - {time: 1, type: make, pair: robot-object, link: LeftPaw, object: "
                "box, surface: Left}\n",
                "events.yaml:2", "unknown robot surface 'LeftPaw'"},
        BadCase{"BadType",
                "events:\n  - {time: 1, type: maybe, pair: robot-object, link: LeftHand, object: "
                "box, surface: Left}\n",
                "events.yaml:2", "expected one of make, break"},
        BadCase{"BadPair",
                "events:\n  - {time: 1, type: make, pair: robot-robot, link: LeftHand}\n",
                "events.yaml:2", "robot-environment"},
        BadCase{"KeyOfAnotherPair",
                "events:\n  - {time: 1, type: make, pair: robot-environment, link: LeftFoot, "
                "object: box, environment: ground}\n",
                "events.yaml:2", "takes no 'object'"},
        BadCase{
            "MissingSurface",
            "events:\n  - {time: 1, type: make, pair: robot-object, link: LeftHand, object: box}\n",
            "events.yaml:2", "surface"},
        BadCase{"NegativeTime",
                "events:\n  - {time: -1, type: make, pair: robot-environment, link: LeftFoot, "
                "environment: ground}\n",
                "events.yaml:2", "time >= 0"},
        BadCase{"UnknownKey",
                "events:\n  - {time: 1, type: make, pair: robot-environment, link: LeftFoot, "
                "environment: ground, colour: red}\n",
                "events.yaml:2", "unknown key 'colour'"},
        BadCase{"InitialWithTime",
                "initial:\n  - {time: 1, pair: robot-environment, link: LeftFoot, environment: "
                "ground}\nevents: []\n",
                "events.yaml:2", "no time or type"},
        BadCase{"UnknownTopLevelKey", "evnts: []\n", "events.yaml:1", "unknown key 'evnts'"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ContactEvents, LoadsTheShippedFiles) {
  for (const char* name : {"box_lift", "door_open", "bag_retrieval"}) {
    const auto events =
        loadContactEvents(testing::demosDir() / (std::string(name) + ".events.yaml"));
    EXPECT_FALSE(events.empty()) << name;
  }
}

}  // namespace
}  // namespace mrqp
