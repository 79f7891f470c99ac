#include <softgrain/base/exceptions.h>
#include <softgrain/io/output_directory.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace softgrain
{
  OutputDirectory::OutputDirectory(const std::string &path)
      : directory(path.empty() ? std::string(".") : path)
  {
  }

  void
  OutputDirectory::create() const
  {
    std::error_code ec;
    std::filesystem::create_directories(directory, ec);
    if (ec || !std::filesystem::is_directory(directory))
      throw InputError("parameter 'Output directory': cannot create '" + directory +
                       "' (" + ec.message() + ")");
  }

  std::string
  OutputDirectory::file(const std::string &name) const
  {
    return (std::filesystem::path(directory) / name).string();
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
    std::filesystem::rename(temporary, target, ec);
    if (ec)
      throw SolverFailure("cannot rename '" + temporary + "' to '" + target +
                          "': " + ec.message());
  }
} // namespace softgrain
