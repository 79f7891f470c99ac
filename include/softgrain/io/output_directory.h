#pragma once

#include <softgrain/io/output_parameters.h>

#include <set>
#include <string>

namespace softgrain
{
  /// The folder a run writes into. Nothing is created until create() is called, which
  /// scenes do only after all input has been validated; every file is written to a
  /// temporary name first and renamed, so a file from an earlier run is never left
  /// half overwritten. Every name the run writes is listed in the folder's
  /// run_files.txt, so that the next run into the folder can remove exactly that set
  /// (Output/Overwrite = true) or refuse to mix with it (false).
  class OutputDirectory
  {
  public:
    /// @p parameters: the folder and whether another run's files are replaced
    explicit OutputDirectory(const OutputParameters &parameters);

    /// Creates the folder (and parents) and clears another run's files from it, or,
    /// without Output/Overwrite, throws InputError if there are any. Throws
    /// InputError if the folder cannot be created.
    void
    create() const;

    /// The folder of a run to resume: it must exist; its run_files.txt is read as the
    /// names listed so far, and nothing is removed. Throws InputError if it is missing.
    void
    reopen() const;

    /// Path of a file inside the folder, which the run is about to write (listed in
    /// run_files.txt).
    std::string
    file(const std::string &name) const;

    /// Writes @p content to file(@p name) through a temporary file and a rename.
    void
    write_atomically(const std::string &name, const std::string &content) const;

    const std::string &
    path() const
    {
      return directory;
    }

    /// the list of a run's files inside its folder
    static constexpr const char *manifest_name = "run_files.txt";

  private:
    std::string directory;
    bool        overwrite;
    /// the names listed so far
    mutable std::set<std::string> listed;
  };
} // namespace softgrain
