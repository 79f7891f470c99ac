#pragma once

#include <stdexcept>
#include <string>

namespace softgrain
{
  /// Bad user input (unknown or out-of-range parameter, unreadable file, a setting the
  /// scene cannot use). The message names the parameter; main() prints it and exits
  /// with status 2 before anything in the output directory is touched.
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// A numerical failure that step cutting could not recover from (exit status 1).
  class SolverFailure : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// The human-readable part of an exception: for deal.II exceptions only the
  /// additional information (what ParameterHandler says about the entry), without the
  /// file/line/stack boilerplate.
  std::string
  exception_message(const std::exception &exc);
} // namespace softgrain
