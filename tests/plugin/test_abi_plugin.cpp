// Reports an ABI version this mrqp does not have.
#include "mrqp/plugin/plugin.hpp"

static void registerNothing(mrqp::PluginRegistrar&) {}

extern "C" __attribute__((visibility("default"))) const mrqp::PluginEntry* mrqp_plugin_entry() {
  static const mrqp::PluginEntry entry{mrqp::kPluginAbiVersion + 998, "test_abi", &registerNothing};
  return &entry;
}
