#pragma once

#include <chrono>

namespace softgrain
{
  /// Wall seconds since construction or the last restart(), from the steady clock.
  /// For the per-body phase times: dealii::Timer also reads the CPU time
  /// (getrusage, a system call) on every start and read, which at N_p = 1500 (a few
  /// timers per body and Newton iteration) was ~3 % of a run.
  class WallClock
  {
  public:
    WallClock()
        : start(std::chrono::steady_clock::now())
    {
    }

    double
    seconds() const
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
    }

    void
    restart()
    {
      start = std::chrono::steady_clock::now();
    }

  private:
    std::chrono::steady_clock::time_point start;
  };
} // namespace softgrain
