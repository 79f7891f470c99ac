#include <softgrain/base/exceptions.h>
#include <softgrain/base/interruption.h>

#include <atomic>
#include <csignal>
#include <signal.h>
#include <string>

namespace softgrain
{
  namespace interruption
  {
    namespace
    {
      // lock-free, so safe to set in a handler and seen by every thread
      std::atomic<int> received{0};
      static_assert(std::atomic<int>::is_always_lock_free);

      extern "C" void
      note(const int signal_number)
      {
        received = signal_number;
      }
    } // namespace

    void
    install()
    {
      received = 0;
      // SA_RESETHAND: the handler acts once, a second Ctrl-C kills at once
      struct sigaction action = {};
      action.sa_handler       = note;
      // SA_RESTART: a write the signal lands in goes on (the handler only notes it)
      action.sa_flags = SA_RESETHAND | SA_RESTART;
      sigemptyset(&action.sa_mask);
      for (const int signal_number : {SIGINT, SIGTERM})
        {
          // a signal the caller ignores (nohup, a shell's background job) stays ignored
          struct sigaction before = {};
          sigaction(signal_number, nullptr, &before);
          if (before.sa_handler != SIG_IGN)
            sigaction(signal_number, &action, nullptr);
        }
    }

    int
    requested()
    {
      return received;
    }

    void
    stop_if_requested(const std::string &where)
    {
      if (received == 0)
        return;
      const std::string name = received == SIGINT ? "SIGINT"
                               : received == SIGTERM
                                   ? "SIGTERM"
                                   : "signal " + std::to_string(received);
      throw Interrupted(received, name + " at " + where);
    }
  } // namespace interruption
} // namespace softgrain
