#pragma once
/// @file
/// The scenes of the golden-image tests and of the preview tool: the project humanoid at
/// rest, the humanoid holding a box, and JVRC-1 from ../shared.

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "mrqp/model/model.hpp"
#include "mrqp/sim/renderer.hpp"

namespace mrqp::testing {

/// The project humanoid, loaded once per process.
std::shared_ptr<const Model> humanoidModel();

/// half_sitting with `overrides` (joint name → value) applied and the base height chosen so
/// that the lower of the two soles lies on z = 0.
Eigen::VectorXd humanoidConfiguration(const std::map<std::string, double>& overrides = {});

/// The humanoid at rest (half_sitting), with `overrides` applied.
Scene humanoidScene(const std::map<std::string, double>& overrides = {});

/// Arms forward around a brown 0.3 × 0.25 × 0.25 m box held in front of the chest.
Scene boxHoldScene();

/// A box object: a floating root link with one Box visual.
std::shared_ptr<const Model> boxModel(const Eigen::Vector3d& size, const Eigen::Vector4d& rgba);

/// Cameras of the goldens: front-left and left side views of a standing humanoid.
Camera frontLeftCamera(int width, int height);
Camera sideCamera(int width, int height);

/// JVRC-1 standing on the ground in its zero posture, or nullopt when ../shared is absent.
std::optional<Scene> jvrc1Scene(Renderer& renderer);

}  // namespace mrqp::testing
