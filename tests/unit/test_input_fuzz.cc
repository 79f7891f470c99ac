// Hostile input: every parameter of every shipped prm file mutated, and the files
// damaged, each read as `softgrain --check` reads it (in-process). None may crash; each
// ends with exit 0 (still valid) or exit 2 with one line naming what is wrong, and
// nothing may appear in the output directory.
#include <softgrain/app/command_line.h>
#include <softgrain/scene/scene.h>

#include <deal.II/base/utilities.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  namespace fs = std::filesystem;

  struct Outcome
  {
    int         status = 0;
    std::string error;
  };

  /// `softgrain --check case.prm` on @p text, in the working directory
  Outcome
  check(const std::string &text)
  {
    {
      std::ofstream out("case.prm", std::ios::binary);
      out << text;
    }
    const char        *argv[] = {"softgrain", "--check", "case.prm"};
    std::ostringstream out, err;
    Outcome            outcome;
    outcome.status = softgrain::command_line(3, argv, out, err);
    outcome.error  = err.str();
    return outcome;
  }

  std::vector<std::string>
  lines_of(const std::string &text)
  {
    std::vector<std::string> lines;
    std::istringstream       in(text);
    std::string              line;
    while (std::getline(in, line))
      lines.push_back(line);
    return lines;
  }

  std::string
  joined(const std::vector<std::string> &lines)
  {
    std::string text;
    for (const auto &line : lines)
      text += line + "\n";
    return text;
  }

  bool
  is_number(const std::string &text)
  {
    try
      {
        std::size_t used = 0;
        std::stod(text, &used);
        return used == text.size();
      }
    catch (const std::exception &)
      {
        return false;
      }
  }

} // namespace

TEST(InputFuzz, MutatedAndDamagedPrmFilesGetExitTwoWithANamedMessageAndTouchNothing)
{
  // a scratch directory whose prm/ is the repository's, so that the files' includes
  // resolve and their relative output directories would land here
  const fs::path source = SOFTGRAIN_SOURCE_DIR;
  const fs::path scratch =
      fs::temp_directory_path() / ("softgrain_input_fuzz_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  fs::create_directory_symlink(source / "prm", scratch / "prm");
  // back to where the test started, and no scratch left, however the test ends
  struct Restore
  {
    fs::path where, scratch;
    ~Restore()
    {
      std::error_code ignored;
      fs::current_path(where, ignored);
      fs::remove_all(scratch, ignored);
    }
  } restore{fs::current_path(), scratch};
  fs::current_path(scratch);

  std::vector<fs::path> files;
  for (const auto &entry : fs::recursive_directory_iterator(source / "prm"))
    if (entry.path().extension() == ".prm")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 20u);

  // mutation -> how many cases, how many refused (exit 2)
  std::map<std::string, std::pair<unsigned int, unsigned int>> counts;
  unsigned int                                                 problems = 0;
  const auto record = [&](const std::string &kind,
                          const std::string &what,
                          const Outcome     &outcome,
                          const bool         must_refuse,
                          const std::string &must_name) {
    auto &count = counts[kind];
    ++count.first;
    const auto  lines = lines_of(outcome.error);
    std::string why;
    if (outcome.status != 0 && outcome.status != 2)
      why = "exit " + std::to_string(outcome.status);
    else if (outcome.status == 0 && must_refuse)
      why = "accepted";
    else if (outcome.status == 2 &&
             (lines.size() != 1 || lines[0].rfind("softgrain: input error: ", 0) != 0))
      why = "not one line of input error";
    else if (outcome.status == 2 && lines[0].size() > 400)
      why = "a message of " + std::to_string(lines[0].size()) + " characters";
    else if (outcome.status == 2 &&
             outcome.error.find("> of file <") != std::string::npos)
      why = "deal.II's location is left in the message";
    else if (outcome.status == 2 && !must_name.empty() &&
             outcome.error.find(must_name) == std::string::npos)
      why = "the message does not name '" + must_name + "'";
    std::vector<std::string> left;
    for (const auto &entry : fs::directory_iterator(scratch))
      if (entry.path().filename() != "prm" && entry.path().filename() != "case.prm" &&
          entry.path().filename() != "self.prm")
        left.push_back(entry.path().filename().string());
    if (!left.empty())
      {
        why += " and wrote '" + left.front() + "'";
        for (const auto &name : left)
          fs::remove_all(scratch / name);
      }
    if (outcome.status == 2)
      ++count.second;
    if (!why.empty())
      {
        ++problems;
        ADD_FAILURE() << what << ": " << why << "\n" << outcome.error;
      }
  };

  const std::string                                      huge(100000, '9');
  const std::vector<std::pair<std::string, std::string>> mutations = {
      {"wrong type", "abc"},
      {"out of range", "-1e300"},
      {"huge", "1e300"},
      {"NaN", "nan"},
      {"inf", "inf"},
      {"empty", ""},
      {"trailing junk", "2.5x"},
      {"fraction", "2.5"},
      {"1e5 characters", huge}};
  // which parameters are integers: a fraction must be refused there
  std::set<std::string> integers;
  {
    dealii::ParameterHandler prm;
    softgrain::scenes::declare_parameters(prm);
    std::stringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::JSON);
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(json, tree);
    const std::function<void(const boost::property_tree::ptree &, const std::string &)>
        walk = [&](const boost::property_tree::ptree &node, const std::string &path) {
          for (const auto &[key, child] : node)
            if (child.count("value") > 0)
              {
                if (child.get<std::string>("pattern_description").rfind("[Integer", 0) ==
                    0)
                  integers.insert(path + key);
              }
            else
              walk(child, path + key + "/");
        };
    walk(tree, "");
  }
  ASSERT_GT(integers.count("Finite element/Polynomial degree"), 0u);

  for (const auto &file : files)
    {
      std::ifstream                  in(file, std::ios::binary);
      const std::string              text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      const std::vector<std::string> lines = lines_of(text);
      const std::string              name  = fs::relative(file, source).string();
      ASSERT_EQ(check(text).status, 0) << name << " is not valid as shipped";

      std::vector<std::string> subsections;
      for (std::size_t l = 0; l < lines.size(); ++l)
        {
          const std::string statement =
              dealii::Utilities::trim(lines[l].substr(0, lines[l].find('#')));
          if (statement.rfind("subsection ", 0) == 0)
            subsections.push_back(dealii::Utilities::trim(statement.substr(11)));
          else if (statement == "end" && !subsections.empty())
            subsections.pop_back();
          if (statement.rfind("set ", 0) != 0 || statement.find('=') == std::string::npos)
            continue;
          const std::string entry =
              dealii::Utilities::trim(statement.substr(4, statement.find('=') - 4));
          const std::string value =
              dealii::Utilities::trim(statement.substr(statement.find('=') + 1));
          // a number must stay a number in its range; a text (a path, a list, a
          // selection) may take some of these
          const bool  numeric = is_number(value);
          std::string full;
          for (const auto &subsection : subsections)
            full += subsection + "/";
          const bool integer = integers.count(full + entry) > 0;
          for (const auto &[kind, replacement] : mutations)
            {
              // an empty Levels is the documented log-spaced range
              const bool may_be_empty = entry == "Levels";
              auto       mutated      = lines;
              mutated[l]              = "set " + entry + " = " + replacement;
              record(kind,
                     name + ":" + std::to_string(l + 1) + " " + entry + " = " +
                         replacement.substr(0, 20),
                     check(joined(mutated)),
                     numeric && !(replacement.empty() && may_be_empty) &&
                         (kind != "fraction" || integer),
                     entry);
            }
        }

      // structural damage
      const auto damaged = [&](const std::string &kind, const std::string &broken) {
        record(kind, name + " (" + kind + ")", check(broken), true, "case.prm");
      };
      std::vector<std::string> without_end = lines;
      const auto               last_end    = std::find_if(
          without_end.rbegin(), without_end.rend(), [](const std::string &s) {
            return dealii::Utilities::trim(s) == "end";
          });
      if (last_end != without_end.rend())
        {
          without_end.erase(std::next(last_end).base());
          damaged("missing end", joined(without_end));
        }
      damaged("extra end", text + "end\n");
      damaged("NUL byte",
              text.substr(0, text.size() / 2) + std::string(1, '\0') +
                  text.substr(text.size() / 2));
      damaged("binary bytes", text + "\x01\xfe\xff garbage\n");
      damaged("byte-order mark", "\xEF\xBB\xBF" + text);
      damaged("a line of nonsense", text + "this is not a statement\n");
      damaged("a 1e5-character subsection", text + "subsection " + huge + "\nend\n");
      damaged("a 1e5-character entry name", text + "set " + huge + " = 1\n");
      // truncation in the middle of the last set line: its value is cut short, which
      // may still be valid, so only a crash, a long message or a write fails it
      const auto cut = text.rfind("set ");
      if (cut != std::string::npos)
        record("truncated",
               name + " (truncated)",
               check(text.substr(0, cut + 6)),
               false,
               "");
    }
  for (const auto &text : {std::string(""), std::string("# comments only\n\n")})
    record(
        "no Scene", "'" + text.substr(0, 10) + "'", check(text), true, "no Scene given");
  {
    std::ofstream("self.prm") << "include self.prm\n";
    record("include cycle",
           "self include",
           check("set Scene = annulus\ninclude self.prm\n"),
           true,
           "include cycle");
    fs::remove("self.prm");
  }

  unsigned int cases = 0, refused = 0;
  std::cout << "mutation: cases / refused with exit 2\n";
  for (const auto &[kind, count] : counts)
    {
      std::cout << "  " << kind << ": " << count.first << " / " << count.second << "\n";
      cases += count.first;
      refused += count.second;
    }
  std::cout << files.size() << " files, " << cases << " cases, " << refused
            << " refused, " << problems << " problems" << std::endl;
  EXPECT_EQ(problems, 0u);
}
