#pragma once
/// @file
/// The exception types of mrqp. Every message names where the problem is (file, line,
/// element or key) and what was expected, so that it can be shown to a user as it is.

#include <stdexcept>
#include <string>

namespace mrqp {

/// Base of every error mrqp throws on bad input or misuse.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  ~Error() override;
};

/// A robot or object model could not be loaded (URDF, surfaces file, meshes).
class ModelError : public Error {
 public:
  using Error::Error;
  ~ModelError() override;
};

/// A configuration file or value is wrong (YAML syntax, unknown key, bad value).
class ConfigError : public Error {
 public:
  using Error::Error;
  ~ConfigError() override;
};

/// A plugin could not be found, loaded, or registered.
class PluginError : public Error {
 public:
  using Error::Error;
  ~PluginError() override;
};

/// A data file (motion capture, QP dump, log) is malformed.
class DataError : public Error {
 public:
  using Error::Error;
  ~DataError() override;
};

}  // namespace mrqp
