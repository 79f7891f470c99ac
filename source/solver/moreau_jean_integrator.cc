#include <softgrain/base/wall_clock.h>
#include <softgrain/io/contact_problem_recorder.h>
#include <softgrain/solver/contact_condensation.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <deal.II/base/parallel.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace softgrain
{
  namespace
  {
    ContactDetection::Settings
    detection_settings(const MoreauJeanParameters    &parameters,
                       const BodyContact::Parameters &body_contact,
                       const double                   length_scale,
                       const ContactDiscretisation   &discretisation)
    {
      ContactDetection::Settings s;
      s.theta               = parameters.theta;
      s.alert_distance      = parameters.alert_distance * length_scale;
      s.length_scale        = length_scale;
      s.body_contact        = body_contact;
      s.discretisation      = discretisation;
      s.maximum_penetration = parameters.maximum_penetration * length_scale;
      return s;
    }

    /// The update below which Newton stops after its first iteration whatever the
    /// tolerance (round-off) [fraction of the body size].
    constexpr double round_off_update = 1e-14;
  } // namespace

  MoreauJeanIntegrator::MoreauJeanIntegrator(
      std::vector<DeformableBody<2> *> bodies_,
      std::vector<RigidWall>          &walls_,
      const double                     density,
      const Parameters                &parameters,
      const ContactSolver::Parameters &contact_solver_parameters,
      const BodyContact::Parameters   &body_contact_parameters,
      const double                     length,
      const ContactDiscretisation     &discretisation)
      : walls(walls_)
      , settings(parameters)
      , detection(detection_settings(
            parameters, body_contact_parameters, length, discretisation))
      , contact_solver(contact_solver_parameters)
      , length_scale(length)
      , wall_force(walls_.size(), 0.0)
  {
    for (DeformableBody<2> *body : bodies_)
      {
        bodies.push_back(std::make_unique<IntegratedBody>(
            *body, density, discretisation.linear_multipliers));
        if (discretisation.on_curve())
          bodies.back()->boundary_curve(); // throws if the boundary has no faces
      }
  }

  MoreauJeanIntegrator::MoreauJeanIntegrator(
      DeformableBody<2>               &body,
      std::vector<RigidWall>          &walls_,
      const double                     density,
      const Parameters                &parameters,
      const ContactSolver::Parameters &contact_solver_parameters,
      const double                     length,
      const ContactDiscretisation     &discretisation)
      : MoreauJeanIntegrator(std::vector<DeformableBody<2> *>{&body},
                             walls_,
                             density,
                             parameters,
                             contact_solver_parameters,
                             BodyContact::Parameters(),
                             length,
                             discretisation)
  {
  }

  MoreauJeanIntegrator::~MoreauJeanIntegrator() = default;

  template <typename Function>
  void
  MoreauJeanIntegrator::for_each_body(const Function &f)
  {
    dealii::parallel::apply_to_subranges(
        0u,
        static_cast<unsigned int>(bodies.size()),
        [&](const unsigned int begin, const unsigned int end) {
          for (unsigned int b = begin; b < end; ++b)
            f(b, *bodies[b]);
        },
        1);
  }

  std::vector<ContactCandidate>
  MoreauJeanIntegrator::detect(const double                    h,
                               const std::set<NodeAntagonist> &forced,
                               double                         *too_deep) const
  {
    std::vector<BoundaryKinematics> kinematics;
    kinematics.reserve(bodies.size());
    for (const auto &body : bodies)
      kinematics.push_back(body->kinematics());
    // the contacts that carry force now (points to curve keeps their rows between
    // sample points while there is a dip)
    std::set<NodeAntagonist> held;
    if (detection.rows_follow_dips())
      for (const Contact &c : active)
        held.insert(node_antagonist(c));
    return detection.detect(kinematics, walls, wall_force, h, forced, too_deep, held);
  }

  StepReport
  MoreauJeanIntegrator::step(const double h)
  {
    // what a repetition restores besides the bodies (which restore themselves)
    const std::vector<RigidWall> walls0      = walls;
    const std::vector<double>    wall_force0 = wall_force;
    const WarmStart              warm_start0 = warm_start;
    const std::vector<Contact>   active0     = active;
    // a node that penetrates by more than this at the end of the step without having
    // been a candidate: the detection did not foresee the step's motion (typically the
    // first step after a pressure increase), so the step is repeated with it
    const double tolerance =
        missed_node_fraction * settings.alert_distance * length_scale;
    const auto undo_step = [&]() {
      for (auto &body : bodies)
        body->restore();
      walls      = walls0;
      wall_force = wall_force0;
      warm_start = warm_start0;
      active     = active0;
    };
    std::set<NodeAntagonist>      forced;
    std::vector<ContactCandidate> relinearised;
    StepWork                      discarded; // the work of repeated attempts counts too
    for (unsigned int repeat = 0;; ++repeat)
      {
        StepReport report = attempt(h, forced, relinearised, repeat > 0);
        report.repeats    = repeat;
        report.work += discarded;
        if (!report.converged)
          return report;
        std::set<NodeAntagonist> was_candidate;
        for (const auto &c : last_rows)
          was_candidate.insert(node_antagonist(c.contact));
        const std::size_t n_forced = forced.size();
        double            too_deep = 0;
        const WallClock   end_detection;
        const auto        at_end = detect(0, {}, &too_deep);
        report.work.detection_seconds += end_detection.seconds();
        // a node this deep inside another body is no contact the step can resolve (it
        // would be dropped, and the bodies pass through each other): the step failed
        if (too_deep > 0)
          {
            undo_step();
            report.converged = false;
            report.failure   = "a node " + std::to_string(too_deep / length_scale) +
                             " body sizes inside another body";
            return report;
          }
        // the penetration with the end state's own geometry (the contacts' end gaps
        // use the geometry of the detection, which the step moved)
        double body_penetration = 0;
        for (const auto &c : at_end)
          {
            report.max_penetration = std::max(report.max_penetration, -c.gap0);
            if (c.contact.wall < 0)
              body_penetration = std::max(body_penetration, -c.gap0);
          }
        if (repeat == max_repeats)
          {
            // the linearisation did not converge to the end state (in frictionless
            // packings at P/E > 0.01 a node slid 0.06 d back and forth along its
            // segment between the repeats, 5e-3 d inside at the end): a smaller step,
            // whose second-order gap error is a quarter
            if (body_penetration > settings.maximum_penetration * length_scale)
              {
                undo_step();
                report.converged = false;
                report.failure   = "the end state penetrates " +
                                 std::to_string(body_penetration / length_scale) +
                                 " body sizes after " + std::to_string(max_repeats) +
                                 " relinearisations";
              }
            return report;
          }
        for (const auto &c : at_end)
          if (c.gap0 < -tolerance && was_candidate.count(node_antagonist(c.contact)) == 0)
            forced.insert(node_antagonist(c.contact));
        // the contact geometry (segment, normal, weights) is that of the start of the
        // step; where a node slid past a vertex of its master polygon or the master
        // turned, the end state penetrates although the linearised gap is closed, and
        // the next step would push the node out at -gap / h (energy from nowhere: the
        // violent episodes of frictionless packings at P/E >= 0.3). Such a step is
        // repeated with the contacts linearised at its end state x1:
        //   g(x) ~ g(x1) + n1 . (x - x1), x - x1 = h theta (v_rel - v1_rel),
        // kept beside the start's (a node at a reflex vertex needs both segments)
        // (and a step whose end state is deeper than Maximum penetration is repeated
        // too: below the missed-node tolerance it was taken as it was, and points to
        // curve at N_p = 256 ended two levels 1e-3 d inside, with lenses of 3e-4)
        if (body_penetration <=
                std::min(tolerance, settings.maximum_penetration * length_scale) &&
            forced.size() == n_forced)
          return report;
        // under-relaxed: blended with the attempt's row of the same key (with the end
        // state's rows alone, a node on a turning master segment went back and forth
        // between two end states, 1e-3 d inside at each, from repeat to repeat: of 216
        // repeated steps of the N_p = 256 sample 84 ended within the tolerance, and 38
        // were cut; blended half and half, 354 of 356, none cut)
        const double                      weight = settings.relinearisation_weight;
        std::map<ContactKey, std::size_t> attempt_row;
        if (weight < 1)
          for (std::size_t k = 0; k < last_rows.size(); ++k)
            attempt_row[contact_key(last_rows[k].contact)] = k;
        std::vector<ContactCandidate> at_end_linearised;
        for (auto c : at_end)
          if (c.contact.wall < 0)
            {
              const double v_n = c.normal_and_tangent([&](const ContactTerm &term) {
                                    return bodies[term.body]->node_velocity(term.node);
                                  }).first;
              c.gap0 -= h * settings.theta * v_n;
              const auto row = attempt_row.find(contact_key(c.contact));
              at_end_linearised.push_back(
                  row == attempt_row.end()
                      ? c
                      : blended_row(last_rows[row->second], c, weight));
            }
        merge_by_key(relinearised, at_end_linearised);
        discarded = report.work; // includes the earlier attempts
        undo_step();
      }
  }

  StepReport
  MoreauJeanIntegrator::attempt(const double                         h,
                                const std::set<NodeAntagonist>      &forced,
                                const std::vector<ContactCandidate> &relinearised,
                                const bool                           repeat)
  {
    StepReport                 report;
    const IntegratedBody::Step step{h, length_scale, repeat, &settings};
    const double               step_scale = settings.theta * h;

    // --- detection and the pattern of the step's contact problem
    WallClock detection_timer;
    auto      candidates = detect(h, forced);
    merge_by_key(candidates, relinearised);
    const unsigned int nc = candidates.size();
    report.candidates     = nc;
    std::vector<unsigned int> n_boundary_nodes;
    for (const auto &body : bodies)
      n_boundary_nodes.push_back(body->boundary().size());
    const ContactCondensation condensation(candidates, n_boundary_nodes, walls, h);
    report.work.detection_seconds = detection_timer.seconds();

    for (unsigned int b = 0; b < bodies.size(); ++b)
      bodies[b]->begin_attempt(step, condensation.contact_nodes(b).size());
    Eigen::VectorXd r(2 * nc);
    for (unsigned int c = 0; c < nc; ++c)
      {
        const auto it = warm_start.find(contact_key(candidates[c].contact));
        r.segment<2>(2 * c) =
            it != warm_start.end() ? it->second : Eigen::Vector2d::Zero();
      }
    const auto collect_work = [&]() {
      for (const auto &body : bodies)
        {
          report.work.assembly_seconds += body->assembly_seconds;
          report.work.factorisation_seconds += body->factorisation_seconds;
          report.work.condensation_seconds += body->condensation_seconds;
          report.work.body_factorisations += body->factorisations;
          report.mass_shifts += body->shifts;
        }
    };
    const auto fail = [&](const std::string &why) {
      for (auto &body : bodies)
        body->restore();
      report.converged = false;
      report.failure   = why;
      return report;
    };

    // --- Newton: linearise the bodies, solve the contacts, update the velocities
    std::vector<double> wall_velocity;
    for (unsigned int it = 1; it <= settings.max_newton; ++it)
      {
        report.newton_iterations = it;
        for_each_body([&](const unsigned int b, IntegratedBody &body) {
          body.linearise(step, it, condensation.contact_nodes(b));
        });
        report.min_J = 1e300;
        report.max_J = -1e300;
        for (const auto &body : bodies)
          {
            if (!body->ok())
              {
                collect_work();
                return fail(body->failure());
              }
            report.min_J = std::min(report.min_J, body->min_J);
            report.max_J = std::max(report.max_J, body->max_J);
          }

        if (nc > 0)
          {
            WallClock                                     contact_timer;
            std::vector<ContactCondensation::BodyIterate> iterates;
            for (const auto &body : bodies)
              iterates.push_back({&body->boundary(),
                                  &body->velocity_iterate(),
                                  &body->free_correction(),
                                  &body->columns()});
            const FrictionContactProblem problem =
                condensation.problem(iterates, step_scale);
            const bool      record = recorder != nullptr && recorder->next_solve();
            Eigen::VectorXd warm;
            if (record)
              warm = r;
            const auto result = contact_solver.solve(problem, r);
            report.work.nlgs_sweeps += result.nlgs_sweeps;
            report.work.active_set_iterations += result.active_set_iterations;
            report.work.primal_iterations += result.primal_iterations;
            report.work.active_set_factorisations += result.active_set_factorisations;
            report.work.contact_seconds += contact_timer.seconds();
            ++report.work.contact_solves;
            if (record) // after the clock: the file is not the solve's time
              recorder->write(
                  {problem, warm, r, contact_solver.parameters(), result, 0, 0});
            report.nlgs_error = result.error;
            if (!result.converged)
              {
                collect_work();
                return fail("contact solver did not converge (error " +
                            std::to_string(result.error) + ")");
              }
          }

        // dv = dv_free + A^-1 H r; walls: s' = free - r_n / m
        std::vector<std::vector<std::pair<unsigned int, Tensor<1, 2>>>> impulses;
        condensation.distribute(r, impulses, wall_velocity);
        std::vector<double> update(bodies.size(), 0.0);
        for_each_body([&](const unsigned int b, IntegratedBody &body) {
          update[b] = body.apply_impulses(
              impulses[b],
              [&](const unsigned int node) {
                return condensation.slot(b, node);
              },
              step_scale,
              length_scale);
        });
        const double largest = *std::max_element(update.begin(), update.end());
        if (largest <= settings.newton_tolerance ||
            (it > 1 && largest <= round_off_update) || settings.linearly_implicit)
          {
            report.converged = true;
            break;
          }
      }
    collect_work();
    if (!report.converged)
      return fail("Newton did not converge in " + std::to_string(settings.max_newton) +
                  " iterations");
    // a linearly implicit step was assembled at its start, not its end: an element
    // inverted by the update would make every later step fail, whatever its length
    if (settings.linearly_implicit)
      {
        std::vector<double> min_J(bodies.size(), 1.0);
        for_each_body([&](const unsigned int b, IntegratedBody &body) {
          min_J[b] = body.end_state_min_jacobian(step);
        });
        if (*std::min_element(min_J.begin(), min_J.end()) <= 0)
          return fail("J <= 0 at the end of the step");
      }
    // a node that moves further in one step than the depth the detection trusts can
    // pass through a neighbour unseen; in quasi-static levels no node comes near it
    // (the creep from the N_p = 1500 deposit moved ~1e-3 d per step), so such a step
    // is a failure of the step, not physics (an N_p = 1500 run accepted one that left a
    // body with a velocity that put a node 4.3 d inside another the step after, and no
    // cut of h recovered from it)
    {
      double moved = 0;
      for (const auto &body : bodies)
        moved = std::max(moved, body->largest_step_displacement(step));
      if (moved > max_node_travel * length_scale)
        return fail("a node moved " + std::to_string(moved / length_scale) +
                    " body sizes in one step");
    }
    accept(step, candidates, r, wall_velocity, report);
    last_rows = std::move(candidates);
    return report;
  }

  void
  MoreauJeanIntegrator::accept(const IntegratedBody::Step    &step,
                               std::vector<ContactCandidate> &candidates,
                               const Eigen::VectorXd         &r,
                               const std::vector<double>     &wall_velocity,
                               StepReport                    &report)
  {
    const double        h = step.h, theta = settings.theta;
    std::vector<double> kinetic_energy(bodies.size());
    for_each_body([&](const unsigned int b, IntegratedBody &body) {
      body.accept(step);
      kinetic_energy[b] = body.kinetic_energy();
    });
    for (unsigned int w = 0; w < walls.size(); ++w)
      {
        walls[w].position +=
            h * (theta * wall_velocity[w] + (1 - theta) * walls[w].velocity);
        walls[w].velocity = wall_velocity[w];
        wall_force[w]     = 0;
      }
    active.clear();
    warm_start.clear();
    for (unsigned int c = 0; c < candidates.size(); ++c)
      {
        const ContactCandidate &cc       = candidates[c];
        Contact                &contact  = candidates[c].contact;
        contact.r                        = r.segment<2>(2 * c);
        contact.force                    = contact.r / h;
        warm_start[contact_key(contact)] = contact.r;
        // the node, or the sample point sum_b N_b(xi) x_b of the slave face
        if (cc.sample_point)
          {
            contact.point = Point<2>();
            for (unsigned int k = 0; k < cc.n_terms; ++k)
              if (cc.terms[k].body == contact.body)
                contact.point += cc.terms[k].coefficient *
                                 bodies[contact.body]->position(cc.terms[k].node);
          }
        else
          contact.point = bodies[contact.body]->position(contact.node);
        // the gap at the end of the step with the geometry of the detection
        if (contact.wall >= 0)
          {
            // the node, or (mortar) the average of its faces' nodes
            Point<2> x;
            for (unsigned int k = 0; k < cc.n_terms; ++k)
              x += cc.terms[k].coefficient *
                   bodies[cc.terms[k].body]->position(cc.terms[k].node);
            contact.gap = walls[contact.wall].gap(x);
            wall_force[contact.wall] += contact.force(0);
          }
        else
          {
            // sum_k c_k x_k = node - segment point; the normal's origin is the segment
            contact.gap = cc.normal_and_tangent([&](const ContactTerm &term) {
                              return Tensor<1, 2>(bodies[term.body]->position(term.node));
                            }).first;
          }
        if (-contact.gap > report.max_penetration)
          {
            report.max_penetration = -contact.gap;
            report.deepest_body    = contact.body;
          }
        if (contact.r(0) > 0)
          {
            ++report.active_contacts;
            active.push_back(contact);
          }
      }
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const IntegratedBody &body = *bodies[b];
        for (unsigned int a = 0; a < body.boundary().size(); ++a)
          for (const auto &wall : walls)
            {
              const double penetration = -wall.gap(body.position(a));
              if (penetration > report.max_penetration)
                {
                  report.max_penetration = penetration;
                  report.deepest_body    = b;
                }
            }
        const double energy = kinetic_energy[b];
        report.kinetic_energy += energy;
        if (energy > report.max_body_kinetic_energy)
          {
            report.max_body_kinetic_energy = energy;
            report.most_kinetic_body       = b;
          }
      }
  }
} // namespace softgrain
