// The single-particle scene (one disk in a box of four pressure-controlled walls): the
// equilibrium curve P(phi) does not depend on the dynamics' parameters (nor on one
// Newton iteration per step), the contacts do
// not penetrate, the disk keeps its area, and stiff materials reach P/E = 0.5.
#include <softgrain/analysis/richardson_extrapolation.h>
#include <softgrain/analysis/single_particle_fit.h>
#include <softgrain/scene/scene.h>
#include <softgrain/scene/single_particle_scene.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

using namespace softgrain;

namespace
{
  std::string
  set(const std::string &subsection, const std::string &entry, const std::string &value)
  {
    return "subsection " + subsection + "\n set " + entry + " = " + value + "\nend\n";
  }

  /// The scene of the prm file @p file (relative to the source folder) with
  /// @p overrides
  std::unique_ptr<SingleParticleScene>
  scene_from(const std::string &file, const std::string &overrides = "")
  {
    std::filesystem::current_path(SOFTGRAIN_SOURCE_DIR);
    dealii::ParameterHandler prm;
    scenes::declare_parameters(prm);
    prm.parse_input(file, "", false, false);
    prm.parse_input_from_string(overrides);
    return std::make_unique<SingleParticleScene>(prm, nullptr);
  }

  /// The scene of prm/single_particle.prm on a coarser mesh (Q2, 80 cells, no
  /// boundary layer) with 12 levels from 1e-3 to 0.5, plus @p overrides.
  SingleParticleScene::RunResult
  run(const std::string &overrides)
  {
    return scene_from("prm/single_particle.prm",
                      "subsection Mesh\n set Global refinement = 2\nend\n"
                      "subsection Mesh\n set Boundary refinements = 0\nend\n"
                      "subsection Pressure programme\n set Minimum P over E = 1e-3\n"
                      " set Number of levels = 12\nend\n" +
                          overrides)
        ->run_case(2, 2);
  }

  /// Largest relative difference in P between two equilibrium curves, comparing each
  /// level of @p b with @p a at the same phi: log P of @p a quadratic in phi through
  /// the three levels around the nearest one (the curves share their applied P, so
  /// the point is near a level; linear interpolation over a whole step would itself be
  /// off by ~1 % near phi = 0.80). Levels outside @p a's phi range, or outside
  /// [@p phi_min, @p phi_max], are not compared.
  double
  pressure_difference(const SingleParticleScene::RunResult &a,
                      const SingleParticleScene::RunResult &b,
                      const double                          phi_min = 0,
                      const double                          phi_max = 1)
  {
    const auto &A     = a.levels;
    double      worst = 0;
    for (const auto &level : b.levels)
      {
        if (A.size() < 3 || level.phi < std::max(phi_min, A.front().phi) ||
            level.phi > std::min(phi_max, A.back().phi))
          continue;
        std::size_t j = 0;
        for (std::size_t i = 1; i < A.size(); ++i)
          if (std::abs(A[i].phi - level.phi) < std::abs(A[j].phi - level.phi))
            j = i;
        j            = std::clamp<std::size_t>(j, 1, A.size() - 2);
        double log_p = 0;
        for (const std::size_t i : {j - 1, j, j + 1})
          {
            double weight = 1;
            for (const std::size_t m : {j - 1, j, j + 1})
              if (m != i)
                weight *= (level.phi - A[m].phi) / (A[i].phi - A[m].phi);
            log_p += weight * std::log(A[i].P_over_E);
          }
        worst =
            std::max(worst, std::abs(std::exp(log_p) - level.P_over_E) / level.P_over_E);
      }
    return worst;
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

TEST(SingleParticle, PressureControlledCurveConvergesOnABoundaryLayer)
{
  // prm/single_particle.prm (Q2, refinement 2) with every boundary cell refined m = 3
  // and m = 4 times: the contact edges travel over the boundary during the
  // compression, and the level-to-level alternation of P(phi) on a coarse boundary is
  // the edge passing from node to node. The paper's levels 1-29 (P/E 1e-4 .. 0.373,
  // phi up to 0.979: every level in [0.80, 0.985]); m = 3 against 4 must agree within
  // 0.5 % in P at the same phi, and the fits b and phi_pmax within 2 % (issue 22)
  std::vector<SingleParticleScene::RunResult> runs;
  std::vector<SingleParticleFit>              fits;
  for (const unsigned int m : {3u, 4u})
    {
      runs.push_back(
          scene_from("prm/single_particle.prm",
                     set("Mesh", "Global refinement", "2") +
                         set("Mesh", "Boundary refinements", std::to_string(m)) +
                         "subsection Pressure programme\n set Maximum P over E = "
                         "0.3727514268\n set Number of levels = 29\nend\n")
              ->run_case(2, 2));
      ASSERT_EQ(runs.back().levels.size(), 29u) << "m = " << m;
      std::vector<double> phi, P;
      for (const auto &level : runs.back().levels)
        {
          EXPECT_LT(level.max_penetration, 1e-6) << "m = " << m;
          phi.push_back(level.phi);
          P.push_back(level.P_over_E);
        }
      fits.push_back(fit_single_particle_law(phi, P, runs.back().phi_0));
    }
  const double difference = pressure_difference(runs[1], runs[0], 0.80, 0.985);
  std::printf("m = 3 / 4: largest difference in P at the same phi over [0.80, 0.985] "
              "%.2e; b = %.5f / %.5f, phi_pmax = %.5f / %.5f\n",
              difference,
              fits[0].b,
              fits[1].b,
              fits[0].phi_max,
              fits[1].phi_max);
  EXPECT_LT(difference, 5e-3);
  EXPECT_LT(std::abs(fits[0].b / fits[1].b - 1), 0.02);
  EXPECT_LT(std::abs(fits[0].phi_max / fits[1].phi_max - 1), 0.02);
}

TEST(Hertz, HalfWidthAndApproachBetweenTwoPlates)
{
  // prm/hertz_contact.prm: R = 1, E = 1, nu = 0.3, a/R = 0.1 expected; Q2, 3 global and
  // 4 local refinements at the contacts
  const auto   result = scene_from("prm/hertz_contact.prm")->run_case(2, 3);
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
      const auto result =
          scene_from(
              "prm/hertz_contact.prm",
              set("Pressure programme", "Levels", "0.0021576") +
                  set("Single particle", "Contact refinements", std::to_string(local)) +
                  set("Single particle", "Contact refinement radius", "0.4") +
                  set("Contact discretisation", "Method", "mortar"))
              ->run_case(2, 3);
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
  const auto scene = scene_from("prm/single_particle_study.prm",
                                set("Refinement study", "Enabled", "false") +
                                    set("Mesh", "Global refinement", "0"));
  std::map<unsigned int, std::vector<double>> P;
  for (const unsigned int k : {2u, 3u, 4u})
    for (const unsigned int layers : {2u, 3u, 4u})
      {
        const auto result = scene->run_case(k, layers);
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
