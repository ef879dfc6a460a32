#pragma once
/// @file
/// The world of the multi-robot QP: entities and the contacts between them.

#include <optional>
#include <string>
#include <vector>

#include "mrqp/control/contact.hpp"
#include "mrqp/control/entity.hpp"

namespace mrqp {

/// Entities and contacts. Adding or removing either (or moving an entity in or out of the
/// QP) changes the topology version, which makes the controller rebuild its layout.
class World {
 public:
  /// Adds an entity; throws Error when the name is taken.
  int addEntity(Entity entity);
  int numEntities() const { return static_cast<int>(entities_.size()); }
  Entity& entity(int i) { return entities_[static_cast<std::size_t>(i)]; }
  const Entity& entity(int i) const { return entities_[static_cast<std::size_t>(i)]; }
  std::optional<int> findEntity(std::string_view name) const;
  /// Index of entity `name`; throws Error listing the entities when absent.
  int entityId(std::string_view name) const;

  /// Adds a contact (names resolved now; throws Error naming what is unknown) with its
  /// anchor latched from the current state; returns its index. Without a name it is called
  /// "surfaceA/entityB", or "entityA:surfaceA/entityB" when that is taken.
  int addContact(const ContactSpec& spec);
  /// Removes a contact by index (later indices shift down).
  void removeContact(int index);
  /// Removes a contact by name; false when there is none.
  bool removeContact(std::string_view name);
  const std::vector<Contact>& contacts() const { return contacts_; }
  const Contact& contact(int i) const { return contacts_[static_cast<std::size_t>(i)]; }
  std::optional<int> findContact(std::string_view name) const;
  /// Moves the anchor of contact `i` by `offset` in A's surface frame: the no-slip
  /// constraint then draws A there (e.g. a few mm into an object, so that position-
  /// controlled hands squeeze it).
  void shiftContactAnchor(int i, const Eigen::Vector3d& offset);
  /// Latches the anchor of contact `i` again from the current states (after an entity's
  /// state was re-estimated or sensed: the contact then holds A where it now is), keeping
  /// the shift shiftContactAnchor gave it.
  void relatchContact(int i);
  /// Changes the least normal force of contact `i` (a topology change: rows may appear).
  void setContactMinNormalForce(int i, double force);
  /// Ramps the bound on each of contact `i`'s generator weights (N) from `from` to `to` over
  /// `duration` seconds of world time from now (updateDynamics applies it every tick; no
  /// topology change). With `uncap` the bound becomes infinite once it reaches `to`. A zero
  /// duration sets the end value at once.
  void rampContactWeights(int i, double from, double to, double duration, bool uncap);
  /// Ramps contact `i`'s least normal force from its current value to `force` over
  /// `duration` (a topology change when its row must appear).
  void rampContactMinNormalForce(int i, double force, double duration);
  /// Whether a force ramp of contact `i` is still under way.
  bool contactRamping(int i) const;
  /// Ends every loading ramp under way (a weight ramp that uncaps at its end) at once: the
  /// bound goes now. Returns the contacts' names (none: nothing was loading).
  std::vector<std::string> endLoadRamps();
  /// Ends contact `i`'s weight ramp, whichever way it went: its weights are unbounded again.
  void freeContactWeights(int i);
  /// Whether a contact takes part in the QP (both entities in it, or fixed).
  bool contactInQp(int i) const;
  /// True when only one side of contact `i` is planned: the other is an object left out of the
  /// QP (single-robot mode). The planned side still gets the contact's forces (a grip on
  /// something the controller does not model) but no kinematic rows.
  bool contactOneSided(int i) const;
  /// Whether a contact joins entity `e` to an environment entity (a box on the floor).
  bool restsOnEnvironment(int e) const;

  /// Marks the topology changed (e.g. after Entity::setInQp).
  void touch() { ++version_; }
  unsigned long topologyVersion() const { return version_; }

  /// Recomputes every entity's dynamics (computeAllTerms) and every contact's kinematics
  /// at the current states. No allocation.
  void updateDynamics();
  const ContactKinematics& contactKinematics(int i) const {
    return kinematics_[static_cast<std::size_t>(i)];
  }

  /// Combined CoM of `entities`, its velocity and bias acceleration (after updateDynamics).
  void combinedCom(const std::vector<int>& entities, Eigen::Vector3d& com,
                   Eigen::Vector3d* vel = nullptr, Eigen::Vector3d* bias = nullptr) const;
  /// World placement of surface `surface` of entity `entity` (after updateDynamics).
  const SE3& surfacePlacement(int entity, int surface) const;

  double time() const { return time_; }
  void setTime(double t) { time_ = t; }

 private:
  void updateContact(int i);
  void carryHeldObjects();
  void applyContactRamps();

  std::vector<Entity> entities_;
  std::vector<Contact> contacts_;
  std::vector<ContactKinematics> kinematics_;
  Eigen::VectorXd carryQ_, carryV_;  // workspace of carryHeldObjects()
  unsigned long version_ = 0;
  double time_ = 0;
};

}  // namespace mrqp
