#pragma once

#include <string>

namespace softgrain
{
  /// The folder a run writes into. Nothing is created until create() is called, which
  /// scenes do only after all input has been validated; every file is written to a
  /// temporary name first and renamed, so a file from an earlier run is never left
  /// half overwritten.
  class OutputDirectory
  {
  public:
    explicit OutputDirectory(const std::string &path);

    /// Creates the folder (and parents). Throws InputError if that is impossible.
    void
    create() const;

    /// Path of a file inside the folder.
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

  private:
    std::string directory;
  };
} // namespace softgrain
