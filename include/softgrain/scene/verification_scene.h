#pragma once

#include <softgrain/base/thread_limit.h>
#include <softgrain/body/deformable_body.h>
#include <softgrain/io/output_directory.h>
#include <softgrain/io/output_parameters.h>
#include <softgrain/scene/mesh_parameters.h>
#include <softgrain/scene/refinement_study.h>
#include <softgrain/scene/scene.h>
#include <softgrain/scene/verification_problem.h>
#include <softgrain/solver/static_solver.h>

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace softgrain
{
  /// Runs a VerificationProblem: once (statistics.csv per load step, summary.json,
  /// optional VTU/PVD), or as a refinement study over lists of degrees and refinement
  /// levels (convergence.csv: error against run time). Parameters: top-level "Scene" and
  /// "Output directory", subsections "Mesh", "Refinement study", "Output", and those of
  /// the body, the material and the static solver.
  class VerificationScene : public Scene
  {
  public:
    struct CaseResult
    {
      unsigned int degree         = 0;
      unsigned int refinement     = 0;
      unsigned int cells          = 0;
      std::size_t  dofs           = 0;
      double       quantity       = 0;
      double       reference      = 0;
      double       error_quantity = 0; ///< |q - q_ref| / |q_ref| (absolute if q_ref = 0)
      bool         has_exact      = false;
      double       error_L2       = 0; ///< relative L2 displacement error
      double       error_H1       = 0; ///< relative H1-seminorm displacement error
      unsigned int newton_iterations = 0;
      unsigned int steps             = 0;
      unsigned int cuts              = 0;
      double       min_J             = 1;
      double       max_J             = 1;
      double       assembly_seconds  = 0;
      double       solve_seconds     = 0;
      double       total_seconds     = 0;
    };

    /// Parses and checks everything (throws InputError); touches no file.
    VerificationScene(ParameterHandler &prm, std::ostream *log);
    ~VerificationScene() override;

    void
    run() override;

    /// One solve at the given degree and refinement (no files written unless
    /// @p write_output).
    CaseResult
    run_case(unsigned int degree, unsigned int refinement, bool write_output);

    /// The cases of a refinement study, in order; empty if the study is disabled.
    const std::vector<std::pair<unsigned int, unsigned int>> &
    study_cases() const
    {
      return cases;
    }

    const NeoHookeanPlaneStrain &
    material() const
    {
      return law;
    }

  private:
    void
    check_size(unsigned int degree, unsigned int refinement) const;

    std::string                                        scene_name;
    OutputDirectory                                    output;
    OutputParameters                                   output_parameters;
    ThreadLimit                                        threads;
    MeshParameters                                     mesh;
    RefinementStudy                                    study;
    NeoHookeanPlaneStrain                              law;
    FiniteElementParameters                            fe_parameters;
    StaticSolver<2>::Parameters                        solver_parameters;
    std::vector<std::pair<unsigned int, unsigned int>> cases;
    std::unique_ptr<VerificationProblem>               problem;
    std::ostream                                      *log;
  };
} // namespace softgrain
