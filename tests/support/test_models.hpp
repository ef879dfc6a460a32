#pragma once
/// @file
/// Models for tests and benchmarks: random trees exercising every joint kind, pendulum
/// chains, and the paths of the project's and the shared real models.

#include <filesystem>
#include <optional>
#include <random>
#include <string>

#include "mrqp/model/model.hpp"

namespace mrqp::testing {

/// A random tree of `numJoints` moving joints (every revolute axis kind, prismatic,
/// continuous) with fixed links carrying mass interleaved, random placements and inertias.
Model randomTree(std::mt19937& rng, int numJoints, bool floating);

/// A planar chain of `n` links on revolute-Y joints hanging from a fixed base; link length
/// `length`, mass `mass` at the link centre with a rod-like inertia.
Model pendulumChain(int n, double length = 0.3, double mass = 1.0);

/// A free-floating solid ball (collision and visual sphere) of `mass` and `radius`.
Model ball(double mass, double radius);

/// The project's humanoid robot module (models/mrqp_humanoid/robot.yaml).
std::filesystem::path humanoidModule();
/// Loads the project's humanoid.
Model loadHumanoid();

/// JVRC-1's URDF in ../shared/data, or nullopt when the folder is absent (tests skip then).
std::optional<std::filesystem::path> jvrc1Urdf();
/// TALOS's `talos_reduced.urdf` in ../shared/data, or nullopt when absent (tests skip then).
std::optional<std::filesystem::path> talosUrdf();
/// The message tests print when they skip for lack of ../shared.
std::string sharedDataSkipReason();

}  // namespace mrqp::testing
