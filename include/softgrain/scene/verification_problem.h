#pragma once

#include <softgrain/body/deformable_body.h>
#include <softgrain/io/json_summary.h>
#include <softgrain/solver/static_solver.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace softgrain
{
  /// A single-body static problem with a known answer: the mesh, the boundary data and
  /// loads, and the quantity compared with the exact or published value. The
  /// VerificationScene runs it once or as a refinement study.
  class VerificationProblem
  {
  public:
    virtual ~VerificationProblem() = default;

    virtual void
    make_mesh(Triangulation<2> &tria, unsigned int refinement) const = 0;

    virtual std::vector<DirichletCondition<2>>
    dirichlet_conditions() const = 0;

    virtual DeadLoad<2>
    dead_load() const
    {
      return {};
    }

    /// Name of the quantity of interest (a summary.json key).
    virtual std::string
    quantity_name() const = 0;

    /// The quantity at the body's current (converged) state.
    virtual double
    quantity(const DeformableBody<2> &body) const = 0;

    /// Exact or published value of the quantity; NaN if there is none.
    virtual double
    reference_quantity() const
    {
      return std::numeric_limits<double>::quiet_NaN();
    }

    /// The exact displacement for L2/H1 errors; nullptr if there is none.
    virtual const Function<2> *
    exact_displacement() const
    {
      return nullptr;
    }

    /// Adds problem-specific keys to summary.json.
    virtual void
    add_to_summary(const DeformableBody<2> &body,
                   double                   quantity,
                   JsonSummary             &summary) const
    {
      (void)body;
      summary.set(quantity_name(), quantity);
    }
  };

  namespace verification_problems
  {
    /// Declares the subsections of all verification problems.
    void
    declare(ParameterHandler &prm);

    /// The problem named by the "Scene" entry, parsed from its own subsection.
    std::unique_ptr<VerificationProblem>
    create(const std::string           &scene,
           ParameterHandler            &prm,
           const NeoHookeanPlaneStrain &material);
  } // namespace verification_problems
} // namespace softgrain
