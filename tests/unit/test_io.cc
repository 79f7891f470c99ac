#include <softgrain/app/command_line.h>
#include <softgrain/base/exceptions.h>
#include <softgrain/base/parameter_helpers.h>
#include <softgrain/contact/contact_problem_file.h>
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
  EXPECT_TRUE(
      builds({"--write-contact-problems", "10", "prm/isotropic_compression.prm"}));
  EXPECT_FALSE(builds({"--solve-contact-problems", "level-001-solve-0000001.bin"}));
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

namespace
{
  /// a frictional problem with two walls' terms, every field set to a value of its own
  RecordedContactProblem
  sample_recorded_problem()
  {
    RecordedContactProblem  recorded;
    FrictionContactProblem &p = recorded.problem;
    p.n_contacts              = 5;
    Eigen::MatrixXd A         = Eigen::MatrixXd::Random(10, 10);
    Eigen::MatrixXd W         = A * A.transpose();
    for (int i = 0; i < 10; ++i) // sparse, with an empty row
      for (int j = 0; j < 10; ++j)
        if ((i + 2 * j) % 3 == 0 || i == 7 || j == 7)
          W(i, j) = 0;
    p.W                                       = W.sparseView();
    p.rank_one                                = {{0.25, {0, 3}}, {1.5, {1, 2, 4}}};
    p.q                                       = Eigen::VectorXd::Random(10);
    p.mu                                      = Eigen::VectorXd::Constant(5, 0.3);
    p.q_scale                                 = 0.125;
    recorded.warm_start                       = Eigen::VectorXd::Random(10);
    recorded.answer                           = Eigen::VectorXd::Random(10);
    recorded.solver.active_set                = ContactSolver::ActiveSet::proximal;
    recorded.solver.tolerance                 = 3e-9;
    recorded.solver.newton_max_contacts       = 11;
    recorded.solver.nlgs.progress_window      = 77;
    recorded.result.converged                 = true;
    recorded.result.error                     = 2.5e-10;
    recorded.result.primal_iterations         = 4;
    recorded.result.active_set_factorisations = 3;
    recorded.level                            = 28;
    recorded.solve                            = 12345;
    return recorded;
  }

  std::string
  written_to_file(const std::string &bytes, const std::string &name)
  {
    const auto path = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  /// the InputError message of reading @p path ("" if none)
  std::string
  read_error(const std::string &path)
  {
    try
      {
        read_contact_problem(path);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

// a run's contact problem comes back from its file exactly, and a damaged file is named
TEST(ContactProblemFile, WrittenAndReadBackExactlyOrRefusedByName)
{
  const RecordedContactProblem in    = sample_recorded_problem();
  const std::string            bytes = contact_problem_bytes(in);
  const std::string path           = written_to_file(bytes, "softgrain_test_problem.bin");
  const RecordedContactProblem out = read_contact_problem(path);
  EXPECT_EQ(out.problem.n_contacts, 5u);
  EXPECT_EQ(Eigen::MatrixXd(out.problem.W), Eigen::MatrixXd(in.problem.W));
  EXPECT_EQ(out.problem.W.nonZeros(), in.problem.W.nonZeros());
  ASSERT_EQ(out.problem.rank_one.size(), 2u);
  EXPECT_EQ(out.problem.rank_one[1].coefficient, 1.5);
  EXPECT_EQ(out.problem.rank_one[1].contacts, (std::vector<unsigned int>{1, 2, 4}));
  EXPECT_EQ(out.problem.q, in.problem.q);
  EXPECT_EQ(out.problem.mu, in.problem.mu);
  EXPECT_EQ(out.problem.q_scale, 0.125);
  EXPECT_EQ(out.warm_start, in.warm_start);
  EXPECT_EQ(out.answer, in.answer);
  EXPECT_EQ(out.solver.active_set, ContactSolver::ActiveSet::proximal);
  EXPECT_EQ(out.solver.tolerance, 3e-9);
  EXPECT_EQ(out.solver.newton_max_contacts, 11u);
  EXPECT_EQ(out.solver.nlgs.progress_window, 77u);
  EXPECT_TRUE(out.result.converged);
  EXPECT_EQ(out.result.error, 2.5e-10);
  EXPECT_EQ(out.result.primal_iterations, 4u);
  EXPECT_EQ(out.result.active_set_factorisations, 3u);
  EXPECT_EQ(out.level, 28u);
  EXPECT_EQ(out.solve, 12345u);
  // the velocities of the problem read back are those of the one written
  EXPECT_EQ(out.problem.velocity(in.answer), in.problem.velocity(in.answer));

  const auto has = [](const std::string &message, const std::string &part) {
    return message.find(part) != std::string::npos;
  };
  std::string damaged = bytes;
  damaged[damaged.size() - 20] ^= 0x10;
  EXPECT_TRUE(has(read_error(written_to_file(damaged, "softgrain_test_damaged.bin")),
                  "checksum does not hold"));
  const std::string cut =
      written_to_file(bytes.substr(0, bytes.size() - 9), "softgrain_test_truncated.bin");
  EXPECT_TRUE(has(read_error(cut), "truncated"));
  EXPECT_TRUE(has(read_error(cut), "softgrain_test_truncated.bin"));
  EXPECT_TRUE(has(read_error(written_to_file("1\n5\n0\n", "softgrain_test_fc2d.dat")),
                  "not a softgrain contact problem"));
  std::string later = bytes;
  later.replace(later.find("format 1"), 8, "format 9");
  EXPECT_TRUE(has(read_error(written_to_file(later, "softgrain_test_later.bin")),
                  "another format version"));
  EXPECT_TRUE(has(read_error("/nonexistent/problem.bin"), "cannot be opened"));
  // sizes that do not fit: a checksum made to hold over a payload whose q is short
  RecordedContactProblem short_q = sample_recorded_problem();
  short_q.problem.q.conservativeResize(9);
  EXPECT_TRUE(has(read_error(written_to_file(contact_problem_bytes(short_q),
                                             "softgrain_test_short_q.bin")),
                  "does not have the size of 5 contacts"));
}
