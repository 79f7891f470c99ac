#pragma once

#include <softgrain/base/shortened_text.h>

#include <map>
#include <string>
#include <vector>

namespace softgrain
{
  /// The parameter files of a run, the file and every file it includes, read and
  /// checked before deal.II parses them. deal.II follows `include` lines by itself and
  /// has no guard against a cycle (a file that includes itself recurses until the
  /// stack overflows), reads a directory as an empty file, passes a NUL byte into its
  /// messages and calls a byte-order mark an unparsable line. The scan throws
  /// InputError naming the file and line for each of these, and keeps the subsection
  /// path of every line, so that deal.II's messages, which name only an entry's last
  /// component, can be given the full parameter path.
  class ParameterFile
  {
  public:
    /// Reads @p filename and, recursively, its includes (names as deal.II opens them:
    /// relative to the working directory). Throws InputError on an unreadable file, a
    /// directory, a NUL byte, a byte-order mark, an include cycle, includes nested
    /// deeper than max_include_depth, or an `include` without a file name.
    static ParameterFile
    scan(const std::string &filename);

    /// whether some file sets `Scene` outside any subsection
    bool
    sets_scene() const
    {
      return scene_set;
    }

    /// The statement at @p line (1-based) of @p file as deal.II names the file: its
    /// subsection path ("Finite element/Polynomial degree" for a set line), the
    /// parameter's name and value for a set line. Empty if unknown.
    struct Statement
    {
      std::string path;  ///< the subsections, "A/B" (empty at the top)
      std::string name;  ///< set lines: the entry's name
      std::string value; ///< set lines: the value as written
    };
    Statement
    statement(const std::string &file, unsigned int line) const;

    /// "file:line" of the last line that sets the parameter @p full_path
    /// ("Subsection/Name"), empty if no file sets it
    std::string
    location(const std::string &full_path) const;

    /// @p message with the location of the first parameter it names that a file sets
    /// put in front ("file:line: message"); unchanged if it names none or already
    /// starts with a location
    std::string
    located(const std::string &message) const;

    static constexpr unsigned int max_include_depth = 32;

  private:
    void
    read(const std::string        &file,
         std::vector<std::string> &subsections,
         std::vector<std::string> &include_chain,
         std::vector<std::string> &include_names);

    std::map<std::string, std::vector<Statement>> statements;
    std::map<std::string, std::string>            set_at; ///< full path -> file:line
    bool                                          scene_set = false;
  };
} // namespace softgrain
