#pragma once
// The simulator's mirror of the world: one simulated entity per world entity except the
// ground, with the servo gains, springs and frictions the scenario gives them.

#include <memory>
#include <vector>

#include "mrqp/run/scenario.hpp"
#include "mrqp/sim/simulator.hpp"

namespace mrqp {

/// A simulator holding every entity of the scenario's world but the ground.
struct SimMirror {
  std::unique_ptr<Simulator> sim;
  std::vector<int> index;  ///< World entity -> simulated entity (-1 for the ground).
};

/// Builds the scenario's simulator (sim.backend) from the world's current state.
SimMirror buildSimulator(Scenario& scenario);

}  // namespace mrqp
