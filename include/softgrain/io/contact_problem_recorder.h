#pragma once

#include <softgrain/contact/contact_problem_file.h>
#include <softgrain/io/output_directory.h>

#include <string>

namespace softgrain
{
  /// Writes a run's contact problems into its output folder, contact_problems/, one
  /// file per chosen solve (contact_problem_file.h): every `every`-th contact solve from
  /// level `from_level` on, counted from there (the first one is written). Asked for on
  /// the command line (`softgrain --write-contact-problems N [--from-level L]`), not
  /// in the prm file: it changes what a run writes, not what it computes. Checkpoints
  /// do not know it, so a resumed run writes only if asked again, and numbers its
  /// solves from the resume on.
  class ContactProblemRecorder
  {
  public:
    struct Settings
    {
      unsigned int every      = 0; ///< 0: nothing is written
      unsigned int from_level = 1; ///< the first level (1-based) whose solves count
    };

    static constexpr const char *folder_name = "contact_problems";

    ContactProblemRecorder(const OutputDirectory &folder, const Settings &settings);

    /// the level (1-based) whose steps come next
    void
    set_level(unsigned int level);

    /// Counts a solve about to be made; whether it is to be written.
    bool
    next_solve();

    /// Writes @p recorded (its level and solve number set here) as
    /// contact_problems/level-LLL-solve-NNNNNNN.bin.
    void
    write(RecordedContactProblem recorded);

    unsigned int
    written() const
    {
      return n_written;
    }

  private:
    const OutputDirectory &folder;
    Settings               settings;
    unsigned int           level     = 0;
    unsigned int           counted   = 0; ///< solves counted since from_level
    unsigned int           n_written = 0;
    bool                   created   = false;
  };
} // namespace softgrain
