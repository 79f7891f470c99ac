#pragma once

#include <ostream>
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

  /// The run was asked to stop (SIGINT, SIGTERM) and stopped between two time steps,
  /// its results so far written (exit status 128 + the signal's number).
  class Interrupted : public std::runtime_error
  {
  public:
    Interrupted(const int signal_number, const std::string &where)
        : std::runtime_error(where)
        , signal(signal_number)
    {
    }
    int signal;
    /// the output folder of a run that wrote a checkpoint when stopped (softgrain
    /// --resume goes on from it); empty: none
    std::string resume_folder;
  };

  /// The exit status of a command that ended with @p exc (2: bad input, 1: a failure),
  /// after its message: @p text, what the exception says.
  inline int
  exit_status_after(const std::exception &exc, const std::string &text, std::ostream &err)
  {
    if (dynamic_cast<const InputError *>(&exc) != nullptr)
      {
        err << "softgrain: input error: " << text << std::endl;
        return 2;
      }
    err << "softgrain: "
        << (dynamic_cast<const SolverFailure *>(&exc) != nullptr ? "failed: " : "error: ")
        << text << std::endl;
    return 1;
  }

  /// The human-readable part of an exception: for deal.II exceptions only the
  /// additional information (what ParameterHandler says about the entry), without the
  /// file/line/stack boilerplate.
  std::string
  exception_message(const std::exception &exc);
} // namespace softgrain
