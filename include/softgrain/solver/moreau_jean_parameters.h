#pragma once

#include <deal.II/base/parameter_handler.h>

namespace softgrain
{
  /// The Moreau-Jean scheme of the bodies (subsection "Time integration"): theta,
  /// Rayleigh damping, the Newton loop of a step, the treatment of an indefinite
  /// iteration matrix, contact detection's reach and the end-of-step penetration test,
  /// and the reuse of factorised iteration matrices. The step length is the scene's
  /// (TimeStepController), the density the material's.
  struct MoreauJeanParameters
  {
    double       theta                   = 1.0;
    double       mass_damping            = 0; ///< Rayleigh alpha [1/s]
    double       stiffness_damping       = 0; ///< Rayleigh beta [s]
    unsigned int max_newton              = 25;
    bool         linearly_implicit       = false; ///< one Newton iteration per step
    double       max_mass_shift          = 0;     ///< s of A + s M where A is indefinite
    bool         rotation_load_stiffness = true;  ///< neutral rigid rotation
    double       newton_tolerance        = 1e-10;
    double       alert_distance          = 0.05; ///< fraction of the body size
    /// fraction of the body size: the deepest node at the end of an accepted step
    double maximum_penetration = 5e-3;
    /// a repeated step's row: this weight of the end state's linearisation, the rest
    /// of the attempt's row (1: the end state's alone)
    double relinearisation_weight = 0.5;
    /// fraction of the body size: a body keeps its factorised iteration matrix while
    /// its displacement, less its rigid motion, is this close to the state it was
    /// assembled at (same h), and solves with it turned by that rotation; 0: every
    /// step assembles and factorises it (TangentReuse)
    double tangent_reuse = 0;

    static void
    declare(dealii::ParameterHandler &prm);
    void
    parse(dealii::ParameterHandler &prm);
  };
} // namespace softgrain
