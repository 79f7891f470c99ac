#pragma once

#include <softgrain/body/deformable_body.h>
#include <softgrain/contact/nlgs_solver.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/io/output_directory.h>
#include <softgrain/scene/contact_scene_settings.h>
#include <softgrain/scene/scene.h>
#include <softgrain/solver/linear_solver.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <iosfwd>
#include <vector>

namespace softgrain
{
  /// The paper's single-particle test: one disk of diameter d in a square box of side
  /// d (phi_p0 = pi/4), four frictionless walls. Pressure mode: P/E is raised through
  /// the pressure programme, each level held until equilibrium (wall force balance and
  /// box size at rest, subsection "Equilibrium"); statistics.csv gets one row per
  /// level and summary.json the fit of P/E = -b ln((phi_max - phi)/(phi_max - phi_0)).
  /// Velocity mode: the walls close to the box of "Target solid fraction" and P/E is
  /// measured there; with "Refinement study/Enabled" this runs for every (k, level)
  /// and writes convergence.csv (error against the finest case). Configuration
  /// "plates": the disk between two plates under a force P per unit length, with the
  /// contact half-width and approach compared with Hertz in summary.json.
  class SingleParticleScene : public Scene
  {
  public:
    struct LevelResult
    {
      double       applied_P_over_E = 0;
      double       P_over_E         = 0; ///< mean wall force / wall length, over E
      double       phi              = 0;
      double       area_change      = 0; ///< (A - A_0) / A_0 of the disk
      double       J_min = 1, J_max = 1;
      double       max_penetration   = 0; ///< over d
      unsigned int newton_iterations = 0, nlgs_iterations = 0, steps = 0, cuts = 0;
      double       nlgs_error = 0, seconds = 0, contact_seconds = 0;
      unsigned int contact_solves = 0;
      std::vector<Point<2>> shape; ///< boundary node positions at equilibrium
    };

    struct RunResult
    {
      unsigned int             degree = 0, refinement = 0, cells = 0;
      std::size_t              dofs = 0;
      std::vector<LevelResult> levels;
      double                   phi_0 = 0, total_seconds = 0;
      double                   hertz_half_width = 0, approach = 0; ///< plates only
      std::size_t              contact_nodes = 0;
    };

    static void
    declare(dealii::ParameterHandler &prm);

    /// Parses and checks everything (throws InputError); touches no file.
    SingleParticleScene(dealii::ParameterHandler &prm, std::ostream *log);

    void
    run() override;

    /// One compression at degree @p k and refinement @p level (no files written).
    RunResult
    run_case(unsigned int k, unsigned int level) const;

    const std::vector<double> &
    pressure_levels() const
    {
      return levels;
    }

  private:
    OutputDirectory      output;
    ContactSceneSettings common;
    unsigned int         refinement = 0;
    double               diameter = 1, box_ratio = 1, target_phi = 0.9;
    bool                 plates              = false;
    unsigned int         contact_refinements = 0;
    double               contact_radius      = 0.2;
    std::vector<double>  levels;
    double               force_tolerance = 1e-4, position_tolerance = 1e-9;
    unsigned int         max_steps = 500;
    std::vector<std::pair<unsigned int, unsigned int>> study;
    std::ostream                                      *log;
  };
} // namespace softgrain
