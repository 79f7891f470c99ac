#include <softgrain/base/exceptions.h>
#include <softgrain/contact/lemke_solver.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <deal.II/base/timer.h>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  void
  MoreauJeanIntegrator::Parameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Time integration");
    prm.declare_entry("Time step",
                      "2",
                      Patterns::Double(1e-12, 1e12),
                      "Initial and largest time step h [s]; after a cut it grows back by "
                      "1.5 per step. Keep (1 + h alpha) rho / h^2 above the compressive "
                      "geometric stiffness of the loaded body (~P/d^2): beyond that the "
                      "iteration matrix, and so W, become indefinite and the contact "
                      "problem has spurious solutions.");
    prm.declare_entry("Minimum time step",
                      "1e-6",
                      Patterns::Double(1e-15, 1e12),
                      "Smallest h before the run fails [s].");
    prm.declare_entry("Theta",
                      "1.0",
                      Patterns::Double(0.5, 1.0),
                      "Moreau-Jean theta in [0.5, 1]; theta > 0.5 damps numerically, "
                      "which a quasi-static compression wants [-].");
    prm.declare_entry("Density",
                      "1.0",
                      Patterns::Double(1e-12, 1e12),
                      "Mass density of the bodies per unit thickness [kg/m^2].");
    prm.declare_entry("Rayleigh mass damping",
                      "0",
                      Patterns::Double(0, 1e12),
                      "alpha of C = alpha M + beta K [1/s].");
    prm.declare_entry("Rayleigh stiffness damping",
                      "0",
                      Patterns::Double(0, 1e12),
                      "beta of C = alpha M + beta K [s].");
    prm.declare_entry("Max Newton iterations",
                      "25",
                      Patterns::Integer(1, 1000),
                      "Newton iterations per time step before the step is cut [-].");
    prm.declare_entry("Newton tolerance",
                      "1e-10",
                      Patterns::Double(1e-16, 1e-2),
                      "Newton stops when the largest displacement update is below this "
                      "fraction of the body size [-].");
    prm.declare_entry("Alert distance",
                      "0.05",
                      Patterns::Double(0, 10),
                      "Node-wall pairs closer than this fraction of the body size at the "
                      "start of a step are contact candidates [-].");
    prm.leave_subsection();
  }

  void
  MoreauJeanIntegrator::Parameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Time integration");
    time_step         = prm.get_double("Time step");
    min_time_step     = prm.get_double("Minimum time step");
    max_time_step     = time_step;
    theta             = prm.get_double("Theta");
    density           = prm.get_double("Density");
    mass_damping      = prm.get_double("Rayleigh mass damping");
    stiffness_damping = prm.get_double("Rayleigh stiffness damping");
    max_newton        = prm.get_integer("Max Newton iterations");
    newton_tolerance  = prm.get_double("Newton tolerance");
    alert_distance    = prm.get_double("Alert distance");
    prm.leave_subsection();
    if (min_time_step > time_step)
      throw InputError("Time integration/Minimum time step must not exceed Time step");
  }

  MoreauJeanIntegrator::MoreauJeanIntegrator(DeformableBody<2>              &body_,
                                             std::vector<RigidWall>         &walls_,
                                             const Parameters               &parameters,
                                             const NlgsSolver::Parameters   &contact,
                                             const LinearSolver::Parameters &linear,
                                             const double                    length)
      : body(body_)
      , walls(walls_)
      , settings(parameters)
      , nlgs(contact)
      , contact_settings(contact)
      , linear_solver(linear)
      , length_scale(length)
      , boundary(body_.boundary_nodes())
      , velocity(body_.n_dofs())
      , previous_force(body_.n_dofs())
      , wall_force(walls_.size(), 0.0)
  {
    body.assemble_mass_matrix(settings.density, mass);
    iteration_matrix.reinit(body.tangent_matrix());
  }

  Point<2>
  MoreauJeanIntegrator::node_position(const unsigned int a) const
  {
    const auto &node = boundary[a];
    return node.reference_position + Tensor<1, 2>({body.displacement()(node.dofs[0]),
                                                   body.displacement()(node.dofs[1])});
  }

  double
  MoreauJeanIntegrator::wall_contact_force(const unsigned int w) const
  {
    return wall_force[w];
  }

  MoreauJeanIntegrator::StepReport
  MoreauJeanIntegrator::step(const double h)
  {
    StepReport     report;
    const double   theta = settings.theta;
    const unsigned n_w   = walls.size();

    // --- detection at the start of the step (candidates within the alert distance)
    struct Candidate
    {
      unsigned int node, wall;
      double       gap0; ///< g + h (1 - theta) dg/dt at the start: the gap offset
    };
    std::vector<Candidate> candidates;
    std::vector<int>       node_slot(boundary.size(), -1);
    std::vector<unsigned>  candidate_nodes;
    for (unsigned int a = 0; a < boundary.size(); ++a)
      {
        const Point<2>     x = node_position(a);
        const Tensor<1, 2> v(
            {velocity(boundary[a].dofs[0]), velocity(boundary[a].dofs[1])});
        for (unsigned int w = 0; w < n_w; ++w)
          {
            const double g = walls[w].gap(x);
            if (g < settings.alert_distance * length_scale)
              {
                const double gdot = walls[w].normal * v - walls[w].velocity;
                candidates.push_back({a, w, g + h * (1 - theta) * gdot});
                if (node_slot[a] < 0)
                  {
                    node_slot[a] = candidate_nodes.size();
                    candidate_nodes.push_back(a);
                  }
              }
          }
      }
    const unsigned int nc = candidates.size();

    // wall velocities without contact: pressure walls are driven by P x length
    std::vector<double> wall_free(n_w), wall_compliance(n_w, 0.0);
    for (unsigned int w = 0; w < n_w; ++w)
      {
        const RigidWall &wall = walls[w];
        if (wall.mode == RigidWall::Mode::pressure)
          {
            wall_free[w]       = wall.velocity + h * wall.applied_force() / wall.mass;
            wall_compliance[w] = 1.0 / wall.mass;
          }
        else if (wall.mode == RigidWall::Mode::velocity)
          wall_free[w] = wall.prescribed_velocity(h);
        else
          wall_free[w] = 0;
      }

    // --- Newton on the end-of-step velocity
    const Vector<double> u0 = body.displacement(), v0 = velocity;
    const Vector<double> cells0 = body.cell_fields();
    Vector<double> v = v0, rhs(v.size()), dv_free(v.size()), dv(v.size()), du(v.size());
    std::vector<Vector<double>> compliance_columns(2 * candidate_nodes.size(),
                                                   Vector<double>(v.size()));
    Eigen::VectorXd             r(2 * nc);
    for (unsigned int c = 0; c < nc; ++c)
      {
        const auto it = warm_start.find({candidates[c].node, candidates[c].wall});
        r.segment<2>(2 * c) =
            it != warm_start.end() ? it->second : Eigen::Vector2d::Zero();
      }
    std::vector<double> wall_velocity(n_w);
    const auto          restore = [&](const std::string &why) {
      body.displacement() = u0;
      body.cell_fields()  = cells0;
      velocity            = v0;
      report.converged    = false;
      report.failure      = why;
      return report;
    };

    const double step_scale = theta * h;
    for (unsigned int it = 1; it <= settings.max_newton; ++it)
      {
        report.newton_iterations = it;
        // u+ = u + h (theta v+ + (1 - theta) v)
        Vector<double> &u = body.displacement();
        u                 = u0;
        u.add(h * theta, v, h * (1 - theta), v0);
        TrilinosWrappers::SparseMatrix &K      = body.tangent_matrix();
        const AssemblyStatus            status = body.assemble(
            u, DeadLoad<2>(), 0.0, body.hanging_node_constraints(), &K, &rhs, nullptr);
        if (!status.admissible)
          return restore("J <= 0 in the body");
        report.min_J = status.min_J;
        report.max_J = status.max_J;
        // rhs = -f_int(u+) (three-field: condensed); the step's residual
        //   R = M (v - v+) + h theta (-f_int+) + h (1 - theta) previous_force - h C v+
        iteration_matrix.copy_from(K);
        iteration_matrix *= h * settings.stiffness_damping + step_scale * step_scale;
        iteration_matrix.add(1.0 + h * settings.mass_damping, mass);
        Vector<double> residual(v.size()), tmp(v.size()), diff(v0);
        diff -= v;
        mass.vmult(residual, diff);
        residual.add(h * theta, rhs, h * (1 - theta), previous_force);
        if (settings.mass_damping > 0)
          {
            mass.vmult(tmp, v);
            residual.add(-h * settings.mass_damping, tmp);
          }
        if (settings.stiffness_damping > 0)
          {
            K.vmult(tmp, v);
            residual.add(-h * settings.stiffness_damping, tmp);
          }
        body.hanging_node_constraints().set_zero(residual);

        try
          {
            linear_solver.factorize(iteration_matrix);
            linear_solver.solve(dv_free, residual);
            body.hanging_node_constraints().distribute(dv_free);
            // compliance of the candidate nodes: A^-1 e for both DoFs of each node
            Vector<double> unit(v.size());
            for (unsigned int s = 0; s < candidate_nodes.size(); ++s)
              for (unsigned int d = 0; d < 2; ++d)
                {
                  unit                                       = 0;
                  unit(boundary[candidate_nodes[s]].dofs[d]) = 1.0;
                  linear_solver.solve(compliance_columns[2 * s + d], unit);
                  body.hanging_node_constraints().distribute(
                      compliance_columns[2 * s + d]);
                }
          }
        catch (const SolverFailure &failure)
          {
            return restore(failure.what());
          }

        // --- the contact problem u_c = W r + q in local (normal, tangent) coordinates
        NlgsSolver::Result contact_result;
        dealii::Timer      contact_timer;
        if (nc > 0)
          {
            FrictionContactProblem problem;
            problem.n_contacts = nc;
            problem.q.resize(2 * nc);
            problem.mu.resize(nc);
            Eigen::MatrixXd W = Eigen::MatrixXd::Zero(2 * nc, 2 * nc);
            for (unsigned int c = 0; c < nc; ++c)
              {
                const auto        &cc   = candidates[c];
                const RigidWall   &wall = walls[cc.wall];
                const auto        &dofs = boundary[cc.node].dofs;
                const Tensor<1, 2> n = wall.normal, t = wall.tangent();
                const Tensor<1, 2> vf(
                    {v(dofs[0]) + dv_free(dofs[0]), v(dofs[1]) + dv_free(dofs[1])});
                problem.q(2 * c)     = n * vf - wall_free[cc.wall] + cc.gap0 / step_scale;
                problem.q(2 * c + 1) = t * vf;
                problem.mu(c)        = wall.friction;
                for (unsigned int e = 0; e < nc; ++e)
                  {
                    const auto        &ce   = candidates[e];
                    const unsigned int slot = node_slot[ce.node];
                    const Tensor<1, 2> ne   = walls[ce.wall].normal,
                                       te   = walls[ce.wall].tangent();
                    // displacement of node c's DoFs per unit force on node e's DoFs
                    Tensor<2, 2> C;
                    for (unsigned int i = 0; i < 2; ++i)
                      for (unsigned int j = 0; j < 2; ++j)
                        C[i][j] = compliance_columns[2 * slot + j](dofs[i]);
                    W(2 * c, 2 * e)         = n * (C * ne);
                    W(2 * c, 2 * e + 1)     = n * (C * te);
                    W(2 * c + 1, 2 * e)     = t * (C * ne);
                    W(2 * c + 1, 2 * e + 1) = t * (C * te);
                    if (ce.wall == cc.wall)
                      W(2 * c, 2 * e) += wall_compliance[cc.wall];
                  }
              }
            problem.W = W.sparseView();
            Eigen::VectorXd u_local;
            const auto     &contact = contact_settings;
            bool            solved  = false;
            if (contact.method == "lemke" ||
                (contact.method == "auto" && nc <= contact.lemke_max_contacts))
              {
                Eigen::VectorXd r_lemke;
                if (solve_contact_lemke(problem, r_lemke, u_local))
                  {
                    contact_result.error = natural_map_error(problem, r_lemke, u_local);
                    if (contact_result.error <= contact.tolerance)
                      {
                        r                        = r_lemke;
                        contact_result.converged = true;
                        solved                   = true;
                      }
                    else if (contact_result.error <
                             natural_map_error(problem, r, W * r + problem.q))
                      r = r_lemke; // a better warm start for the NLGS
                  }
              }
            if (!solved && contact.method != "lemke")
              contact_result = nlgs.solve(problem, r, u_local);
            report.nlgs_iterations += contact_result.iterations;
            report.contact_seconds += contact_timer.wall_time();
            ++report.contact_solves;
            report.nlgs_error = contact_result.error;
            if (!contact_result.converged)
              return restore("NLGS did not converge (error " +
                             std::to_string(contact_result.error) + ")");
          }

        // --- update: dv = dv_free + A^-1 H r; walls: s' = free - r_n / m
        dv = dv_free;
        for (unsigned int w = 0; w < n_w; ++w)
          wall_velocity[w] = wall_free[w];
        for (unsigned int c = 0; c < nc; ++c)
          {
            const auto        &cc = candidates[c];
            const Tensor<1, 2> f  = r(2 * c) * walls[cc.wall].normal +
                                   r(2 * c + 1) * walls[cc.wall].tangent();
            const unsigned int slot = node_slot[cc.node];
            dv.add(f[0],
                   compliance_columns[2 * slot],
                   f[1],
                   compliance_columns[2 * slot + 1]);
            wall_velocity[cc.wall] -= wall_compliance[cc.wall] * r(2 * c);
          }
        // three-field cell fields follow the displacement update h theta dv
        du = dv;
        du *= step_scale;
        body.cell_fields().add(1.0, body.cell_field_increment(du));
        v += dv;

        const double update = du.linfty_norm() / length_scale;
        if (update <= settings.newton_tolerance || (it > 1 && update <= 1e-14))
          {
            report.converged = true;
            break;
          }
      }
    if (!report.converged)
      return restore("Newton did not converge in " + std::to_string(settings.max_newton) +
                     " iterations");

    // --- accept: u+, v+, walls, contact impulses
    Vector<double> &u = body.displacement();
    u                 = u0;
    u.add(h * theta, v, h * (1 - theta), v0);
    {
      // f_int at the new state for theta < 1 (the cell fields are converged)
      Vector<double> rhs_new(v.size());
      body.assemble(u,
                    DeadLoad<2>(),
                    0.0,
                    body.hanging_node_constraints(),
                    nullptr,
                    &rhs_new,
                    nullptr);
      previous_force = rhs_new;
    }
    velocity = v;
    for (unsigned int w = 0; w < n_w; ++w)
      {
        walls[w].position +=
            h * (theta * wall_velocity[w] + (1 - theta) * walls[w].velocity);
        walls[w].velocity = wall_velocity[w];
        wall_force[w]     = 0;
      }
    active.clear();
    warm_start.clear();
    for (unsigned int c = 0; c < nc; ++c)
      {
        const auto &cc                 = candidates[c];
        warm_start[{cc.node, cc.wall}] = r.segment<2>(2 * c);
        wall_force[cc.wall] += r(2 * c) / h;
        if (r(2 * c) > 0)
          {
            ++report.active_contacts;
            active.push_back({cc.node,
                              cc.wall,
                              r.segment<2>(2 * c),
                              walls[cc.wall].gap(node_position(cc.node))});
          }
      }
    for (unsigned int a = 0; a < boundary.size(); ++a)
      for (unsigned int w = 0; w < n_w; ++w)
        report.max_penetration =
            std::max(report.max_penetration, -walls[w].gap(node_position(a)));
    Vector<double> Mv(v.size());
    mass.vmult(Mv, velocity);
    report.kinetic_energy = 0.5 * (velocity * Mv);
    return report;
  }
} // namespace softgrain
