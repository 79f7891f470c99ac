#include <softgrain/base/exceptions.h>
#include <softgrain/io/checkpoint_file.h>
#include <softgrain/io/output_directory.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

namespace softgrain
{
  namespace
  {
    namespace fs = std::filesystem;

    /// what runs wrote before run_files.txt listed them (the older versions' names)
    const std::vector<std::string> unlisted_run_files = {"statistics.csv",
                                                         "summary.json",
                                                         "parameters.prm",
                                                         "convergence.csv",
                                                         "sample.csv",
                                                         "shapes.csv",
                                                         "hertz_pressure.csv",
                                                         "solution.pvd",
                                                         "snapshot_first.csv",
                                                         "snapshot_last.csv",
                                                         "box_first.csv",
                                                         "box_last.csv"};

    /// a name inside the folder: relative, without ".." (a damaged list removes
    /// nothing outside it)
    bool
    inside(const fs::path &name)
    {
      if (name.empty() || name.is_absolute())
        return false;
      for (const auto &part : name)
        if (part == "..")
          return false;
      return true;
    }
  } // namespace

  OutputDirectory::OutputDirectory(const OutputParameters &parameters)
      : directory(parameters.directory.empty() ? std::string(".") : parameters.directory)
      , overwrite(parameters.overwrite)
  {
  }

  void
  OutputDirectory::create() const
  {
    std::error_code ec;
    fs::create_directories(directory, ec);
    if (ec || !fs::is_directory(directory, ec))
      throw InputError("parameter 'Output directory': cannot create '" + directory +
                       "' (" + ec.message() + ")");
    listed.clear();
    // another run's files: the ones its list names. An older version's run (no list)
    // is recognised by its file names, but only to refuse: without a list nothing is
    // known to be the run's, so nothing is removed (its files of the same names are
    // replaced as this run writes them)
    const fs::path           manifest = fs::path(directory) / manifest_name;
    std::vector<std::string> theirs;
    const bool               listed_run = fs::exists(manifest, ec);
    if (listed_run)
      {
        std::ifstream in(manifest);
        for (std::string name; std::getline(in, name);)
          if (inside(name))
            theirs.push_back(name);
        theirs.push_back(manifest_name);
      }
    else
      for (const auto &name : unlisted_run_files)
        if (fs::exists(fs::path(directory) / name, ec))
          theirs.push_back(name);
    if (theirs.empty())
      return;
    if (!overwrite)
      throw InputError(
          "'Output directory' = '" + directory + "' holds the files of another run (" +
          theirs.front() + ", ...): set Output/Overwrite = true to replace them, " +
          (CheckpointFile::exists_in(directory)
               ? "go on with that run by 'softgrain --resume " + directory + "', "
               : std::string()) +
          "or choose another folder");
    if (!listed_run)
      return;
    // files first, then the folders they were in (deepest first), if left empty
    std::vector<fs::path> folders;
    for (const auto &name : theirs)
      {
        const fs::path path = fs::path(directory) / name;
        if (fs::is_directory(path, ec))
          folders.push_back(path);
        else
          fs::remove(path, ec);
        fs::remove(path.string() + ".tmp", ec);
      }
    std::sort(folders.rbegin(), folders.rend());
    for (const auto &folder : folders)
      if (fs::is_empty(folder, ec))
        fs::remove(folder, ec);
  }

  void
  OutputDirectory::reopen() const
  {
    std::error_code ec;
    if (!fs::is_directory(directory, ec))
      throw InputError("'" + directory + "' is not a folder of a run");
    listed.clear();
    std::ifstream in((fs::path(directory) / manifest_name).string());
    for (std::string name; std::getline(in, name);)
      if (inside(name))
        listed.insert(name);
  }

  std::string
  OutputDirectory::file(const std::string &name) const
  {
    if (listed.insert(name).second)
      {
        // appended, so that a run killed at any moment leaves a list of what it wrote
        std::ofstream out((fs::path(directory) / manifest_name).string(), std::ios::app);
        out << name << '\n';
        if (!out)
          throw SolverFailure("cannot write '" +
                              (fs::path(directory) / manifest_name).string() + "'");
      }
    return (fs::path(directory) / name).string();
  }

  void
  OutputDirectory::write_atomically(const std::string &name,
                                    const std::string &content) const
  {
    const std::string target    = file(name);
    const std::string temporary = target + ".tmp";
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      out << content;
      out.close();
      if (!out)
        throw SolverFailure("cannot write '" + temporary + "'");
    }
    std::error_code ec;
    fs::rename(temporary, target, ec);
    if (ec)
      throw SolverFailure("cannot rename '" + temporary + "' to '" + target +
                          "': " + ec.message());
  }
} // namespace softgrain
