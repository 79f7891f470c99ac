#pragma once

#include <softgrain/io/output_directory.h>

#include <deal.II/base/timer.h>

#include <string>
#include <vector>

namespace softgrain
{
  /// A run's checkpoint on disk: two generations (checkpoint.bin, the newest, and
  /// checkpoint.previous.bin) of an opaque payload, each behind a header with its
  /// length and CRC-32. A new one is written to a temporary file and fsync'ed, the
  /// newest becomes the previous, the temporary file the newest (two renames, then an
  /// fsync of the folder), so that a kill at any moment leaves at least one complete
  /// generation. Reading takes the newest one whose length and checksum hold, and
  /// says which ones it rejected and why.
  class CheckpointFile
  {
  public:
    static constexpr const char *newest_name   = "checkpoint.bin";
    static constexpr const char *previous_name = "checkpoint.previous.bin";
    /// The layout of the state in the payload, in the header: raise it whenever a
    /// serialize() of the state's classes changes, so that an older checkpoint is
    /// refused by name instead of misread.
    static constexpr unsigned int state_layout = 2;

    /// Writes @p payload as the newest generation in @p folder.
    static void
    write(const OutputDirectory &folder, const std::string &payload);

    struct Loaded
    {
      std::string              payload;
      std::string              file;     ///< the file it came from
      std::vector<std::string> rejected; ///< "file: why" of the newer ones not used
    };

    /// The newest valid generation in the folder @p path. Throws InputError naming
    /// every file and why it cannot be used when there is none.
    static Loaded
    read_newest(const std::string &path);

    /// What ties a checkpoint to its run's parameters: the text of parameters.prm
    /// without its 'Output directory' line (a folder may be moved or renamed).
    static std::string
    parameters_key(const std::string &parameters_prm);

    /// Whether the folder @p path holds a checkpoint file of either generation.
    static bool
    exists_in(const std::string &path);
  };

  /// When a run writes a checkpoint between two steps: every @p interval seconds of
  /// wall time (0: never between steps), and as soon as a stop is requested
  /// (base/interruption).
  class CheckpointSchedule
  {
  public:
    explicit CheckpointSchedule(double interval);
    /// whether one is due now
    bool
    due() const;
    /// one was written: the interval starts again
    void
    written();

  private:
    double        interval;
    dealii::Timer since_last;
  };
} // namespace softgrain
