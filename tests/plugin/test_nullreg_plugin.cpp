// An entry point whose registration function is null.
#include "mrqp/plugin/plugin.hpp"

extern "C" __attribute__((visibility("default"))) const mrqp::PluginEntry* mrqp_plugin_entry() {
  static const mrqp::PluginEntry entry{mrqp::kPluginAbiVersion, "test_nullreg", nullptr,
                                       MRQP_BUILD_FACTS};
  return &entry;
}
