// The FE core against exact and published results: the annulus (exact incompressible
// inner pressure), Cook's membrane (published tip displacement) and manufactured
// solutions (convergence rates), plus the stiff and extreme cases.
#include <softgrain/scene/annulus_problem.h>
#include <softgrain/scene/scene.h>
#include <softgrain/scene/verification_scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

using namespace softgrain;

namespace
{
  /// A scene from a prm file of the repository with extra lines overriding it.
  std::unique_ptr<VerificationScene>
  make_scene(const std::string &prm_file, const std::string &overrides)
  {
    // prm includes are relative to the working directory, as for the command line
    std::filesystem::current_path(SOFTGRAIN_SOURCE_DIR);
    dealii::ParameterHandler prm;
    scenes::declare_parameters(prm);
    prm.parse_input(prm_file, "", false, false);
    prm.parse_input_from_string(overrides);
    return std::make_unique<VerificationScene>(prm, nullptr);
  }

  std::string
  kappa_over_mu(const double ratio)
  {
    std::ostringstream s;
    s << "subsection Material\n set Bulk to shear ratio = " << ratio << "\nend\n";
    return s.str();
  }

  std::string
  element(const std::string &formulation, const unsigned int degree)
  {
    return "subsection Finite element\n set Formulation = " + formulation +
           "\n set Polynomial degree = " + std::to_string(degree) + "\nend\n";
  }

  double
  rate(const double coarse, const double fine)
  {
    return std::log2(coarse / fine);
  }
} // namespace

TEST(Annulus, ExactInnerPressureFormula)
{
  EXPECT_NEAR(AnnulusProblem::exact_inner_pressure_over_mu(1, 2, 1.5), 0.428228, 5e-7);
}

TEST(Annulus, ErrorFallsWithRefinementAndDegree)
{
  auto scene = make_scene("prm/verification/annulus.prm", kappa_over_mu(1e6));
  std::map<std::pair<unsigned int, unsigned int>, double> error;
  for (unsigned int k = 1; k <= 3; ++k)
    for (unsigned int r = 0; r <= 2; ++r)
      {
        const auto result = scene->run_case(k, r, false);
        error[{k, r}]     = result.error_quantity;
        EXPECT_EQ(result.cuts, 0u);
      }
  for (unsigned int k = 1; k <= 3; ++k)
    for (unsigned int r = 1; r <= 2; ++r)
      EXPECT_LT((error[{k, r}]), (0.5 * error[{k, r - 1}])) << "k=" << k << " r=" << r;
  for (unsigned int k = 2; k <= 3; ++k)
    for (unsigned int r = 0; r <= 2; ++r)
      EXPECT_LT((error[{k, r}]), (0.5 * error[{k - 1, r}])) << "k=" << k << " r=" << r;
}

TEST(Annulus, NoLockingForKappaOverMuFrom1e4To1e6)
{
  // the named mesh: quarter annulus, 3 x 64 cells (refinement 3), Q2 three-field
  for (const double ratio : {1e4, 1e5, 1e6})
    {
      auto       scene = make_scene("prm/verification/annulus.prm", kappa_over_mu(ratio));
      const auto result = scene->run_case(2, 3, false);
      EXPECT_LT(result.error_quantity, 1e-3) << "kappa/mu = " << ratio;
      EXPECT_GT(result.min_J, 0.99);
    }
}

TEST(Annulus, DisplacementFormulationLocks)
{
  // the same mesh with pure-displacement Q1 is far off: the reason for three-field
  auto       scene  = make_scene("prm/verification/annulus.prm",
                          kappa_over_mu(1e4) + element("displacement", 1));
  const auto locked = scene->run_case(1, 3, false);
  EXPECT_GT(locked.error_quantity, 0.1);
}

TEST(Annulus, CavityClosureFinishesByCuttingSteps)
{
  // lambda_a = 0.3 in one load step: the three-field Newton gets there directly
  auto       scene  = make_scene("prm/verification/annulus_cavity_closure.prm", "");
  const auto direct = scene->run_case(2, 3, false);
  EXPECT_EQ(direct.cuts, 0u);
  EXPECT_GT(direct.min_J, 0.0);
  EXPECT_LT(direct.error_quantity, 5e-3);

  // with Newton limited to 4 iterations the step fails and is cut; the run still
  // finishes, at the same answer
  auto       limited = make_scene("prm/verification/annulus_cavity_closure.prm",
                            "subsection Newton\n set Max iterations = 4\nend\n");
  const auto cut     = limited->run_case(2, 3, false);
  EXPECT_GT(cut.cuts, 0u);
  EXPECT_GT(cut.steps, 1u);
  EXPECT_NEAR(cut.quantity, direct.quantity, 1e-8 * std::abs(direct.quantity));
}

TEST(CookMembrane, ThreeFieldQ2ConvergesToPublishedValue)
{
  auto       scene  = make_scene("prm/verification/cook_membrane.prm", "");
  const auto result = scene->run_case(2, 4, false);
  EXPECT_NEAR(result.quantity, 6.9083, 0.005 * 6.9083);
}

TEST(CookMembrane, DegreesThreeAndFourConverge)
{
  // k = 4 used to stall at tiny loads: the monomial pressure mass matrix of the
  // distorted cells was inverted (round-off floor above the tolerance)
  auto scene = make_scene("prm/verification/cook_membrane.prm", "");
  for (const unsigned int k : {3u, 4u})
    {
      const auto result = scene->run_case(k, 2, false);
      EXPECT_EQ(result.cuts, 0u) << "k=" << k;
      EXPECT_LE(result.newton_iterations, 5u * result.steps) << "k=" << k;
      EXPECT_NEAR(result.quantity, 6.9083, 0.005 * 6.9083) << "k=" << k;
    }
}

TEST(CookMembrane, DisplacementQ1Locks)
{
  auto       scene = make_scene("prm/verification/cook_membrane_displacement_q1.prm", "");
  const auto coarse = scene->run_case(1, 2, false);
  const auto fine   = scene->run_case(1, 4, false);
  EXPECT_LT(coarse.quantity, 0.5 * 6.9083);
  EXPECT_LT(fine.quantity, 0.9 * 6.9083);
  EXPECT_GT(fine.quantity, coarse.quantity);
}

TEST(ManufacturedSolution, CompressibleRatesForDegrees1To4)
{
  auto scene = make_scene("prm/verification/manufactured_compressible.prm", "");
  const std::map<unsigned int, std::pair<unsigned int, unsigned int>> levels = {
      {1, {3, 4}}, {2, {3, 4}}, {3, {2, 3}}, {4, {2, 3}}};
  for (const auto &[k, pair] : levels)
    {
      const auto coarse = scene->run_case(k, pair.first, false);
      const auto fine   = scene->run_case(k, pair.second, false);
      // the optimal orders k+1 (L2) and k (H1), within 0.2
      EXPECT_NEAR(rate(coarse.error_L2, fine.error_L2), k + 1.0, 0.2) << "k=" << k;
      EXPECT_NEAR(rate(coarse.error_H1, fine.error_H1), double(k), 0.2) << "k=" << k;
    }
}

TEST(ManufacturedSolution, NearlyIncompressibleThreeFieldRatesForDegrees2To4)
{
  auto scene = make_scene("prm/verification/manufactured_incompressible.prm", "");
  const std::map<unsigned int, std::pair<unsigned int, unsigned int>> levels = {
      {2, {2, 3}}, {3, {2, 3}}, {4, {2, 3}}};
  for (const auto &[k, pair] : levels)
    {
      const auto coarse = scene->run_case(k, pair.first, false);
      const auto fine   = scene->run_case(k, pair.second, false);
      // the optimal orders k+1 (L2) and k (H1), within 0.2
      EXPECT_NEAR(rate(coarse.error_L2, fine.error_L2), k + 1.0, 0.2) << "k=" << k;
      EXPECT_NEAR(rate(coarse.error_H1, fine.error_H1), double(k), 0.2) << "k=" << k;
    }
}

TEST(StiffCases, AnnulusAndCookConvergeForKappaOverMu1e1To1e6)
{
  double previous_error = 1e300;
  for (const double ratio : {1e1, 1e2, 1e3, 1e4, 1e5, 1e6})
    {
      auto annulus = make_scene("prm/verification/annulus.prm", kappa_over_mu(ratio));
      const auto a = annulus->run_case(2, 2, false);
      EXPECT_EQ(a.cuts, 0u);
      EXPECT_LE(a.newton_iterations, 8u * a.steps) << "kappa/mu = " << ratio;
      // the compressible answer approaches the incompressible one as kappa/mu grows
      if (ratio <= 1e4)
        {
          EXPECT_LT(a.error_quantity, previous_error);
        }
      previous_error = a.error_quantity;

      // Cook: the three-field Newton's iteration count does not grow with kappa/mu
      auto cook = make_scene("prm/verification/cook_membrane.prm", kappa_over_mu(ratio));
      const auto c = cook->run_case(2, 3, false);
      EXPECT_EQ(c.cuts, 0u) << "kappa/mu = " << ratio;
      EXPECT_LE(c.newton_iterations, 5u * c.steps) << "kappa/mu = " << ratio;
      EXPECT_GT(c.quantity, 5.0);
      EXPECT_GT(c.min_J, 0.0);
    }
}
