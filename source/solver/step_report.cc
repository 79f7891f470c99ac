#include <softgrain/solver/step_report.h>

namespace softgrain
{
  StepWork &
  StepWork::operator+=(const StepWork &other)
  {
    contact_solves += other.contact_solves;
    nlgs_sweeps += other.nlgs_sweeps;
    active_set_iterations += other.active_set_iterations;
    primal_iterations += other.primal_iterations;
    active_set_factorisations += other.active_set_factorisations;
    body_factorisations += other.body_factorisations;
    assembly_seconds += other.assembly_seconds;
    factorisation_seconds += other.factorisation_seconds;
    condensation_seconds += other.condensation_seconds;
    detection_seconds += other.detection_seconds;
    contact_seconds += other.contact_seconds;
    return *this;
  }
} // namespace softgrain
