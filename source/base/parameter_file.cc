#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_file.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

namespace softgrain
{
  namespace
  {

    /// whether @p line starts with @p word in lower or upper case (deal.II's rule)
    bool
    starts_with(const std::string &line, const std::string &word)
    {
      std::string upper = word;
      std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
      return line.rfind(word, 0) == 0 || line.rfind(upper, 0) == 0;
    }

    std::string
    joined(const std::vector<std::string> &names, const std::string &separator)
    {
      std::string text;
      for (std::size_t i = 0; i < names.size(); ++i)
        text += (i > 0 ? separator : "") + names[i];
      return text;
    }
  } // namespace

  ParameterFile
  ParameterFile::scan(const std::string &filename)
  {
    ParameterFile            files;
    std::vector<std::string> subsections, chain, names;
    files.read(filename, subsections, chain, names);
    return files;
  }

  void
  ParameterFile::read(const std::string        &file,
                      std::vector<std::string> &subsections,
                      std::vector<std::string> &include_chain,
                      std::vector<std::string> &include_names)
  {
    namespace fs = std::filesystem;
    std::error_code error;
    if (fs::is_directory(file, error))
      throw InputError("'" + shortened(file) + "' is a directory, not a parameter file");
    std::ifstream in(file, std::ios::binary);
    if (!in)
      throw InputError("cannot read parameter file '" + shortened(file) + "'");
    const std::string content((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
    if (content.rfind("\xEF\xBB\xBF", 0) == 0)
      throw InputError(file +
                       ":1: the file starts with a byte-order mark; save it as UTF-8 "
                       "without one");
    if (const auto nul = content.find('\0'); nul != std::string::npos)
      throw InputError(
          file + ":" +
          std::to_string(1 + std::count(content.begin(), content.begin() + nul, '\n')) +
          ": a NUL byte: this is not a text file");

    // a cycle: the same file again on the chain of includes that led here
    fs::path id = fs::weakly_canonical(file, error);
    if (error)
      id = fs::absolute(file, error);
    const auto again = std::find(include_chain.begin(), include_chain.end(), id.string());
    if (again != include_chain.end())
      {
        std::vector<std::string> cycle(
            include_names.begin() + (again - include_chain.begin()), include_names.end());
        cycle.push_back(file);
        throw InputError("include cycle: " + joined(cycle, " includes "));
      }
    if (include_chain.size() >= max_include_depth)
      throw InputError(file + ": includes nested deeper than " +
                       std::to_string(max_include_depth) + " files");
    include_chain.push_back(id.string());
    include_names.push_back(file);

    std::vector<Statement> lines;
    std::istringstream     input(content);
    std::string            physical, pending;
    std::size_t            first_line = 0; // of a statement continued over lines
    for (bool more = true; more;)
      {
        more = static_cast<bool>(std::getline(input, physical));
        if (!more)
          {
            if (pending.empty())
              break;
            physical.clear(); // a statement continued up to the end of the file
          }
        // as deal.II reads it: a trailing backslash joins the next line (the
        // statement is named by its first line), '#' starts a comment, tabs are
        // spaces
        physical = dealii::Utilities::trim(physical);
        Statement statement;
        statement.path = joined(subsections, "/");
        if (more && !physical.empty() && physical.back() == '\\')
          {
            if (pending.empty())
              first_line = lines.size();
            pending += physical.substr(0, physical.size() - 1);
            lines.push_back(statement);
            continue;
          }
        const bool  continued = !pending.empty();
        std::string line      = pending + physical;
        pending.clear();
        line = line.substr(0, line.find('#'));
        std::replace(line.begin(), line.end(), '\t', ' ');
        line = dealii::Utilities::trim(line);
        if (starts_with(line, "subsection "))
          subsections.push_back(dealii::Utilities::trim(line.substr(11)));
        else if (starts_with(line, "end"))
          {
            if (!subsections.empty())
              subsections.pop_back();
          }
        else if (starts_with(line, "set "))
          {
            const auto equals = line.find('=');
            statement.name    = dealii::Utilities::trim(line.substr(4, equals - 4));
            if (equals != std::string::npos)
              statement.value = dealii::Utilities::trim(line.substr(equals + 1));
            if (subsections.empty() && statement.name == "Scene")
              scene_set = true;
            set_at[(statement.path.empty() ? "" : statement.path + "/") +
                   statement.name] =
                file + ":" + std::to_string((continued ? first_line : lines.size()) + 1);
          }
        else if (starts_with(line, "include"))
          {
            const std::string included = dealii::Utilities::trim(line.substr(7));
            if (included.empty())
              throw InputError(file + ":" + std::to_string(lines.size() + 1) +
                               ": 'include' names no file");
            if (!fs::exists(included, error))
              throw InputError(file + ":" + std::to_string(lines.size() + 1) +
                               ": cannot read included file '" + shortened(included) +
                               "' (include names are relative to the working "
                               "directory)");
            lines.push_back(statement);
            statements[file] = lines; // the lines so far, for messages on the way
            read(included, subsections, include_chain, include_names);
            continue;
          }
        if (continued)
          lines[first_line] = statement;
        if (more)
          lines.push_back(statement);
      }
    statements[file] = lines;
    include_chain.pop_back();
    include_names.pop_back();
  }

  std::string
  ParameterFile::location(const std::string &full_path) const
  {
    const auto found = set_at.find(full_path);
    return found == set_at.end() ? std::string() : found->second;
  }

  std::string
  ParameterFile::located(const std::string &message) const
  {
    static const std::regex has_location("^[^ ]{1,300}:[0-9]+: ");
    if (std::regex_search(message.substr(0, 400), has_location))
      return message;
    std::size_t first = std::string::npos;
    std::string where;
    for (const auto &[path, at] : set_at)
      {
        const auto position = message.find(path);
        if (position != std::string::npos && position < first)
          first = position, where = at;
      }
    return where.empty() ? message : where + ": " + message;
  }

  ParameterFile::Statement
  ParameterFile::statement(const std::string &file, const unsigned int line) const
  {
    const auto found = statements.find(file);
    if (found == statements.end() || line == 0 || line > found->second.size())
      return {};
    return found->second[line - 1];
  }
} // namespace softgrain
