#pragma once

#include <softgrain/base/exceptions.h>
#include <softgrain/contact/contact_candidate.h>
#include <softgrain/contact/contact_detection.h>
#include <softgrain/contact/contact_solver.h>
#include <softgrain/contact/rigid_wall.h>
#include <softgrain/solver/integrated_body.h>
#include <softgrain/solver/moreau_jean_parameters.h>
#include <softgrain/solver/step_report.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace softgrain
{
  class ContactProblemRecorder;

  /// Non-smooth contact dynamics of deformable bodies among rigid walls (Moreau-Jean).
  /// Per time step h and body, the theta-scheme
  ///   M (v+ - v) = h [theta f(u+) + (1 - theta) f(u)] - h C v+ + H r,
  ///   u+ = u + h [theta v+ + (1 - theta) v]
  /// is solved by one Newton loop over all bodies on v+ (IntegratedBody). Inside every
  /// Newton iteration the contact problem u_c = W r + q is condensed from each body's
  /// factorised iteration matrix (ContactCondensation) and solved with warm start
  /// (ContactSolver): Signorini on the gap predicted at the end of the step (g+ >= 0,
  /// r_n >= 0, g+ r_n = 0), Coulomb on the tangential velocity. Contacts are detected
  /// at the start of each step (ContactDetection); a step whose end state penetrates
  /// is repeated with the missed nodes, or with its contacts relinearised at the end
  /// state. The per-body work runs in parallel over bodies; everything that sums over
  /// bodies is done in body order, so results do not depend on the number of threads.
  class MoreauJeanIntegrator
  {
  public:
    using Parameters = MoreauJeanParameters;

    /// A repeat of a step whose end state still penetrates is made at most this many
    /// times; then the step is accepted if its penetration is within 'Maximum
    /// penetration', and failed otherwise.
    static constexpr unsigned int max_repeats = 3;
    /// A node that penetrates at the end of a step by more than this fraction of the
    /// alert distance without having been a candidate makes the step repeat with it.
    static constexpr double missed_node_fraction = 0.1;
    /// A node that moves further than this fraction of the body size in one step could
    /// pass through a neighbour unseen (the detection trusts depths up to it): the
    /// step fails.
    static constexpr double max_node_travel = 0.1;

    /// Bodies of mass density @p density [kg/m^2] among @p walls (which the
    /// integrator moves); @p length_scale is the body size d [m].
    MoreauJeanIntegrator(std::vector<DeformableBody<2> *> bodies,
                         std::vector<RigidWall>          &walls,
                         double                           density,
                         const Parameters                &parameters,
                         const ContactSolver::Parameters &contact_solver_parameters,
                         const BodyContact::Parameters   &body_contact_parameters,
                         double                           length_scale,
                         const ContactDiscretisation     &discretisation = {});
    /// One body among walls (no body-body detection is built).
    MoreauJeanIntegrator(DeformableBody<2>               &body,
                         std::vector<RigidWall>          &walls,
                         double                           density,
                         const Parameters                &parameters,
                         const ContactSolver::Parameters &contact_solver_parameters,
                         double                           length_scale,
                         const ContactDiscretisation     &discretisation = {});
    ~MoreauJeanIntegrator();

    /// One step of length @p h. On failure (J <= 0, Newton or the contact solver not
    /// converging, a node too deep or too fast) the state is left as it was and the
    /// report says why; the caller cuts h.
    StepReport
    step(double h);

    /// Normal force on wall @p w from the contacts of the last step (sum r_n / h) [N/m].
    double
    wall_contact_force(unsigned int w) const
    {
      return wall_force[w];
    }
    const std::vector<double> &
    wall_contact_forces() const
    {
      return wall_force;
    }

    /// The contacts of the last step that carry an impulse.
    const std::vector<Contact> &
    contacts() const
    {
      return active;
    }
    unsigned int
    n_bodies() const
    {
      return bodies.size();
    }
    const std::vector<DeformableBody<2>::BoundaryNode> &
    nodes(unsigned int body = 0) const
    {
      return bodies[body]->boundary();
    }
    /// The boundary of body @p b as its chain of faces (throws if it has none).
    const BoundaryCurve &
    boundary_curve(unsigned int b = 0) const
    {
      return bodies[b]->boundary_curve();
    }
    /// Current position of boundary node @p a of body @p b.
    Point<2>
    node_position(unsigned int a, unsigned int b = 0) const
    {
      return bodies[b]->position(a);
    }

    /// Velocity of body @p b, one entry per DoF of its displacement [m/s]: set it for
    /// initial conditions.
    Vector<double> &
    velocity(unsigned int b = 0)
    {
      return bodies[b]->velocity();
    }

    const Parameters &
    parameters() const
    {
      return settings;
    }

    /// Hands every contact solve from now on to @p recorder (which writes the ones it
    /// chooses; nullptr: none). The recorder must outlive the steps.
    void
    record_contact_problems(ContactProblemRecorder *recorder_)
    {
      recorder = recorder_;
    }

    /// The state between two steps (checkpoints): every body's, the walls', the last
    /// step's contacts, wall forces and warm starts. Loading rebuilds the bodies' kept
    /// factorisations.
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int);

  private:
    /// The candidates at the current state (ContactDetection::detect).
    std::vector<ContactCandidate>
    detect(double                          h,
           const std::set<NodeAntagonist> &forced   = {},
           double                         *too_deep = nullptr) const;
    /// The step proper; step() repeats it with missed nodes @p forced into detection
    /// and with the node-to-segment contacts @p relinearised at the end state of the
    /// previous attempt (added to, or replacing those of the same key in, the
    /// detection at the start). @p repeat: the step was attempted at this h from this
    /// state before (the bodies' linearisation at the start iterate is reused).
    StepReport
    attempt(double                               h,
            const std::set<NodeAntagonist>      &forced,
            const std::vector<ContactCandidate> &relinearised,
            bool                                 repeat);
    /// The end of an accepted attempt: the bodies' and walls' new state, the contacts'
    /// impulses, forces, end gaps and warm starts, penetration and kinetic energy.
    void
    accept(const IntegratedBody::Step    &step,
           std::vector<ContactCandidate> &candidates,
           const Eigen::VectorXd         &r,
           const std::vector<double>     &wall_velocity,
           StepReport                    &report);
    /// Runs @p f(body) for every body, in parallel.
    template <typename Function>
    void
    for_each_body(const Function &f);

    std::vector<std::unique_ptr<IntegratedBody>> bodies;
    std::vector<RigidWall>                      &walls;
    Parameters                                   settings;
    ContactDetection                             detection;
    ContactSolver                                contact_solver;
    double                                       length_scale;
    std::vector<Contact>                         active;
    /// the rows of the last attempt (a repeat blends its end-state rows with them)
    std::vector<ContactCandidate> last_rows;
    std::vector<double>           wall_force;
    WarmStart                     warm_start;
    ContactProblemRecorder       *recorder = nullptr;
  };

  template <class Archive>
  void
  MoreauJeanIntegrator::serialize(Archive &ar, const unsigned int)
  {
    unsigned int n = bodies.size();
    ar          &n;
    if (n != bodies.size())
      throw InputError("the checkpoint holds " + std::to_string(n) +
                       " bodies, the scene " + std::to_string(bodies.size()));
    for (auto &body : bodies)
      {
        const unsigned int n_dofs = body->body().n_dofs();
        body->serialize(ar, 0);
        if (body->body().displacement().size() != n_dofs ||
            body->velocity().size() != n_dofs)
          throw InputError("the checkpoint's bodies have other DoFs than the scene's");
        if constexpr (Archive::is_loading::value)
          body->rebuild_kept_factorisation(settings, length_scale);
      }
    ar &walls &active &wall_force;
    // the warm starts, as flat lists (boost has no std::tuple)
    std::vector<long long> keys;
    std::vector<double>    impulses;
    if constexpr (Archive::is_saving::value)
      for (const auto &[key, r] : warm_start)
        {
          keys.insert(keys.end(),
                      {std::get<0>(key),
                       std::get<1>(key),
                       std::get<2>(key),
                       std::get<3>(key),
                       std::get<4>(key)});
          impulses.insert(impulses.end(), {r[0], r[1]});
        }
    ar &keys &impulses;
    if constexpr (Archive::is_loading::value)
      {
        warm_start.clear();
        for (std::size_t c = 0; 5 * c + 4 < keys.size() && 2 * c + 1 < impulses.size();
             ++c)
          warm_start[ContactKey(keys[5 * c],
                                keys[5 * c + 1],
                                static_cast<int>(keys[5 * c + 2]),
                                keys[5 * c + 3],
                                keys[5 * c + 4])] =
              Eigen::Vector2d(impulses[2 * c], impulses[2 * c + 1]);
      }
  }
} // namespace softgrain
