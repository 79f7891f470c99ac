#include <softgrain/base/checksum.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/interruption.h>
#include <softgrain/io/checkpoint_file.h>

#include <boost/version.hpp>

#include <algorithm>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

namespace softgrain
{
  namespace
  {
    namespace fs = std::filesystem;

    /// the first line: the format, the layout of the state (CheckpointFile::
    /// state_layout) and boost's version, whose binary archives are not portable
    /// between versions
    std::string
    magic()
    {
      return "softgrain checkpoint format 1, state layout " +
             std::to_string(CheckpointFile::state_layout) + ", boost " +
             std::to_string(BOOST_VERSION) + "\n";
    }

    /// open, write whole, fsync, close; false with errno on any failure
    bool
    write_synced(const std::string &path, const std::string &bytes)
    {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd < 0)
        return false;
      std::size_t written = 0;
      while (written < bytes.size())
        {
          const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
          if (n < 0)
            {
              if (errno == EINTR)
                continue;
              ::close(fd);
              return false;
            }
          written += static_cast<std::size_t>(n);
        }
      const bool synced = ::fsync(fd) == 0;
      return ::close(fd) == 0 && synced;
    }

    void
    sync_folder(const std::string &path)
    {
      const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      if (fd >= 0)
        {
          ::fsync(fd);
          ::close(fd);
        }
    }

    /// The test of the resume (tests/cli/test_resume.sh) kills the run inside a
    /// checkpoint write: SOFTGRAIN_TEST_KILL_IN_CHECKPOINT = "N,payload" kills it
    /// half-way through writing the N-th checkpoint's temporary file, "N,rotation"
    /// between its two renames (when only the previous generation is in place).
    bool
    test_kill_due(const char *phase)
    {
      static unsigned int writes = 0;
      const char         *hook   = std::getenv("SOFTGRAIN_TEST_KILL_IN_CHECKPOINT");
      if (hook == nullptr)
        return false;
      const std::string setting(hook);
      const auto        comma = setting.find(',');
      if (comma == std::string::npos)
        return false;
      if (std::strcmp(phase, "payload") == 0)
        ++writes;
      return std::to_string(writes) == setting.substr(0, comma) &&
             setting.substr(comma + 1) == phase;
    }

    /// why @p path cannot be used, or "" if it holds a valid payload
    std::string
    check(const std::string &path, std::string &payload)
    {
      std::ifstream in(path, std::ios::binary);
      if (!in)
        return "cannot be opened";
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      const std::string first_line = magic();
      if (bytes.compare(0, first_line.size(), first_line) != 0)
        {
          if (bytes.compare(0, 21, "softgrain checkpoint ") == 0)
            return "written by another version of softgrain or boost ('" +
                   bytes.substr(0, std::min(bytes.find('\n'), std::size_t(80))) +
                   "', this one reads '" + first_line.substr(0, first_line.size() - 1) +
                   "')";
          return "not a softgrain checkpoint (no header)";
        }
      std::istringstream header(bytes.substr(first_line.size(), 64));
      unsigned long long length = 0;
      std::uint32_t      sum    = 0;
      header >> length >> sum;
      const auto end_of_header = bytes.find('\n', first_line.size());
      if (!header || end_of_header == std::string::npos)
        return "damaged header";
      if (bytes.size() - end_of_header - 1 != length)
        return "truncated or too long (" +
               std::to_string(bytes.size() - end_of_header - 1) +
               " bytes of payload, the header says " + std::to_string(length) + ")";
      payload = bytes.substr(end_of_header + 1);
      if (crc32(payload) != sum)
        return "checksum mismatch (the payload is damaged)";
      return "";
    }
  } // namespace

  void
  CheckpointFile::write(const OutputDirectory &folder, const std::string &payload)
  {
    const std::string newest    = folder.file(newest_name);
    const std::string previous  = folder.file(previous_name);
    const std::string temporary = folder.file(std::string(newest_name) + ".tmp");
    const std::string bytes     = magic() + std::to_string(payload.size()) + " " +
                              std::to_string(crc32(payload)) + "\n" + payload;
    if (test_kill_due("payload"))
      {
        write_synced(temporary, bytes.substr(0, bytes.size() / 2));
        std::raise(SIGKILL);
      }
    if (!write_synced(temporary, bytes))
      throw SolverFailure("cannot write the checkpoint '" + temporary +
                          "': " + std::strerror(errno));
    // the newest becomes the previous only if it is valid: after a resume from the
    // previous one (the newest damaged), the damaged one must not replace it
    std::error_code ec;
    std::string     ignored;
    if (fs::exists(newest, ec) && check(newest, ignored).empty())
      {
        fs::rename(newest, previous, ec);
        if (ec)
          throw SolverFailure("cannot rename '" + newest + "' to '" + previous +
                              "': " + ec.message());
      }
    if (test_kill_due("rotation"))
      std::raise(SIGKILL);
    fs::rename(temporary, newest, ec);
    if (ec)
      throw SolverFailure("cannot rename '" + temporary + "' to '" + newest +
                          "': " + ec.message());
    sync_folder(folder.path());
  }

  CheckpointFile::Loaded
  CheckpointFile::read_newest(const std::string &path)
  {
    Loaded loaded;
    for (const char *name : {newest_name, previous_name})
      {
        const std::string file = (fs::path(path) / name).string();
        std::error_code   ec;
        if (!fs::exists(file, ec))
          {
            loaded.rejected.push_back(file + ": missing");
            continue;
          }
        const std::string why = check(file, loaded.payload);
        if (why.empty())
          {
            loaded.file = file;
            return loaded;
          }
        loaded.rejected.push_back(file + ": " + why);
      }
    std::string message = "no valid checkpoint in '" + path + "'";
    for (const auto &why : loaded.rejected)
      message += "; " + why;
    throw InputError(message);
  }

  std::string
  CheckpointFile::parameters_key(const std::string &parameters_prm)
  {
    std::istringstream in(parameters_prm);
    std::string        key;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("set Output directory ", 0) != 0)
        key += line + '\n';
    return key;
  }

  CheckpointSchedule::CheckpointSchedule(const double interval_)
      : interval(interval_)
  {
  }

  bool
  CheckpointSchedule::due() const
  {
    return (interval > 0 && since_last.wall_time() >= interval) ||
           interruption::requested();
  }

  void
  CheckpointSchedule::written()
  {
    since_last.restart();
  }

  bool
  CheckpointFile::exists_in(const std::string &path)
  {
    std::error_code ec;
    return fs::exists(fs::path(path) / newest_name, ec) ||
           fs::exists(fs::path(path) / previous_name, ec);
  }
} // namespace softgrain
