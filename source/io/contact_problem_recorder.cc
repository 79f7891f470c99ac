#include <softgrain/base/exceptions.h>
#include <softgrain/io/contact_problem_recorder.h>

#include <cstdio>
#include <filesystem>

namespace softgrain
{
  ContactProblemRecorder::ContactProblemRecorder(const OutputDirectory &folder_,
                                                 const Settings        &settings_)
      : folder(folder_)
      , settings(settings_)
  {
  }

  void
  ContactProblemRecorder::set_level(const unsigned int level_)
  {
    level = level_;
  }

  bool
  ContactProblemRecorder::next_solve()
  {
    if (settings.every == 0 || level < settings.from_level)
      return false;
    return counted++ % settings.every == 0;
  }

  void
  ContactProblemRecorder::write(RecordedContactProblem recorded)
  {
    if (!created)
      {
        // listed, so that the next run into the folder removes it with its files
        const std::filesystem::path path = folder.file(folder_name);
        std::error_code             ec;
        std::filesystem::create_directories(path, ec);
        if (ec)
          throw SolverFailure("cannot create '" + path.string() + "': " + ec.message());
        created = true;
      }
    recorded.level = level;
    recorded.solve = counted;
    char name[64];
    std::snprintf(
        name, sizeof(name), "%s/level-%03u-solve-%07u.bin", folder_name, level, counted);
    folder.write_atomically(name, contact_problem_bytes(recorded));
    ++n_written;
  }
} // namespace softgrain
