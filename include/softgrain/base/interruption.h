#pragma once

#include <string>

namespace softgrain
{
  /// SIGINT and SIGTERM as a request to stop: the handlers only note the signal, and
  /// the time-step loops ask between two steps and throw Interrupted, so a run stops
  /// with its current step finished and its results so far written. A second signal
  /// acts at once (the handlers give the signal back its default action).
  namespace interruption
  {
    /// Installs the handlers (a run does, just before it starts).
    void
    install();

    /// the signal that asked the run to stop, 0 if none
    int
    requested();

    /// Throws Interrupted naming where the run is (@p where: "level 3, after 120 of
    /// its steps") if a signal asked the run to stop.
    void
    stop_if_requested(const std::string &where);
  } // namespace interruption
} // namespace softgrain
