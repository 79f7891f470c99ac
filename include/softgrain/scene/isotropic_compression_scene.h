#pragma once

#include <softgrain/analysis/granular_stress.h>
#include <softgrain/body/deformable_body.h>
#include <softgrain/contact/body_contact.h>
#include <softgrain/contact/nlgs_solver.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/io/output_directory.h>
#include <softgrain/scene/contact_scene_settings.h>
#include <softgrain/scene/disk_packing.h>
#include <softgrain/scene/pressure_programme.h>
#include <softgrain/scene/scene.h>
#include <softgrain/solver/linear_solver.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <iosfwd>
#include <vector>

namespace softgrain
{
  /// The paper's test: N_p soft disks (diameters uniform in [d_min, ratio d_min], mean
  /// 1), deposited geometrically in a square box (deposit_disks), compressed by four
  /// frictionless pressure-controlled walls through the pressure programme, each level
  /// held until equilibrium. Every level gives one row of statistics.csv (wall and
  /// granular pressure, stress, phi, Z, rattlers, sigma_l, eps_l, K, checks, cost);
  /// summary.json gets Z_0, phi_0, the fit of Z - Z_0 = k (phi - phi_0)^alpha, phi_max
  /// of Eq. (k2) and the R^2 of Eqs. (k1), (k2) against the measured K.
  class IsotropicCompressionScene : public Scene
  {
  public:
    struct LevelResult
    {
      double        applied_P_over_E = 0, P_over_E = 0;
      GranularState granular;            ///< stresses divided by E
      double        phi             = 0; ///< polygon areas / box area
      double        phi_fe          = 0; ///< finite-element areas / box area
      double        max_area_change = 0, max_penetration = 0; ///< penetration over d_min
      /// at the equilibrium state (the level's last step), over d_min; max_penetration
      /// is over all steps of the level, the transients after a pressure increase too
      double       penetration   = 0;
      unsigned int node_contacts = 0, newton_iterations = 0, nlgs_iterations = 0;
      unsigned int steps = 0, cuts = 0, mass_shifts = 0;
      /// contact solves of all attempted steps (cut ones and relinearisations too), and
      /// the active set's sets solved in them (all, and the primal method's), and its
      /// factorisations
      unsigned int contact_solves = 0, active_set_iterations = 0, primal_iterations = 0,
                   active_set_factorisations = 0;
      /// bodies' iteration matrices assembled and factorised, over all attempted steps
      /// (steps x N_p without Tangent reuse)
      unsigned int body_factorisations = 0;
      /// steps that met the walls' criteria but not the granular pressure's
      unsigned int granular_rejections = 0;
      double       nlgs_error = 0, seconds = 0;
      double assembly_seconds = 0, factorization_seconds = 0, condensation_seconds = 0,
             detection_seconds = 0, contact_seconds = 0;
    };

    static void
    declare(dealii::ParameterHandler &prm);

    /// Parses, checks and places the sample (throws InputError); touches no file.
    IsotropicCompressionScene(dealii::ParameterHandler &prm, std::ostream *log);

    void
    run() override;

    /// The compression. With @p write_files (run() does it) statistics.csv is
    /// rewritten after every level, and VTU/PVD and the snapshots are written;
    /// without, nothing is written (tests).
    std::vector<LevelResult>
    compress(bool write_files = false);

    const std::vector<Disk> &
    sample() const
    {
      return disks;
    }
    double
    box_side() const
    {
      return side;
    }

  private:
    void
    write_statistics(const std::vector<LevelResult> &levels) const;

    OutputDirectory         output;
    std::string             parameters_used; ///< written to parameters.prm
    ContactSceneSettings    common;
    BodyContact::Parameters body_contact_parameters;
    PressureProgramme       programme;
    EquilibriumCriterion    equilibrium;
    unsigned int            refinement = 1, threads = 0;
    unsigned int            n_particles    = 64;
    double                  diameter_ratio = 1.5, initial_phi = 0.7;
    unsigned long           seed    = 1;
    double                  model_b = 0.133, model_k = 5, model_alpha = 0.5;
    double                  fit_from = 0.85;
    std::vector<Disk>       disks;
    double                  side = 0, d_min = 0;
    std::ostream           *log;
  };
} // namespace softgrain
