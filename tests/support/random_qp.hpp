#pragma once
/// @file
/// Random convex QPs with known structure, for solver tests and benchmarks.

#include <random>
#include <vector>

#include "mrqp/qp/qp_problem.hpp"

namespace mrqp::testing {

/// Shape of a random feasible QP.
struct RandomQpOptions {
  int n = 20;                    ///< Variables.
  int numEq = 3;                 ///< Equality rows.
  int numIneq = 20;              ///< Two-sided inequality rows.
  double activeFraction = 0.3;   ///< Fraction of inequality sides active at the optimum.
  bool degenerate = false;       ///< Add rows active at the optimum with zero multiplier, and
                                 ///< duplicated active rows.
  bool redundantEq = false;      ///< Add equality rows that are linear combinations of others.
  bool tightBounds = false;      ///< Some variables with xl == xu, some rows with l == u.
  double conditionNumber = 1e3;  ///< Condition number of H.
};

/// A feasible QP built around a chosen KKT point, so the optimum is known to exist.
QpProblem randomFeasibleQp(std::mt19937& rng, const RandomQpOptions& options);
/// As above, also returning the optimum x* the problem was built around (unique, H ≻ 0).
QpProblem randomFeasibleQp(std::mt19937& rng, const RandomQpOptions& options,
                           Eigen::VectorXd& optimum);

/// A QP whose constraints have no common point (e.g. contradictory rows), n variables.
QpProblem randomInfeasibleQp(std::mt19937& rng, int n);

/// A sequence of `steps` slowly varying whole-body-control-shaped QPs, as a control loop sees:
/// n variables, numEq equality rows, numIneq inequality rows of which about numActive active,
/// variable bounds on the last n/3 variables (contact-force-like, ≥ 0).
std::vector<QpProblem> wbcSequence(std::mt19937& rng, int n, int numEq, int numIneq, int numActive,
                                   int steps);

/// A block-sparse QP of `entities` blocks of `perEntity` variables each, coupled by a few
/// shared rows (as contacts couple a robot and the objects it touches).
QpProblem blockSparseQp(std::mt19937& rng, int entities, int perEntity);

}  // namespace mrqp::testing
