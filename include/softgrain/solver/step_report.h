#pragma once

#include <string>

namespace softgrain
{
  /// The cost of a time step's attempts: phase times and the work of the solvers.
  struct StepWork
  {
    /// contact problems solved, NLGS sweeps in them, and the sets the frictionless
    /// active set methods solved (all, those of its primal Lawson-Hanson fallback)
    /// with the factorisations they took (the others were updates of one)
    unsigned int contact_solves = 0, nlgs_sweeps = 0;
    unsigned int active_set_iterations = 0, primal_iterations = 0,
                 active_set_factorisations = 0;
    /// bodies whose iteration matrix was assembled and factorised (the others kept an
    /// earlier step's: Time integration/Tangent reuse tolerance)
    unsigned int body_factorisations = 0;
    /// wall time of the phases [s]; the per-body phases are summed over bodies (they
    /// run in parallel, so the sum may exceed the wall time)
    double assembly_seconds = 0, factorisation_seconds = 0, condensation_seconds = 0,
           detection_seconds = 0, contact_seconds = 0;

    StepWork &
    operator+=(const StepWork &other);

    /// all of it (checkpoints)
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &contact_solves &nlgs_sweeps &active_set_iterations &primal_iterations
          &active_set_factorisations &body_factorisations &assembly_seconds
              &factorisation_seconds &condensation_seconds &detection_seconds
                  &contact_seconds;
    }
  };

  /// What one MoreauJeanIntegrator::step() did.
  struct StepReport
  {
    bool         converged = false;
    std::string  failure; ///< why not
    unsigned int newton_iterations = 0;
    double       nlgs_error        = 0; ///< natural-map error of the last contact solve
    unsigned int candidates        = 0;
    unsigned int active_contacts   = 0;
    double       max_penetration   = 0; ///< max(-gap) over contacts and wall nodes [m]
    unsigned int deepest_body      = 0; ///< the body of that node
    double       min_J = 1, max_J = 1;
    double       kinetic_energy = 0;
    /// the largest kinetic energy of one body and that body (a rattler or a chattering
    /// contact shows here; the sum hides it)
    double       max_body_kinetic_energy = 0;
    unsigned int most_kinetic_body       = 0;
    unsigned int mass_shifts             = 0; ///< shifted factorisations (all bodies)
    /// repetitions of the step with nodes that were not candidates at its start but
    /// penetrated by its end, or with its contacts relinearised at its end state
    unsigned int repeats = 0;
    StepWork     work; ///< of all attempts of the step, the repeated ones too

    /// all of it (checkpoints)
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &converged &failure &newton_iterations &nlgs_error &candidates &active_contacts
          &max_penetration &deepest_body &min_J &max_J &kinetic_energy
              &max_body_kinetic_energy &most_kinetic_body &mass_shifts &repeats &work;
    }
  };
} // namespace softgrain
