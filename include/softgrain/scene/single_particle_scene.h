#pragma once

#include <softgrain/base/thread_limit.h>
#include <softgrain/io/level_output.h>
#include <softgrain/io/output_directory.h>
#include <softgrain/scene/contact_scene_parameters.h>
#include <softgrain/scene/level_runner.h>
#include <softgrain/scene/refinement_study.h>
#include <softgrain/scene/scene.h>

#include <array>
#include <functional>
#include <iosfwd>
#include <memory>
#include <vector>

namespace softgrain
{
  /// The paper's single-particle test: one disk of diameter d in a square box of side
  /// d (phi_p0 = pi/4), four frictionless walls. Pressure mode: P/E is raised through
  /// the pressure programme, each level held until equilibrium (LevelRunner);
  /// statistics.csv gets one row per level and summary.json the fit of
  /// P/E = -b ln((phi_max - phi)/(phi_max - phi_0)). Velocity mode: the walls close to
  /// the box of "Target solid fraction" and P/E is measured there; with "Refinement
  /// study/Enabled" this runs for every (k, level) and writes convergence.csv (error
  /// against the finest case). Configuration "plates": the disk between two plates
  /// under a force P per unit length, with the contact half-width and approach
  /// compared with Hertz in summary.json.
  class SingleParticleScene : public Scene
  {
  public:
    /// subsection "Single particle"
    struct Parameters
    {
      double       diameter            = 1;
      double       box_ratio           = 1; ///< initial box side / d
      bool         plates              = false;
      unsigned int contact_refinements = 0;
      double       contact_radius      = 0.2; ///< over d
      double       target_phi          = 0.9; ///< velocity mode
      /// reference angle of the contact edges for the edge-fitted mesh [rad]; 0: the
      /// 5-cell hyper_ball
      double edge_angle = 0;
      /// a refinement study's refinements are layers of refinement at the contact
      /// edges (on the mesh of Mesh/Global refinement) instead of global ones
      bool study_refines_edges = false;

      static void
      declare(dealii::ParameterHandler &prm);
      void
      parse(dealii::ParameterHandler &prm);
    };

    struct LevelResult
    {
      double                  applied_P_over_E = 0;
      double                  P_over_E    = 0; ///< mean wall force / wall length, over E
      double                  phi         = 0;
      double                  area_change = 0;     ///< (A - A_0) / A_0 of the disk
      double                  max_penetration = 0; ///< over d, all steps of the level
      LevelRunner::Statistics run;                 ///< steps, cuts, solver work
      double                  seconds = 0;
      std::vector<Point<2>>   shape; ///< boundary node positions at equilibrium

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &applied_P_over_E &P_over_E &phi &area_change &max_penetration &run &seconds
            &shape;
      }
    };

    struct RunResult
    {
      unsigned int             degree = 0, refinement = 0, cells = 0;
      std::size_t              dofs = 0;
      std::vector<LevelResult> levels;
      double                   phi_0 = 0, total_seconds = 0;
      double                   hertz_half_width = 0, approach = 0; ///< plates only
      std::size_t              contact_nodes = 0;
      /// box: the reference angle at which the contact with the walls ends, from
      /// the gaps of the first free nodes (mean of the 8 edges) [rad]; 0 if none
      double contact_edge_angle = 0;
      /// plates: the relative L2 error of the contact pressure on the bottom plate
      /// against Hertz's p0 sqrt(1 - x^2 / a^2), and the profile (x, p_h, p)
      double                             hertz_pressure_error = 0;
      std::vector<std::array<double, 3>> hertz_profile;

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &degree &refinement &cells &dofs &levels &phi_0 &total_seconds
            &hertz_half_width &approach &contact_nodes &contact_edge_angle
                &hertz_pressure_error &hertz_profile;
      }
    };

    /// How run_case() writes checkpoints and resumes: @p write gets the case's state
    /// (an opaque payload) between two steps when due and after every level;
    /// @p resume_from is such a state to go on from (empty: from the start).
    struct CaseCheckpoints
    {
      std::function<void(const std::string &case_state)> write;
      std::string                                        resume_from;
      double                                             interval = 0; ///< [s], 0: none
    };

    /// Parses and checks everything (throws InputError); touches no file.
    SingleParticleScene(dealii::ParameterHandler &prm, std::ostream *log);

    void
    run() override;

    /// Goes on with the run (or the refinement study) whose folder is the Output
    /// directory from its newest valid checkpoint.
    void
    resume() override;

    void
    record_contact_problems(const ContactProblemRecorder::Settings &settings) override;

    /// One compression at degree @p k and refinement @p level (global refinements, or
    /// with 'Study refines = contact edges' the layers of refinement at the contact
    /// edges); VTU per level into @p files if given.
    RunResult
    run_case(unsigned int                                  k,
             unsigned int                                  level,
             LevelOutput                                  *files       = nullptr,
             const std::function<void(const RunResult &)> &after_level = {},
             const CaseCheckpoints                        *checkpoints = nullptr) const;

    const std::vector<double> &
    pressure_levels() const
    {
      return common.programme.levels;
    }

  private:
    /// the disk of degree @p k after @p level global refinements and @p local ones
    /// (around the contact edges if fitted, else around the first contact points)
    std::unique_ptr<DeformableBody<2>>
    make_disk(unsigned int                 k,
              unsigned int                 level,
              unsigned int                 local,
              const NeoHookeanPlaneStrain &law) const;
    /// the run or the study from case @p first_case on, with the cases @p done before
    /// it and the state @p case_state of case first_case (empty: from its start)
    void
    run_cases(unsigned int           first_case,
              std::vector<RunResult> done,
              const std::string     &case_state) const;
    /// the study's tables from its cases
    void
    write_study(const std::vector<RunResult> &runs) const;
    /// a checkpoint: the cases done, case @p current and its state
    void
    write_checkpoint(unsigned int                  current,
                     const std::vector<RunResult> &done,
                     const std::string            &case_state) const;
    void
    write_results(const RunResult &run, bool final) const;

    void
    /// @p final: the run is complete (else the levels so far of a running case)
    write_summary(const RunResult           &run,
                  const std::vector<double> &phi,
                  const std::vector<double> &P,
                  bool                       final) const;

    OutputDirectory output;
    /// --write-contact-problems: what to write, and the writer of run() or resume()
    ContactProblemRecorder::Settings        recording;
    std::unique_ptr<ContactProblemRecorder> recorder;
    /// resume(): the checkpoint's payload
    std::string            checkpoint_payload;
    ContactSceneParameters common;
    Parameters             particle;
    RefinementStudy        study;
    ThreadLimit            threads;
    std::ostream          *log;
  };
} // namespace softgrain
