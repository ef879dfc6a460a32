#include "mrqp/error.hpp"

namespace mrqp {

// Out-of-line destructors give each type one home for its vtable and type info, so that
// an exception thrown inside a plugin is caught by type in the application.
Error::Error(const std::string& message) : std::runtime_error(message) {}
Error::~Error() = default;
ModelError::~ModelError() = default;
ConfigError::~ConfigError() = default;
PluginError::~PluginError() = default;
DataError::~DataError() = default;

}  // namespace mrqp
