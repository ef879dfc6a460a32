#pragma once
/// @file
/// Helpers shared by the mocap tests: fixture paths, the mocap plugins, error matching.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "mrqp/config/config.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/registry.hpp"

namespace mrqp::testing {

/// A file of tests/mocap/fixtures.
inline std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(MRQP_MOCAP_FIXTURES) / name;
}
/// The project's demos/ folder.
inline std::filesystem::path demosDir() {
  return std::filesystem::path(MRQP_SOURCE_DIR) / "demos";
}

/// A registry holding the three mocap source plugins of the build tree.
inline PluginRegistry& mocapRegistry() {
  static PluginRegistry registry;
  static const bool loaded = [] {
    for (const char* name : {"mocap_bvh", "mocap_mvnx", "mocap_synthetic"}) registry.load(name);
    return true;
  }();
  (void)loaded;
  return registry;
}

/// Creates a mocap source from YAML text.
inline std::unique_ptr<MocapSource> createSource(const std::string& yaml) {
  return mocapRegistry().createMocapSource(ConfigNode::loadString(yaml, "test.yaml"));
}

/// The message of the exception of type E that `f` throws (fails the test if none).
template <class E, class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception thrown";
  return {};
}

}  // namespace mrqp::testing
