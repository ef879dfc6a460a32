#pragma once
/// @file
/// Contact events of a demonstration, the paper's eta = (gamma, l, s, t, sigma): which pair
/// of entities touches (gamma), through which surfaces (l, s), when (t) and whether the
/// contact is made or broken (sigma). Schema: docs/mocap.md.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mrqp/config/config.hpp"

namespace mrqp {

/// gamma: the pair of entities a contact joins.
enum class ContactPair : std::uint8_t { RobotEnvironment, RobotObject, ObjectEnvironment };
/// "robot-environment", "robot-object", "object-environment".
const char* toString(ContactPair pair);

/// sigma: make (1) or break (0).
enum class ContactEventType : std::uint8_t { Break = 0, Make = 1 };
/// "make" or "break".
const char* toString(ContactEventType type);

/// The robot-agnostic robot surface names a `link` may take.
const std::vector<std::string>& robotSurfaceNames();

/// One contact event (or, in ContactEventFile::initial, a contact holding at the start).
struct ContactEvent {
  double time = 0;                                   ///< t: demonstration time (s).
  ContactEventType type = ContactEventType::Make;    ///< sigma.
  ContactPair pair = ContactPair::RobotEnvironment;  ///< gamma.
  std::string link;         ///< Robot surface (robot-* pairs): LeftFoot, RightHand, ...
  std::string object;       ///< Object name (robot-object, object-environment).
  std::string environment;  ///< Environment entity (robot-environment, object-environment).
  /// The other entity's surface: the object's (robot-object, object-environment) or the
  /// environment's (robot-environment; empty = its only surface).
  std::string surface;
  /// The environment's surface in an object-environment contact (empty = its only surface).
  std::string environmentSurface;
  std::string location;  ///< file:line:column of the entry, for messages.

  bool isMake() const { return type == ContactEventType::Make; }
  /// The paper's l: the first entity's surface (robot link, or the object's surface).
  const std::string& firstSurface() const {
    return pair == ContactPair::ObjectEnvironment ? surface : link;
  }
  /// The paper's s: the second entity's surface.
  const std::string& secondSurface() const {
    return pair == ContactPair::ObjectEnvironment ? environmentSurface : surface;
  }
  /// A one-line description: "make robot-object RightHand/box:Right at 3.1 s".
  std::string describe() const;
};

/// A contact-event file: the contacts holding at time 0 and the events, sorted by time.
struct ContactEventFile {
  std::string motion;                 ///< `motion:` (the demonstration file), may be empty.
  std::string scene;                  ///< `scene:` (the scene description), may be empty.
  std::vector<ContactEvent> initial;  ///< `initial:` contacts (type make, time 0).
  std::vector<ContactEvent> events;   ///< `events:`, non-decreasing times.
  /// What a detector could not look at (e.g. a hand the recording lacks), for its user;
  /// never read from or written to the file's keys.
  std::vector<std::string> notes;
};

/// Parses a contact-event document. Throws ConfigError with file and line for unknown keys,
/// a key that does not belong to the pair, a missing key, a bad value, or an event earlier
/// than the one before it.
ContactEventFile parseContactEvents(const ConfigNode& root);
/// Reads a contact-event file.
ContactEventFile loadContactEventFile(const std::filesystem::path& file);
/// The events of a contact-event file (sorted by time).
std::vector<ContactEvent> loadContactEvents(const std::filesystem::path& file);
/// YAML text of `file` (one flow map per event), after `headerComment` lines (without '#').
std::string formatContactEvents(const ContactEventFile& file, const std::string& headerComment);

}  // namespace mrqp
