// The assembly scene on a small sample (9 disks, Q2, 20 cells each): at every
// equilibrium level the wall pressure and the granular pressure agree, bodies keep their
// area, contacts do not penetrate, phi grows with P; and 1 and 2 threads give the same
// numbers.
#include <softgrain/scene/isotropic_compression_scene.h>
#include <softgrain/scene/scene.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace softgrain;

namespace
{
  std::vector<IsotropicCompressionScene::LevelResult>
  compress(const std::string &levels, const unsigned int threads)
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
                                std::to_string(threads) + "\nend\n");
    IsotropicCompressionScene scene(prm, nullptr);
    return scene.compress();
  }
} // namespace

TEST(IsotropicCompression, WallAndGranularPressureAgreeAreasKeptNoPenetration)
{
  const auto levels = compress("1e-4, 1e-3, 1e-2, 4e-2", 0);
  ASSERT_EQ(levels.size(), 4u);
  for (std::size_t l = 0; l < levels.size(); ++l)
    {
      const auto &row = levels[l];
      SCOPED_TRACE("level " + std::to_string(l + 1));
      // the measured wall pressure is the applied one (equilibrium criterion 1e-3)
      EXPECT_NEAR(row.P_over_E, row.applied_P_over_E, 2e-3 * row.applied_P_over_E);
      EXPECT_NEAR(row.granular.pressure, row.P_over_E, 0.02 * row.P_over_E);
      EXPECT_LT(row.max_area_change, 5e-3);
      EXPECT_LT(row.max_penetration, 1e-2); // over d_min
      EXPECT_GT(row.granular.pairs, 0u);
      if (l > 0)
        {
          EXPECT_GT(row.phi, levels[l - 1].phi);
        }
    }
  // the compression did something: phi grew by more than the contact deformation alone
  EXPECT_GT(levels.back().phi, levels.front().phi + 0.01);
}

TEST(IsotropicCompression, OneAndTwoThreadsGiveTheSameStatistics)
{
  const auto one = compress("1e-4, 1e-3", 1);
  const auto two = compress("1e-4, 1e-3", 2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t l = 0; l < one.size(); ++l)
    {
      EXPECT_EQ(one[l].P_over_E, two[l].P_over_E);
      EXPECT_EQ(one[l].phi, two[l].phi);
      EXPECT_EQ(one[l].granular.pressure, two[l].granular.pressure);
      EXPECT_EQ(one[l].granular.pairs, two[l].granular.pairs);
      EXPECT_EQ(one[l].steps, two[l].steps);
      EXPECT_EQ(one[l].newton_iterations, two[l].newton_iterations);
      EXPECT_EQ(one[l].nlgs_iterations, two[l].nlgs_iterations);
    }
}
