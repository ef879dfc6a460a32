#include "mrqp/control/object_kind.hpp"

namespace mrqp {

const std::vector<std::string>& commonObjectKeys() {
  static const std::vector<std::string> keys{
      "kind", "position", "rpy", "yaw", "on", "friction", "controller_mass", "controller_com"};
  return keys;
}

}  // namespace mrqp
