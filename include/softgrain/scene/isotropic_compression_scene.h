#pragma once

#include <softgrain/analysis/bulk_modulus_models.h>
#include <softgrain/analysis/granular_stress.h>
#include <softgrain/base/thread_limit.h>
#include <softgrain/contact/body_contact.h>
#include <softgrain/io/level_output.h>
#include <softgrain/io/output_directory.h>
#include <softgrain/scene/contact_scene_parameters.h>
#include <softgrain/scene/disk_packing.h>
#include <softgrain/scene/level_runner.h>
#include <softgrain/scene/scene.h>

#include <iosfwd>
#include <memory>
#include <vector>

namespace softgrain
{
  /// The paper's test: N_p soft disks (diameters uniform in [d_min, ratio d_min], mean
  /// 1), deposited geometrically in a square box (make_sample), compressed by four
  /// frictionless pressure-controlled walls through the pressure programme, each level
  /// held until equilibrium (LevelRunner). Every level gives one row of
  /// statistics.csv (wall and granular pressure, stress, phi, Z, rattlers, sigma_l,
  /// eps_l, K, checks, cost); summary.json gets Z_0, phi_0, the fit of Z - Z_0 = k (phi
  /// - phi_0)^alpha, phi_max of Eq. (k2) and the R^2 of Eqs. (k1), (k2) against the
  /// measured K (bulk_modulus_models::assess).
  class IsotropicCompressionScene : public Scene
  {
  public:
    struct LevelResult
    {
      double        applied_P_over_E = 0, P_over_E = 0;
      GranularState granular;            ///< stresses divided by E
      double        phi             = 0; ///< polygon areas / box area
      double        phi_fe          = 0; ///< finite-element areas / box area
      double        max_area_change = 0;
      /// over d_min: over all steps of the level (the transients after a pressure
      /// increase too), and at the equilibrium state (the level's last step)
      double max_penetration = 0, penetration = 0;
      /// the largest overlap of two bodies on their curved boundaries at
      /// equilibrium, over the smaller one's area (analysis/body_overlap)
      double                  max_overlap   = 0;
      unsigned int            node_contacts = 0;
      LevelRunner::Statistics run; ///< steps, cuts, solver work of the level
      double seconds = 0;          ///< the level's wall time, measurements included

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &applied_P_over_E &P_over_E &granular &phi &phi_fe &max_area_change
            &max_penetration &penetration &max_overlap &node_contacts &run &seconds;
      }
    };

    /// Parses, checks and places the sample (throws InputError); touches no file.
    IsotropicCompressionScene(dealii::ParameterHandler &prm, std::ostream *log);

    void
    run() override;

    /// Goes on with the run whose folder is the Output directory from its newest
    /// valid checkpoint (the scene built from that folder's parameters.prm).
    void
    resume() override;

    void
    record_contact_problems(const ContactProblemRecorder::Settings &settings) override;

    /// The compression. With @p write_files (run() does it) statistics.csv and
    /// summary.json (with "complete": false) are rewritten after every level, and
    /// VTU/PVD and the snapshots are written; without, nothing is written (tests).
    std::vector<LevelResult>
    compress(bool write_files = false);

    const std::vector<Disk> &
    sample() const
    {
      return packing.disks;
    }
    double
    box_side() const
    {
      return packing.side;
    }

  private:
    void
    write_statistics(const std::vector<LevelResult> &levels) const;
    /// summary.json of the levels so far: the fits, the extremes, whether the run
    /// is @p complete; the line of the fits to the log at the end
    void
    write_summary(const std::vector<LevelResult> &levels,
                  double                          seconds,
                  bool                            complete) const;
    /// the progress line of level @p l
    void
    log_level(std::size_t        l,
              std::size_t        n_levels,
              const LevelResult &row,
              double             elapsed) const;

    /// compress(true) and the summary; a stop by a signal says how to resume
    void
    run_levels();
    /// the checkpoint of the level loop: next level @p next (in the middle of it if
    /// the runner is), the rows so far, the seconds so far, the state of everything
    void
    write_checkpoint(unsigned int                    next,
                     const std::vector<LevelResult> &levels,
                     double                          seconds,
                     const LevelOutput              &files,
                     const MoreauJeanIntegrator     &integrator,
                     const TimeStepController       &time_steps,
                     const LevelRunner              &runner) const;

    OutputDirectory output;
    /// --write-contact-problems: what to write, and the writer of run() or resume()
    ContactProblemRecorder::Settings        recording;
    std::unique_ptr<ContactProblemRecorder> recorder;
    /// resume(): the checkpoint's payload, loaded by compress()
    std::string checkpoint_payload;
    /// the run's wall time, the part before a resume included [s]
    double                          run_seconds = 0;
    ContactSceneParameters          common;
    BodyContact::Parameters         body_contact;
    SampleParameters                sample_parameters;
    bulk_modulus_models::Parameters models;
    ThreadLimit                     threads;
    Sample                          packing;
    std::ostream                   *log;
  };
} // namespace softgrain
