// The assembly scene on a small sample (9 disks, Q2, 20 cells each): at every
// equilibrium level the wall pressure and the granular pressure agree, bodies keep their
// area, contacts do not penetrate, phi grows with P; and 1 and 2 threads give the same
// numbers.
#include <softgrain/scene/isotropic_compression_scene.h>
#include <softgrain/scene/scene.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace softgrain;

namespace
{
  /// The statistics.csv of @p directory without the columns of wall time.
  std::vector<std::vector<std::string>>
  statistics_without_times(const std::filesystem::path &directory)
  {
    std::ifstream                         in(directory / "statistics.csv");
    std::string                           line;
    std::vector<std::vector<std::string>> table;
    std::vector<bool>                     keep;
    while (std::getline(in, line))
      {
        std::vector<std::string> cells, kept;
        std::stringstream        row(line);
        std::string              cell;
        while (std::getline(row, cell, ','))
          cells.push_back(cell);
        if (keep.empty())
          for (const auto &name : cells)
            keep.push_back(name.find("seconds") == std::string::npos);
        for (std::size_t i = 0; i < cells.size() && i < keep.size(); ++i)
          if (keep[i])
            kept.push_back(cells[i]);
        table.push_back(kept);
      }
    return table;
  }

  std::vector<IsotropicCompressionScene::LevelResult>
  compress(const std::string           &levels,
           const unsigned int           threads,
           const std::filesystem::path &output = std::filesystem::temp_directory_path() /
                                                 "softgrain_compression",
           const std::string &extra = "")
  {
    std::filesystem::current_path(SOFTGRAIN_SOURCE_DIR);
    dealii::ParameterHandler prm;
    scenes::declare_parameters(prm);
    prm.parse_input("prm/isotropic_compression.prm", "", false, false);
    prm.parse_input_from_string("subsection Sample\n set Number of particles = 9\n"
                                " set Initial solid fraction = 0.6\nend\n"
                                "subsection Pressure programme\n set Levels = " +
                                levels +
                                "\nend\n"
                                "subsection Parallel\n set Threads = " +
                                std::to_string(threads) + "\nend\n" +
                                "set Output directory = " + output.string() + "\n" +
                                extra);
    IsotropicCompressionScene scene(prm, nullptr);
    // files only where the caller names a folder
    const bool write_files = output.filename() != "softgrain_compression";
    if (write_files)
      std::filesystem::create_directories(output);
    return scene.compress(write_files);
  }

  /// compress() of @p levels with one line of subsection Time integration set
  /// (@p setting: "Name = value"), nothing written
  std::vector<IsotropicCompressionScene::LevelResult>
  compress_with_time_integration(const std::string &levels, const std::string &setting)
  {
    return compress(levels,
                    0,
                    std::filesystem::temp_directory_path() / "softgrain_compression",
                    "subsection Time integration\n set " + setting + "\nend\n");
  }
} // namespace

namespace
{
  /// The checks at every equilibrium level: the measured wall pressure is the applied
  /// one (equilibrium criterion 1e-3), the granular pressure agrees with it, areas are
  /// kept, no penetration deeper than 1 % of d_min at equilibrium (and not deeper than
  /// @p transient_penetration over all steps of the level: the first steps after a
  /// pressure increase move the walls furthest), phi grows with P.
  void
  expect_equilibrium_checks(
      const std::vector<IsotropicCompressionScene::LevelResult> &levels,
      const double                                               transient_penetration)
  {
    for (std::size_t l = 0; l < levels.size(); ++l)
      {
        const auto &row = levels[l];
        SCOPED_TRACE("level " + std::to_string(l + 1));
        EXPECT_NEAR(row.P_over_E, row.applied_P_over_E, 2e-3 * row.applied_P_over_E);
        EXPECT_NEAR(row.granular.pressure, row.P_over_E, 0.02 * row.P_over_E);
        EXPECT_LT(row.max_area_change, 5e-3);
        EXPECT_LT(row.penetration, 1e-2); // over d_min
        EXPECT_LT(row.max_penetration, transient_penetration);
        EXPECT_GT(row.granular.pairs, 0u);
        if (l > 0)
          {
            EXPECT_GT(row.phi, levels[l - 1].phi);
          }
      }
  }
} // namespace

TEST(IsotropicCompression, WallAndGranularPressureAgreeAreasKeptNoPenetration)
{
  const auto levels = compress("1e-4, 1e-3, 1e-2, 4e-2, 0.15", 0);
  ASSERT_EQ(levels.size(), 5u);
  expect_equilibrium_checks(levels, 1e-2);
  // the compression did something: phi grew by more than the contact deformation alone
  EXPECT_GT(levels.back().phi, levels.front().phi + 0.01);
}

// Frictionless to P/E = 0.5 (phi ~ 0.975): the levels where the packings used to stall.
// The contact geometry of a step is that of its start; a node that slid past a vertex
// ended inside its master, and the next step pushed it out at -gap / h. The step is
// now repeated with the contacts linearised at its end state, a node in a notch
// (reflex vertex) is held by both segments, and a step whose end state still
// penetrates is cut; the penetration is measured with the end state's own geometry.
// The 1 % bound holds over all steps, not only at equilibrium (4.7e-2 before the cut).
TEST(IsotropicCompression, FrictionlessReachesHalfTheYoungModulus)
{
  const auto levels = compress("1e-4, 1e-3, 1e-2, 4e-2, 0.15, 0.3, 0.5", 0);
  ASSERT_EQ(levels.size(), 7u);
  expect_equilibrium_checks(levels, 1e-2);
  EXPECT_GT(levels.back().phi, 0.96);
  EXPECT_LT(levels.back().phi, 1.0);
}

// The repeats of a step whose end state penetrates: with each repeat's rows blended
// half and half with the attempt's (Time integration/Relinearisation weight = 0.5) the
// repeats settle and no step of the frictionless 9-disk sample to P/E = 0.5 is cut
// (deepest end state 1.1e-3 d over all steps); with the end state's rows alone (weight
// 1, the rule before) a node went back and forth between two end states from repeat
// to repeat, and levels 6-7 cut 7 steps (4.6e-3 d).
TEST(IsotropicCompression, BlendedRelinearisationsSettleTheRepeats)
{
  const std::string programme = "1e-4, 1e-3, 1e-2, 4e-2, 0.15, 0.3, 0.5";
  const auto        blended   = compress(programme, 0);
  const auto        alone =
      compress_with_time_integration(programme, "Relinearisation weight = 1");
  ASSERT_EQ(blended.size(), 7u);
  ASSERT_EQ(alone.size(), 7u);
  expect_equilibrium_checks(blended, 2e-3);
  unsigned int cuts_alone = 0;
  for (std::size_t l = 0; l < blended.size(); ++l)
    {
      EXPECT_EQ(blended[l].run.cuts, 0u) << "level " << l + 1;
      cuts_alone += alone[l].run.cuts;
    }
  EXPECT_GT(cuts_alone, 0u);
}

namespace
{
  /// The 9-disk sample to P/E = 0.5 with points to curve (6 points per Q2 face and
  /// their midpoint rows, end states held within 1e-4 d) and @p solver's lines in
  /// subsection Contact solver (nothing written): the equilibrium checks, phi_fe < 1,
  /// and the curves' overlap below @p overlap at every level.
  void
  expect_points_to_curve_levels(const std::string &solver, const double overlap)
  {
    const auto levels =
        compress("1e-4, 1e-3, 1e-2, 4e-2, 0.15, 0.3, 0.5",
                 0,
                 std::filesystem::temp_directory_path() / "softgrain_compression",
                 "subsection Contact discretisation\n"
                 " set Method = points to curve\n"
                 " set Points per face = 6\nend\n"
                 "subsection Time integration\n"
                 " set Maximum penetration = 1e-4\nend\n"
                 "subsection Contact solver\n" +
                     solver + "end\n");
    ASSERT_EQ(levels.size(), 7u);
    expect_equilibrium_checks(levels, 1e-2);
    for (std::size_t l = 0; l < levels.size(); ++l)
      {
        SCOPED_TRACE("level " + std::to_string(l + 1));
        EXPECT_LT(levels[l].max_overlap, overlap);
        EXPECT_LT(levels[l].phi_fe, 1.0);
      }
    EXPECT_GT(levels.back().phi_fe, 0.96);
  }
} // namespace

// Contact on the curved boundaries (Contact discretisation/Method = points to curve, 6
// points per Q2 face and their midpoint rows, both ways, end states held within 1e-4 d,
// the proximal active set method for the redundant rows): the bodies' own curves
// overlap by 1.6e-5 to 6.5e-5 of a disk's area (measured 2026-12-23), where node to
// segment on the same sample leaves 3.5e-3 at P/E = 1e-4 and 3.6e-2 at 0.5 (the lens
// between the polygon and the curves, then the zigzag fold of doc/contact.md), and the
// sample points alone (8 per face, no midpoint rows) 5e-5 to 3.6e-4: the lens between
// two samples of each body. So the bodies' own area gives phi < 1.
TEST(IsotropicCompression, PointsToCurveKeepTheCurvedBoundariesApart)
{
  expect_points_to_curve_levels(" set Active set = proximal\n", 1e-4);
}

// The same with the plain active set method (slower on these rows: doc/contact.md),
// whose equilibria must be the same physics (overlap 1.6e-5 to 6.8e-5 measured before
// steps ending deeper than Maximum penetration were repeated).
TEST(IsotropicCompression, PointsToCurveWithThePlainActiveSet)
{
  expect_points_to_curve_levels(" set Active set = plain\n", 1e-4);
}

// Friction mu = 0.2 to P/E = 0.3. With walls of mass 0.01 and the contact error measured
// against ||q||, which the walls' free flight h P L / m dominates, level 6 (P/E = 0.3)
// took 1060 steps of a box jittering at the NLGS tolerance (the frictional stalls of
// the N_p = 64 runs); with the error measured against the bodies and walls of a
// disk's mass (the mu > 0 prm files) it takes 159, and no level after the first more
// than 200.
TEST(IsotropicCompression, FrictionalLevelsSettle)
{
  const auto levels =
      compress("1e-4, 1e-3, 1e-2, 4e-2, 0.15, 0.3",
               0,
               std::filesystem::temp_directory_path() / "softgrain_compression",
               "subsection Body contact\n set Friction coefficient = 0.2\nend\n"
               "subsection Walls\n set Mass = 1\nend\n"); // as in the mu > 0 prm files
  ASSERT_EQ(levels.size(), 6u);
  expect_equilibrium_checks(levels, 1e-2);
  for (std::size_t l = 1; l < levels.size(); ++l)
    EXPECT_LT(levels[l].run.steps, 500u) << "level " << l + 1;
}

TEST(IsotropicCompression, OneAndTwoThreadsGiveTheSameStatistics)
{
  const auto directory = std::filesystem::temp_directory_path() / "softgrain_threads";
  const auto one       = compress("1e-4, 1e-3", 1, directory / "one");
  const auto two       = compress("1e-4, 1e-3", 2, directory / "two");
  // the files too, but for the columns of wall time
  const auto table_one = statistics_without_times(directory / "one");
  EXPECT_EQ(table_one.size(), 3u); // header and two levels
  EXPECT_EQ(table_one, statistics_without_times(directory / "two"));
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t l = 0; l < one.size(); ++l)
    {
      EXPECT_EQ(one[l].P_over_E, two[l].P_over_E);
      EXPECT_EQ(one[l].phi, two[l].phi);
      EXPECT_EQ(one[l].granular.pressure, two[l].granular.pressure);
      EXPECT_EQ(one[l].granular.pairs, two[l].granular.pairs);
      EXPECT_EQ(one[l].run.steps, two[l].run.steps);
      EXPECT_EQ(one[l].run.newton_iterations, two[l].run.newton_iterations);
      EXPECT_EQ(one[l].run.nlgs_sweeps, two[l].run.nlgs_sweeps);
    }
}

// Write VTU: one file per body and level with the field J - 1, indexed by solution.pvd
TEST(IsotropicCompression, WritesVtuOfEveryBodyWithJMinusOne)
{
  const auto directory = std::filesystem::temp_directory_path() / "softgrain_vtu";
  std::filesystem::remove_all(directory);
  const auto levels =
      compress("1e-4", 0, directory, "subsection Output\n set Write VTU = true\nend\n");
  ASSERT_EQ(levels.size(), 1u);
  std::ifstream     pvd_file(directory / "solution.pvd");
  std::stringstream pvd;
  pvd << pvd_file.rdbuf();
  unsigned int datasets = 0;
  for (std::size_t at = pvd.str().find("<DataSet"); at != std::string::npos;
       at             = pvd.str().find("<DataSet", at + 1))
    {
                  ++datasets;
                  const std::size_t begin = pvd.str().find("file=\"", at) + 6;
                  const std::string file =
                      pvd.str().substr(begin, pvd.str().find('"', begin) - begin);
                  std::ifstream     vtu_file(directory / file);
                  std::stringstream vtu;
                  vtu << vtu_file.rdbuf();
                  EXPECT_NE(vtu.str().find("J_minus_1"), std::string::npos) << file;
                  EXPECT_NE(vtu.str().find("<UnstructuredGrid>"), std::string::npos) << file;
    }
  EXPECT_EQ(datasets, 9u); // nine bodies, one level
}

// Tangent reuse: a body keeps its factorised iteration matrix (turned with the body)
// while it moves, less its rigid motion, by at most 'Tangent reuse tolerance' x d (the
// default prm's 1e-3), and the RMS pressure of each cell by at most that x mu. Its
// residual is assembled at every step, so a state at rest is an equilibrium of the true
// internal forces: the levels reach the same equilibria as with a fresh factorisation in
// every step (the same contact network, phi within 1e-4: 9 disks differed by 1.3e-5 at
// most), with a fraction of the factorisations. (The step counts differ: level 4 waits
// for a rearrangement whose time is chaotic: 294 steps fresh, 426 kept.)
TEST(IsotropicCompression, KeptFactorisationsReachTheSameEquilibria)
{
  const std::string levels = "1e-4, 1e-3, 1e-2, 4e-2";
  const auto        kept   = compress(levels, 0);
  const auto        fresh =
      compress_with_time_integration(levels, "Tangent reuse tolerance = 0");
  ASSERT_EQ(kept.size(), 4u);
  ASSERT_EQ(fresh.size(), 4u);
  expect_equilibrium_checks(kept, 1e-2);
  unsigned int kept_factorisations = 0, kept_steps = 0;
  for (std::size_t l = 0; l < kept.size(); ++l)
    {
      SCOPED_TRACE("level " + std::to_string(l + 1));
      EXPECT_NEAR(kept[l].phi, fresh[l].phi, 1e-4 * fresh[l].phi);
      EXPECT_NEAR(kept[l].granular.pressure,
                  fresh[l].granular.pressure,
                  0.02 * fresh[l].granular.pressure);
      EXPECT_EQ(kept[l].granular.pairs, fresh[l].granular.pairs);
      // without reuse every attempted step factorises all 9 bodies
      EXPECT_GE(fresh[l].run.work.body_factorisations, 9 * fresh[l].run.steps);
      kept_factorisations += kept[l].run.work.body_factorisations;
      kept_steps += kept[l].run.steps + kept[l].run.cuts;
    }
  // 40 % on this sample (55 % before the kept matrix turned with the body; steps of
  // bodies whose pressure changes are refactorised), 1.0 if nothing were kept
  EXPECT_LT(kept_factorisations, 0.75 * 9 * kept_steps);
}
