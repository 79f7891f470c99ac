// The single-particle scene (one disk in a box of four pressure-controlled walls): the
// equilibrium curve P(phi) does not depend on the dynamics' parameters (nor on one
// Newton iteration per step), the contacts do
// not penetrate, the disk keeps its area, and stiff materials reach P/E = 0.5.
#include <softgrain/analysis/richardson_extrapolation.h>
#include <softgrain/scene/scene.h>
#include <softgrain/scene/single_particle_scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

using namespace softgrain;

namespace
{
  /// The scene of prm/single_particle.prm on a coarser mesh (Q2, 80 cells) with 12
  /// levels from 1e-3 to 0.5, plus @p overrides.
  SingleParticleScene::RunResult
  run(const std::string &overrides)
  {
    std::filesystem::current_path(SOFTGRAIN_SOURCE_DIR);
    dealii::ParameterHandler prm;
    scenes::declare_parameters(prm);
    prm.parse_input("prm/single_particle.prm", "", false, false);
    prm.parse_input_from_string(
        "subsection Mesh\n set Global refinement = 2\nend\n"
        "subsection Pressure programme\n set Minimum P over E = 1e-3\n"
        " set Number of levels = 12\nend\n" +
        overrides);
    SingleParticleScene scene(prm, nullptr);
    return scene.run_case(2, 2);
  }

  /// Largest relative difference in P between two equilibrium curves, comparing each
  /// level of @p b with @p a interpolated (log P linear in phi) at the same phi.
  double
  pressure_difference(const SingleParticleScene::RunResult &a,
                      const SingleParticleScene::RunResult &b)
  {
    double worst = 0;
    for (const auto &level : b.levels)
      for (std::size_t i = 0; i + 1 < a.levels.size(); ++i)
        {
          const auto &lo = a.levels[i], &hi = a.levels[i + 1];
          if (level.phi >= lo.phi && level.phi <= hi.phi && hi.phi > lo.phi)
            {
              const double t = (level.phi - lo.phi) / (hi.phi - lo.phi);
              const double p =
                  std::exp((1 - t) * std::log(lo.P_over_E) + t * std::log(hi.P_over_E));
              worst = std::max(worst, std::abs(p - level.P_over_E) / level.P_over_E);
            }
        }
    return worst;
  }

  std::string
  set(const std::string &subsection, const std::string &entry, const std::string &value)
  {
    return "subsection " + subsection + "\n set " + entry + " = " + value + "\nend\n";
  }
} // namespace

TEST(SingleParticle, EquilibriumIndependentOfTimeStepDensityAndWallMass)
{
  const auto reference = run("");
  ASSERT_EQ(reference.levels.size(), 12u);
  for (const auto &level : reference.levels)
    {
      // contacts: no boundary node inside a wall by more than 1e-3 d
      EXPECT_LT(level.max_penetration, 1e-3);
      // the nearly incompressible disk keeps its area within 0.5 %
      EXPECT_LT(std::abs(level.area_change), 5e-3);
      // the walls' force balances the applied pressure
      EXPECT_NEAR(level.P_over_E, level.applied_P_over_E, 1e-3 * level.applied_P_over_E);
    }
  for (std::size_t l = 1; l < reference.levels.size(); ++l)
    EXPECT_GT(reference.levels[l].phi, reference.levels[l - 1].phi);

  const std::vector<std::pair<std::string, std::string>> variants = {
      {"time step 1", set("Time step control", "Time step", "1")},
      {"density 5", set("Material", "Density", "5")},
      {"wall mass 0.1", set("Walls", "Mass", "0.1")},
      {"wall mass 0.001", set("Walls", "Mass", "0.001")},
      // one Newton iteration per step, indefinite A shifted: the same states at rest
      {"linearly implicit",
       "subsection Time integration\n set Linearly implicit = true\n"
       " set Maximum mass shift = 1e4\nend\n"}};
  for (const auto &[name, overrides] : variants)
    {
      const auto other = run(overrides);
      ASSERT_EQ(other.levels.size(), reference.levels.size()) << name;
      EXPECT_LT(pressure_difference(reference, other), 0.01) << name;
      EXPECT_LT(pressure_difference(other, reference), 0.01) << name;
      // the levels share their applied P: the states themselves agree
      double phi_difference = 0;
      for (std::size_t l = 0; l < other.levels.size(); ++l)
        phi_difference = std::max(
            phi_difference, std::abs(other.levels[l].phi - reference.levels[l].phi));
      std::printf("%s: largest phi difference %.2e\n", name.c_str(), phi_difference);
      EXPECT_LT(phi_difference, 1e-6) << name;
    }
}

TEST(SingleParticle, StiffMaterialsReachHalfOfE)
{
  for (const double ratio : {1e3, 1e4, 1e5})
    {
      std::ostringstream material;
      material << "subsection Material\n set Bulk to shear ratio = " << ratio
               << "\nend\n";
      const auto result = run(material.str());
      ASSERT_EQ(result.levels.size(), 12u) << "kappa/mu = " << ratio;
      EXPECT_NEAR(result.levels.back().P_over_E, 0.5, 1e-3) << "kappa/mu = " << ratio;
      EXPECT_GT(result.levels.back().phi, 0.95) << "kappa/mu = " << ratio;
      EXPECT_LT(std::abs(result.levels.back().area_change), 5e-3)
          << "kappa/mu = " << ratio;
    }
}

TEST(Hertz, HalfWidthAndApproachBetweenTwoPlates)
{
  // prm/hertz_contact.prm: R = 1, E = 1, nu = 0.3, a/R = 0.1 expected; Q2, 3 global and
  // 4 local refinements at the contacts
  std::filesystem::current_path(SOFTGRAIN_SOURCE_DIR);
  dealii::ParameterHandler prm;
  scenes::declare_parameters(prm);
  prm.parse_input("prm/hertz_contact.prm", "", false, false);
  SingleParticleScene scene(prm, nullptr);
  const auto          result = scene.run_case(2, 3);
  const double P = 0.0086305, R = 1.0, nu = 0.3, E = 1.0, E_star = E / (1 - nu * nu);
  const double a     = std::sqrt(4 * P * R / (M_PI * E_star));
  const double delta = 2 * P * (1 - nu * nu) / (M_PI * E) * (2 * std::log(4 * R / a) - 1);
  EXPECT_NEAR(a / R, 0.1, 1e-4);
  EXPECT_NEAR(result.hertz_half_width, a, 0.05 * a);
  EXPECT_NEAR(result.approach, delta, 0.10 * delta);
  EXPECT_GE(result.contact_nodes, 20u); // a is resolved by many nodes, not one or two
}

TEST(Hertz, MortarPressureProfileConvergesToHertz)
{
  // prm/hertz_contact.prm at a/R = 0.05 (strains ~3 %, where the small-strain Hertz
  // solution holds to ~1 %), Q2, 3 global refinements and 2 or 3 local ones within
  // 0.4 d, 0.2 d (and 0.1 d) of the contacts, so that the last level covers 1.5 a:
  // the relative L2 error of the mortar multiplier against p0 sqrt(1 - x^2 / a^2)
  // falls with the contact mesh size (its edge is a square root: ~h^1), and a is met
  // within 1 % (the node-to-segment figures are in doc/verification.md)
  std::filesystem::current_path(SOFTGRAIN_SOURCE_DIR);
  const double P = 0.0021576, R = 1.0, nu = 0.3, E = 1.0;
  const double a = std::sqrt(4 * P * R * (1 - nu * nu) / (M_PI * E));
  ASSERT_NEAR(a / R, 0.05, 1e-4);
  std::vector<double> errors;
  for (const unsigned int local : {2u, 3u})
    {
      dealii::ParameterHandler prm;
      scenes::declare_parameters(prm);
      prm.parse_input("prm/hertz_contact.prm", "", false, false);
      prm.parse_input_from_string(
          set("Pressure programme", "Levels", "0.0021576") +
          set("Single particle", "Contact refinements", std::to_string(local)) +
          set("Single particle", "Contact refinement radius", "0.4") +
          set("Contact discretisation", "Method", "mortar"));
      SingleParticleScene scene(prm, nullptr);
      const auto          result = scene.run_case(2, 3);
      std::cout << "local refinements " << local << ": a = " << result.hertz_half_width
                << " (Hertz " << a << "), pressure L2 error "
                << result.hertz_pressure_error << std::endl;
      errors.push_back(result.hertz_pressure_error);
      if (local == 3)
        {
          EXPECT_NEAR(result.hertz_half_width, a, 0.01 * a);
        }
    }
  EXPECT_LT(errors[1], 0.6 * errors[0]);
  EXPECT_LT(errors[1], 0.1);
}

TEST(SingleParticle, EdgeFittedMeshConvergesMonotonicallyUnderDisplacementControl)
{
  // prm/single_particle_study.prm (phi_p = 0.90, nu = 0.4999) on the coarse mesh
  // with vertices at the contact edges (21.04 degrees), refined 2, 3, 4 times at those
  // vertices: P/E falls monotonically for k = 2, 3, 4, the error is quartered by each
  // layer (observed order ~2 in the edge cells' size), the Q3 and Q4 limits agree
  // within 2e-5, and the edge estimate of the finest case is the vertex's angle
  std::filesystem::current_path(SOFTGRAIN_SOURCE_DIR);
  dealii::ParameterHandler prm;
  scenes::declare_parameters(prm);
  prm.parse_input("prm/single_particle_study.prm", "", false, false);
  prm.parse_input_from_string(set("Refinement study", "Enabled", "false") +
                              set("Mesh", "Global refinement", "0"));
  const SingleParticleScene                   scene(prm, nullptr);
  std::map<unsigned int, std::vector<double>> P;
  for (const unsigned int k : {2u, 3u, 4u})
    for (const unsigned int layers : {2u, 3u, 4u})
      {
        const auto result = scene.run_case(k, layers);
        P[k].push_back(result.levels.back().P_over_E);
        std::cout << "k = " << k << ", " << layers << " layers: P/E = " << P[k].back()
                  << ", contact edge at " << result.contact_edge_angle * 180 / M_PI
                  << " degrees" << std::endl;
        if (k == 3 && layers == 4)
          {
            EXPECT_NEAR(result.contact_edge_angle * 180 / M_PI, 21.04, 0.05);
          }
      }
  std::map<unsigned int, RichardsonExtrapolation> limit;
  for (const unsigned int k : {2u, 3u, 4u})
    {
      EXPECT_LT(P[k][1], P[k][0]) << "k = " << k;
      EXPECT_LT(P[k][2], P[k][1]) << "k = " << k;
      const auto e = richardson_extrapolation(P[k][0], P[k][1], P[k][2]);
      ASSERT_TRUE(e.has_value()) << "k = " << k;
      limit[k] = *e;
      std::cout << "k = " << k << ": observed order " << e->order << ", limit "
                << e->limit << std::endl;
    }
  for (const unsigned int k : {3u, 4u})
    EXPECT_NEAR(limit[k].order, 2.0, 0.3) << "k = " << k;
  EXPECT_LT(std::abs(limit[3].limit - limit[4].limit) / limit[4].limit, 2e-5);
  // Q2 on the 21 coarse cells carries its interior error (~1e-4)
  EXPECT_LT(std::abs(limit[2].limit - limit[4].limit) / limit[4].limit, 5e-4);
}
