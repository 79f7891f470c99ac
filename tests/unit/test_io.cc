#include <softgrain/app/command_line.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_helpers.h>
#include <softgrain/io/csv_table.h>
#include <softgrain/io/json_summary.h>
#include <softgrain/io/output_directory.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

using namespace softgrain;

// main initialises MPI for the commands that build a scene only (a run, --check,
// --resume); the parameter listing, the fc2d solver and the usage message go without it
TEST(CommandLine, OnlyCommandsThatBuildAScene)
{
  const auto builds = [](std::vector<const char *> argv) {
    argv.insert(argv.begin(), "softgrain");
    return command_builds_scene(argv.size(), argv.data());
  };
  EXPECT_TRUE(builds({"prm/isotropic_compression.prm"}));
  EXPECT_TRUE(builds({"--check", "prm/isotropic_compression.prm"}));
  EXPECT_TRUE(builds({"--resume", "out/isotropic_compression"}));
  EXPECT_FALSE(builds({"--print-parameters"}));
  EXPECT_FALSE(builds({"--solve-fc2d", "problem.dat", "--tolerance", "1e-8"}));
  EXPECT_FALSE(builds({}));
  EXPECT_FALSE(builds({"--frobnicate"}));
}

TEST(CsvTable, HeaderAndRows)
{
  CsvTable t({"a", "b", "c"});
  t.new_row();
  t.set("a", 1.5);
  t.set("c", 2.0);
  t.new_row();
  t.set("b", std::string("x"));
  EXPECT_EQ(t.to_string(), "a,b,c\n1.5,,2\n,x,\n");
  EXPECT_THROW(t.set("a", std::nan("")), SolverFailure);
  EXPECT_THROW(t.set("d", 1.0), std::logic_error);
}

TEST(JsonSummary, OrderedKeysAndNoNaN)
{
  JsonSummary s;
  s.set("b", 2.5);
  s.set("a", "x\"y");
  s.set("n", 3);
  s.set("b", 1.0);
  EXPECT_EQ(s.to_string(), "{\n  \"b\": 1,\n  \"a\": \"x\\\"y\",\n  \"n\": 3\n}\n");
  EXPECT_THROW(s.set("z", std::nan("")), SolverFailure);
}

TEST(ParameterHelpers, ListsAreCheckedAndNamed)
{
  EXPECT_EQ(parse_unsigned_list("1, 2,4", "X", 1, 4),
            (std::vector<unsigned int>{1, 2, 4}));
  try
    {
      parse_unsigned_list("1,5", "Refinement study/Degrees", 1, 4);
      FAIL();
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("Refinement study/Degrees"),
                std::string::npos);
    }
  EXPECT_THROW(parse_unsigned_list("", "X", 0, 3), InputError);
  EXPECT_THROW(parse_double_list("1e-4, abc", "X", 0, 1), InputError);
  EXPECT_EQ(parse_double_list("1e-4,0.5", "X", 0, 1).size(), 2u);
  // an empty entry is an error, not a shorter list
  EXPECT_THROW(parse_double_list("1e-4,,1e-3", "X", 0, 1), InputError);
  EXPECT_THROW(parse_double_list("1e-4,", "X", 0, 1), InputError);
}

TEST(OutputDirectory, ANewRunReplacesTheListedFilesOfTheLastOrRefuses)
{
  namespace fs        = std::filesystem;
  const fs::path root = fs::temp_directory_path() / "softgrain_output_directory";
  fs::remove_all(root);
  const fs::path folder = root / "run";
  const auto     exists = [&](const std::string &name) {
    return fs::exists(folder / name);
  };
  OutputParameters parameters;
  parameters.directory = folder.string();

  // a first run: two files and a VTU folder, all listed
  {
    const OutputDirectory first(parameters);
    first.create();
    first.write_atomically("statistics.csv", "a\n");
    fs::create_directories(first.file("vtu"));
    std::ofstream(first.file("vtu/level-1.vtu")) << "x";
    first.write_atomically("summary.json", "{}");
  }
  std::ofstream(folder / "notes.txt") << "the user's"; // not the run's
  std::ofstream(root / "outside.txt") << "not in the folder";
  std::ofstream(folder / OutputDirectory::manifest_name, std::ios::app)
      << "../outside.txt\n";
  ASSERT_TRUE(exists("vtu/level-1.vtu") && exists(OutputDirectory::manifest_name));

  // without Overwrite: refused, nothing removed
  parameters.overwrite = false;
  EXPECT_THROW(OutputDirectory(parameters).create(), InputError);
  EXPECT_TRUE(exists("statistics.csv") && exists("vtu/level-1.vtu"));

  // with it: exactly the listed set goes (the damaged entry pointing outside does not)
  parameters.overwrite = true;
  const OutputDirectory second(parameters);
  second.create();
  EXPECT_FALSE(exists("statistics.csv") || exists("summary.json") || exists("vtu") ||
               exists(OutputDirectory::manifest_name));
  EXPECT_TRUE(exists("notes.txt"));
  EXPECT_TRUE(fs::exists(root / "outside.txt"));
  second.write_atomically("convergence.csv", "b\n");
  std::ifstream listed(folder / OutputDirectory::manifest_name);
  std::string   line;
  std::getline(listed, line);
  EXPECT_EQ(line, "convergence.csv");

  // a folder of an older version's run (no list): its known file names are enough to
  // refuse, but not to remove anything (they may be the user's)
  fs::remove(folder / OutputDirectory::manifest_name);
  parameters.overwrite = false;
  EXPECT_THROW(OutputDirectory(parameters).create(), InputError);
  parameters.overwrite = true;
  OutputDirectory(parameters).create();
  EXPECT_TRUE(exists("convergence.csv"));
  EXPECT_TRUE(exists("notes.txt"));
  fs::remove_all(root);
}
