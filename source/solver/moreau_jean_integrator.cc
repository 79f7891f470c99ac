#include <softgrain/base/exceptions.h>
#include <softgrain/contact/active_set_solver.h>
#include <softgrain/contact/lemke_solver.h>
#include <softgrain/solver/moreau_jean_integrator.h>

#include <softgrain/contact/broad_phase.h>

#include <deal.II/base/parallel.h>
#include <deal.II/base/timer.h>

#include <deal.II/dofs/dof_tools.h>

#include <Eigen/SparseCholesky>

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
    prm.declare_entry(
        "Maximum mass shift",
        "0",
        Patterns::Double(0, 1e12),
        "Where the iteration matrix A is not positive definite (the compressive "
        "geometric stiffness of a body under high pressure makes its rotation look "
        "unstable beyond rho/h^2: the contacts' load stiffness is not in A), add "
        "s M to A with s = 1, 4, 16, ... up to this value. The residual keeps the "
        "true M: a converged Newton step is unchanged, a linearly implicit step "
        "gains inertia, which leaves states at rest unchanged. 0: cut the step [-].");
    prm.declare_entry(
        "Rotation load stiffness",
        "true",
        Patterns::Bool(),
        "Add to each compressed body's iteration matrix the rank-one term a g g^T that "
        "makes its rigid rotation r neutral again (g = M r / r^T M r, a = -f_int . (x - "
        "c), the virial: exactly minus the geometric stiffness r^T K r of the stressed "
        "body). The contacts' load stiffness, which keeps a body among round "
        "frictionless neighbours neutral in rotation, is not in A; without it a body "
        "under pressure p turns unstable in rotation once p > ~rho R^2 / (4 h^2), and "
        "a mass shift then slows the whole packing. Applied by Sherman-Morrison, so "
        "the sparse factorisation is kept; only the iteration matrix changes, not the "
        "residual, so equilibria are the same [-].");
    prm.declare_entry(
        "Linearly implicit",
        "false",
        Patterns::Bool(),
        "Accept every step after one Newton iteration (the linearly implicit "
        "Moreau-Jean scheme): the error of a step is of second order in its "
        "increment and a state at rest is an exact equilibrium (the residual of "
        "one step drives the next), so quasi-static levels reach the same states "
        "with one contact solve per step instead of one per Newton iteration.");
    prm.declare_entry("Newton tolerance",
                      "1e-10",
                      Patterns::Double(1e-16, 1e-2),
                      "Newton stops when the largest displacement update is below this "
                      "fraction of the body size [-].");
    prm.declare_entry(
        "Alert distance",
        "0.05",
        Patterns::Double(0, 10),
        "Node-wall and node-segment pairs closer than this fraction of the "
        "body size at the start of a step, plus twice the distance their "
        "approach velocity covers in the step, are contact candidates [-].");
    prm.declare_entry(
        "Maximum penetration",
        "5e-3",
        Patterns::Double(1e-6, 1),
        "A step whose end state still has a node deeper than this fraction of the "
        "body size inside another body, after three repeats with the contacts "
        "linearised at the end state, is rejected, and the scene cuts the time step. "
        "The linearised gap misses the change of a node sliding along a turning "
        "segment, which is second order in the step [-].");
    prm.declare_entry(
        "Tangent reuse tolerance",
        "0",
        Patterns::Double(0, 0.1),
        "A body keeps the factorised iteration matrix (and the compliance columns of "
        "its contact nodes) of an earlier step of the same h while its displacement, "
        "less its rigid motion (the best-fit translation and rotation), differs from "
        "the state that matrix was assembled at by at most this fraction of the body "
        "size, and (three-field) the RMS pressure of every cell by at most this "
        "fraction of mu. The kept matrix is turned by that rotation (frame invariance: "
        "the tangent of a rotated body is the rotated tangent), so rolling and "
        "spinning bodies keep it. Its residual is assembled at every step, so states "
        "at rest are the same equilibria, only the path is that of a modified Newton "
        "iteration. A strain or pressure change of this size changes the tangent by "
        "about as much. 0: assemble and factorise every body at every step [-].");
    prm.leave_subsection();
  }

  void
  MoreauJeanIntegrator::Parameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Time integration");
    time_step               = prm.get_double("Time step");
    min_time_step           = prm.get_double("Minimum time step");
    max_time_step           = time_step;
    theta                   = prm.get_double("Theta");
    density                 = prm.get_double("Density");
    mass_damping            = prm.get_double("Rayleigh mass damping");
    stiffness_damping       = prm.get_double("Rayleigh stiffness damping");
    max_newton              = prm.get_integer("Max Newton iterations");
    linearly_implicit       = prm.get_bool("Linearly implicit");
    max_mass_shift          = prm.get_double("Maximum mass shift");
    rotation_load_stiffness = prm.get_bool("Rotation load stiffness");
    newton_tolerance        = prm.get_double("Newton tolerance");
    alert_distance          = prm.get_double("Alert distance");
    maximum_penetration     = prm.get_double("Maximum penetration");
    tangent_reuse           = prm.get_double("Tangent reuse tolerance");
    prm.leave_subsection();
    if (min_time_step > time_step)
      throw InputError("Time integration/Minimum time step must not exceed Time step");
  }

  /// What the integrator keeps per body: its matrices, its factorised iteration matrix,
  /// its velocity, and the scratch of the current step.
  struct MoreauJeanIntegrator::BodyState
  {
    explicit BodyState(DeformableBody<2> &body_)
        : body(&body_)
        , boundary(body_.boundary_nodes())
        , velocity(body_.n_dofs())
        , previous_force(body_.n_dofs())
    {
      // counter-clockwise polygon (boundary_nodes() sorts by angle; check the sign)
      double area = 0;
      for (std::size_t a = 0; a < boundary.size(); ++a)
        {
          const auto &p = boundary[a].reference_position,
                     &q = boundary[(a + 1) % boundary.size()].reference_position;
          area += p[0] * q[1] - q[0] * p[1];
        }
      if (area < 0)
        std::reverse(boundary.begin(), boundary.end());
      // per DoF: its component, the DoF of the other component at the same node, and
      // its reference support point (for the rigid rotation field)
      const auto &dof_handler = body_.dof_handler();
      const auto &fe          = dof_handler.get_fe();
      dof_component.resize(dof_handler.n_dofs());
      dof_partner.resize(dof_handler.n_dofs());
      dof_reference.resize(dof_handler.n_dofs());
      internal_force.reinit(dof_handler.n_dofs());
      dealii::DoFTools::map_dofs_to_support_points(
          body_.mapping(), dof_handler, dof_reference);
      std::vector<dealii::types::global_dof_index> indices(fe.n_dofs_per_cell());
      if (body_.cell_fields().size() > 0)
        for (const auto &cell : dof_handler.active_cell_iterators())
          cell_scale.push_back(1.0 / std::sqrt(cell->measure()));
      for (const auto &cell : dof_handler.active_cell_iterators())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
            {
              const auto [component, base] = fe.system_to_component_index(i);
              dof_component[indices[i]]    = component;
              dof_partner[indices[i]] =
                  indices[fe.component_to_system_index(1 - component, base)];
            }
        }
    }

    /// The rigid rotation about the mass centre at displacement u, r = e_z x (x - c),
    /// its virial a = -f_int . (x - c), and g = M r / (r^T M r). Frame invariance of
    /// the stored energy gives r^T K r = f_int . (x - c) = -a at any state, so
    /// K + a g g^T is neutral in rotation. f_int is the raw internal force (three-field:
    /// at the cell fields of the iterate); the condensed right-hand side adds
    /// G (H r_J + r_p), which is not part of the identity and, in linearly implicit
    /// steps, had made a <= 0 so that the term was never applied.
    void
    rotation_term(const Vector<double> &u, const Vector<double> &f_int)
    {
      const std::size_t n = u.size();
      Vector<double>    x(n);
      double            centre[2] = {0, 0}, weight[2] = {0, 0};
      for (std::size_t i = 0; i < n; ++i)
        {
          x(i) = dof_reference[i][dof_component[i]] + u(i);
          centre[dof_component[i]] += lumped_mass(i) * x(i);
          weight[dof_component[i]] += lumped_mass(i);
        }
      Vector<double> r(n);
      rotation_virial = 0;
      for (std::size_t i = 0; i < n; ++i)
        {
          const unsigned int d = dof_component[i];
          const double       other =
              x(dof_partner[i]) - centre[1 - d] / weight[1 - d]; // the other coordinate
          r(i) = d == 0 ? -other : other;
          rotation_virial -= f_int(i) * (x(i) - centre[d] / weight[d]);
        }
      Vector<double> Mr(n);
      mass.vmult(Mr, r);
      rotation_g = Eigen::Map<const Eigen::VectorXd>(Mr.begin(), n) / (r * Mr);
    }

    /// y <- Q y: every node's DoF pair of each column turned by the frame (sin: @p
    /// sign x frame_sin)
    void
    turn_pairs(Eigen::MatrixXd &y, const double sign) const
    {
      const double c = frame_cos, sn = sign * frame_sin;
      for (long j = 0; j < y.cols(); ++j)
        for (std::size_t i = 0; i < dof_component.size(); ++i)
          if (dof_component[i] == 0)
            {
              const double a = y(i, j), b = y(dof_partner[i], j);
              y(i, j)              = c * a - sn * b;
              y(dof_partner[i], j) = sn * a + c * b;
            }
    }
    bool
    rotated_frame() const
    {
      return frame_sin != 0.0 || frame_cos != 1.0;
    }
    /// (A + a g g^T)^-1 b in the current frame: Q (A_f + a g g^T)^-1 Q^T b
    Eigen::MatrixXd
    solve(Eigen::MatrixXd b) const
    {
      if (rotated_frame())
        turn_pairs(b, -1);
      Eigen::MatrixXd y = ldlt.solve(b);
      apply_rotation_term(y);
      if (rotated_frame())
        turn_pairs(y, 1);
      return y;
    }

    /// y = (A + a g g^T)^-1 b given A^-1 b (columns of y) and z = A^-1 g
    void
    apply_rotation_term(Eigen::MatrixXd &y) const
    {
      if (rotation_scale == 0)
        return;
      // column by column: a column's value does not depend on the others (a repeat of
      // the step computes only the columns of nodes new to its contacts)
      for (long j = 0; j < y.cols(); ++j)
        y.col(j) -= (rotation_scale / rotation_denominator * rotation_g.dot(y.col(j))) *
                    rotation_z;
    }

    Point<2>
    position(const unsigned int a) const
    {
      const auto &node = boundary[a];
      return node.reference_position + Tensor<1, 2>({body->displacement()(node.dofs[0]),
                                                     body->displacement()(node.dofs[1])});
    }
    Tensor<1, 2>
    node_velocity(const unsigned int a) const
    {
      return Tensor<1, 2>({velocity(boundary[a].dofs[0]), velocity(boundary[a].dofs[1])});
    }

    DeformableBody<2>                           *body;
    std::vector<DeformableBody<2>::BoundaryNode> boundary;
    SparseMatrix<double>                         tangent, mass, iteration_matrix;
    /// Eigen's sparse LDLT of the iteration matrix: thread-safe (no MPI, no global
    /// timers, unlike Amesos), and faster than KLU on bodies of a few thousand DoFs
    Eigen::SparseMatrix<double>                        eigen_matrix;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    bool                                               analysed = false;
    std::vector<int> eigen_position; ///< deal.II entry k -> index in Eigen's values
    Vector<double>   velocity, previous_force;
    // scratch of one step
    Vector<double>            u0, v0, cells0, v, dv_free;
    std::vector<int>          slot;          ///< boundary node -> compliance slot
    std::vector<unsigned int> contact_nodes; ///< slot -> boundary node
    Eigen::MatrixXd           columns; ///< A^-1 e for both DoFs of each slot (n x 2m)
    /// ldlt, dv_free, the rotation term, min/max J and shifts are those of the current
    /// step's start iterate (Newton iteration 1), which a repeat of the step reuses
    bool start_linearised = false;
    /// the factorisation's count (ldlt)
    unsigned long factor_id = 0;
    /// A^-1 e for both DoFs of the boundary nodes met since the factorisation
    /// base_factor_id, in its frame (base_slot: boundary node -> its pair of columns,
    /// -1 if not computed): a repeat of the step and the steps that keep the
    /// factorisation compute only the nodes new to the contacts
    Eigen::MatrixXd  base_columns;
    std::vector<int> base_slot;
    unsigned int     n_base         = 0;
    unsigned long    base_factor_id = 0;
    /// the rigid rotation of the body since its kept factorisation was assembled
    /// (cos, sin; identity for a fresh one): frame invariance gives the tangent at the
    /// rotated state as Q K Q^T, Q the rotation of every node's DoF pair, so a kept
    /// factorisation solves A x = b as x = Q A_f^-1 Q^T b. Without it a rotation of
    /// only 2e-3 rad since the assembly (within the displacement test) let the stale
    /// volumetric stiffness of a nearly incompressible body, which no longer sees the
    /// rotation as isochoric, kick the body's spin several-fold in one step, and the
    /// linearly implicit update then left areas ~(h delta omega)^2 = 1e-2 too large
    double         frame_cos = 1, frame_sin = 0;
    Vector<double> lumped_mass; ///< M 1, for the mass centre
    /// whether ldlt holds an iteration matrix, and its h and the displacement it was
    /// assembled at (Tangent reuse tolerance)
    bool           factor_valid = false;
    double         factor_h     = 0;
    Vector<double> factor_u, factor_cells;
    /// three-field: per active cell, 1 / sqrt(its area), to turn the change of its
    /// orthonormal pressure coefficients into the RMS change of p over the cell
    std::vector<double> cell_scale;
    unsigned int        factorisations = 0; ///< in this attempt
    bool                ok             = true;
    std::string         failure;
    double              min_J = 1, max_J = 1, update = 0;
    double assembly_seconds = 0, factorization_seconds = 0, condensation_seconds = 0;
    unsigned int shifts = 0; ///< shifted factorisations in this step
    // rigid rotation term (Rotation load stiffness)
    std::vector<Point<2>>                        dof_reference;
    std::vector<unsigned char>                   dof_component;
    std::vector<dealii::types::global_dof_index> dof_partner;
    Eigen::VectorXd                              rotation_g, rotation_z; ///< g and A^-1 g
    Vector<double> internal_force; ///< raw f_int at the iterate
    double         rotation_virial = 0, rotation_scale = 0, rotation_denominator = 1;
    double         rotation_neutral = 0; ///< the scale that makes the rotation neutral
  };

  MoreauJeanIntegrator::MoreauJeanIntegrator(std::vector<DeformableBody<2> *> bodies,
                                             std::vector<RigidWall>          &walls_,
                                             const Parameters                &parameters,
                                             const NlgsSolver::Parameters    &contact,
                                             const LinearSolver::Parameters  &linear,
                                             const BodyContact::Parameters &body_contact,
                                             const double                   length)
      : walls(walls_)
      , settings(parameters)
      , nlgs(contact)
      , contact_settings(contact)
      , body_contact_settings(body_contact)
      , length_scale(length)
      , wall_force(walls_.size(), 0.0)
  {
    // every body is factorised with Eigen's sparse LDLT (BodyState), whatever the
    // "Linear solver" subsection says: that one serves the single-body static scenes
    (void)linear;
    for (DeformableBody<2> *body : bodies)
      {
        states.push_back(std::make_unique<BodyState>(*body));
        BodyState &state = *states.back();
        body->assemble_mass_matrix(settings.density, state.mass);
        Vector<double> ones(body->n_dofs());
        ones = 1.0;
        state.lumped_mass.reinit(body->n_dofs());
        state.mass.vmult(state.lumped_mass, ones);
        state.tangent.reinit(body->sparsity_pattern());
        state.iteration_matrix.reinit(body->sparsity_pattern());
      }
  }

  MoreauJeanIntegrator::MoreauJeanIntegrator(DeformableBody<2>              &body,
                                             std::vector<RigidWall>         &walls_,
                                             const Parameters               &parameters,
                                             const NlgsSolver::Parameters   &contact,
                                             const LinearSolver::Parameters &linear,
                                             const double                    length)
      : MoreauJeanIntegrator(std::vector<DeformableBody<2> *>{&body},
                             walls_,
                             parameters,
                             contact,
                             linear,
                             BodyContact::Parameters(),
                             length)
  {
  }

  MoreauJeanIntegrator::~MoreauJeanIntegrator() = default;

  const std::vector<DeformableBody<2>::BoundaryNode> &
  MoreauJeanIntegrator::nodes(const unsigned int b) const
  {
    return states[b]->boundary;
  }

  Point<2>
  MoreauJeanIntegrator::node_position(const unsigned int a, const unsigned int b) const
  {
    return states[b]->position(a);
  }

  Vector<double> &
  MoreauJeanIntegrator::velocity(const unsigned int b)
  {
    return states[b]->velocity;
  }

  double
  MoreauJeanIntegrator::wall_contact_force(const unsigned int w) const
  {
    return wall_force[w];
  }

  MoreauJeanIntegrator::WarmStartKey
  MoreauJeanIntegrator::key(const Contact &c)
  {
    return {c.body, c.node, c.wall, c.wall < 0 ? c.other * 100000 + c.segment : 0};
  }

  void
  MoreauJeanIntegrator::merge_by_key(std::vector<Candidate>       &into,
                                     const std::vector<Candidate> &from)
  {
    if (from.empty())
      return;
    std::map<WarmStartKey, std::size_t> index;
    for (std::size_t c = 0; c < into.size(); ++c)
      index[key(into[c].contact)] = c;
    for (const auto &c : from)
      {
        const auto [it, added] = index.emplace(key(c.contact), into.size());
        if (added)
          into.push_back(c);
        else
          into[it->second] = c;
      }
  }

  std::vector<MoreauJeanIntegrator::Candidate>
  MoreauJeanIntegrator::detect(const double               h,
                               const std::set<ForcedKey> &forced,
                               double                    *too_deep) const
  {
    if (too_deep)
      *too_deep = 0;
    const double           theta = settings.theta;
    const double           alert = settings.alert_distance * length_scale;
    std::vector<Candidate> candidates;
    // node-to-wall; a wall that may approach by more than the alert distance during
    // the step (a light pressure wall, a fast velocity wall) widens its own search
    std::vector<double> wall_reach(walls.size(), alert);
    for (unsigned int w = 0; w < walls.size(); ++w)
      {
        const RigidWall &wall     = walls[w];
        double           approach = std::max(wall.velocity, 0.0);
        // free flight only where the contacts of the last step did not hold the wall
        if (wall.mode == RigidWall::Mode::pressure &&
            wall_force[w] < 0.5 * wall.applied_force())
          approach += h * wall.applied_force() / wall.mass;
        else if (wall.mode == RigidWall::Mode::velocity)
          approach = std::max(wall.prescribed_velocity(h), 0.0);
        wall_reach[w] += h * approach;
      }
    for (unsigned int b = 0; b < states.size(); ++b)
      {
        const BodyState &s = *states[b];
        for (unsigned int a = 0; a < s.boundary.size(); ++a)
          {
            const Point<2>     x = s.position(a);
            const Tensor<1, 2> v = s.node_velocity(a);
            for (unsigned int w = 0; w < walls.size(); ++w)
              {
                const double g    = walls[w].gap(x);
                const double rate = walls[w].normal * v - walls[w].velocity;
                if (g < wall_reach[w] + 2 * h * std::max(-rate, 0.0) ||
                    forced.count({b, a, static_cast<int>(w)}) > 0)
                  {
                    Candidate c;
                    c.contact.body   = b;
                    c.contact.node   = a;
                    c.contact.wall   = w;
                    c.contact.normal = walls[w].normal;
                    c.gap0           = g + h * (1 - theta) * rate;
                    c.mu             = walls[w].friction;
                    c.n_terms        = 1;
                    c.terms[0]       = {b, a, 1.0};
                    candidates.push_back(c);
                  }
              }
          }
      }
    if (!body_contact_settings.enabled || states.size() < 2)
      return candidates;

    // node-to-segment: broad phase on the boxes of the boundary polygons
    std::vector<std::vector<Point<2>>>  polygons(states.size());
    std::vector<dealii::BoundingBox<2>> boxes;
    double                              fastest = 0; // node speed [m/s]
    for (unsigned int b = 0; b < states.size(); ++b)
      {
        for (unsigned int a = 0; a < states[b]->boundary.size(); ++a)
          {
            polygons[b].push_back(states[b]->position(a));
            fastest = std::max(fastest, states[b]->node_velocity(a).norm());
          }
        boxes.emplace_back(polygons[b]);
      }
    // two nodes approaching each other at most at 2 x fastest, over twice the step
    const double reach    = alert + 4 * h * fastest;
    auto         add_pass = [&](const unsigned int i, const unsigned int j) {
      // nodes of body i against the polygon of body j
      auto box = boxes[j];
      box.extend(reach);
      for (unsigned int a = 0; a < polygons[i].size(); ++a)
        {
          const Point<2> &x = polygons[i][a];
          const bool      must =
              !forced.empty() && forced.count({i, a, -1 - static_cast<int>(j)}) > 0;
          if (!must && !box.point_inside(x))
            continue;
          // the master points and their weights: the segment's ends, or the four
          // spline vertices s - 1 .. s + 2
          const unsigned int            n_j = polygons[j].size();
          BodyContact::SplineProjection p;
          unsigned int                  n_master = 2, master[4];
          if (body_contact_settings.spline_surface)
            {
              p        = BodyContact::project_on_spline(x, polygons[j]);
              n_master = 4;
              for (unsigned int k = 0; k < 4; ++k)
                master[k] = (p.segment + n_j - 1 + k) % n_j;
            }
          else
            {
              static_cast<BodyContact::Projection &>(p) =
                  BodyContact::project_on_polygon(x, polygons[j]);
              master[0]    = p.segment;
              master[1]    = (p.segment + 1) % n_j;
              p.weights[0] = 1 - p.xi;
              p.weights[1] = p.xi;
            }
          // a node deeper than a tenth of the body size is not a contact we can trust
          // (it may be nearer another side of the polygon); not the alert distance,
          // which may be smaller than one step's penetration at high pressure
          const double trusted = std::max(alert, 0.1 * length_scale);
          if (p.gap <= -trusted && too_deep)
            *too_deep = std::max(*too_deep, -p.gap);
          const auto add = [&](const BodyContact::SplineProjection &p,
                               const unsigned int                  *master,
                               const unsigned int                   n_master) {
            if ((!must && p.gap >= reach) || p.gap <= -trusted)
              return;
            Tensor<1, 2> v_rel = states[i]->node_velocity(a);
            for (unsigned int k = 0; k < n_master; ++k)
              v_rel -= p.weights[k] * states[j]->node_velocity(master[k]);
            if (!must && p.gap >= alert + 2 * h * std::max(-(p.normal * v_rel), 0.0))
              return;
            Candidate c;
            c.contact.body    = i;
            c.contact.node    = a;
            c.contact.wall    = -1;
            c.contact.other   = j;
            c.contact.segment = p.segment;
            c.contact.xi      = p.xi;
            c.contact.normal  = p.normal;
            c.mu              = body_contact_settings.friction;
            c.n_terms         = 1 + n_master;
            c.terms[0]        = {i, a, 1.0};
            for (unsigned int k = 0; k < n_master; ++k)
              c.terms[1 + k] = {j, master[k], -p.weights[k]};
            c.gap0 = p.gap + h * (1 - theta) * (p.normal * v_rel);
            candidates.push_back(c);
          };
          add(p, master, n_master);
          // at a reflex vertex of the polygon (a notch, typically pressed in by this
          // very node) the node must stay outside both segments: with the nearer one
          // alone it slid along that line into the other (0.1 d inside in one step at
          // P/E = 0.5)
          if (!body_contact_settings.spline_surface)
            {
              const unsigned int vertex = p.xi < 0.5 ? p.segment : (p.segment + 1) % n_j;
              if (BodyContact::is_reflex_vertex(polygons[j], vertex))
                {
                  const unsigned int other_segment =
                      p.xi < 0.5 ? (p.segment + n_j - 1) % n_j : vertex;
                  BodyContact::SplineProjection q;
                  static_cast<BodyContact::Projection &>(q) =
                      BodyContact::project_on_segment(x, polygons[j], other_segment);
                  const unsigned int other_master[2] = {other_segment,
                                                        (other_segment + 1) % n_j};
                  q.weights[0]                       = 1 - q.xi;
                  q.weights[1]                       = q.xi;
                  add(q, other_master, 2);
                }
            }
        }
    };
    for (const auto &[i, j] : overlapping_pairs(boxes, reach))
      {
        add_pass(i, j);
        if (body_contact_settings.two_passes)
          add_pass(j, i);
      }
    return candidates;
  }

  MoreauJeanIntegrator::StepReport
  MoreauJeanIntegrator::step(const double h)
  {
    // what a repetition restores (a failed attempt restores the bodies itself)
    struct Saved
    {
      Vector<double> u, v, cells;
    };
    std::vector<Saved> saved(states.size());
    for (unsigned int b = 0; b < states.size(); ++b)
      saved[b] = {states[b]->body->displacement(),
                  states[b]->velocity,
                  states[b]->body->cell_fields()};
    const std::vector<RigidWall>                  walls0      = walls;
    const std::vector<double>                     wall_force0 = wall_force;
    const std::map<WarmStartKey, Eigen::Vector2d> warm_start0 = warm_start;
    const std::vector<Contact>                    active0     = active;
    // a node that penetrates by more than this at the end of the step without having
    // been a candidate: the detection did not foresee the step's motion (typically the
    // first step after a pressure increase), so the step is repeated with it
    const double tolerance = 0.1 * settings.alert_distance * length_scale;
    const auto   undo_step = [&]() {
      for (unsigned int b = 0; b < states.size(); ++b)
        {
          states[b]->body->displacement() = saved[b].u;
          states[b]->velocity             = saved[b].v;
          states[b]->body->cell_fields()  = saved[b].cells;
        }
      walls      = walls0;
      wall_force = wall_force0;
      warm_start = warm_start0;
      active     = active0;
    };
    std::set<ForcedKey>    forced;
    std::vector<Candidate> relinearised;
    StepReport             discarded; // the time of repeated attempts counts too
    for (unsigned int repeat = 0;; ++repeat)
      {
        StepReport report = attempt(h, forced, relinearised, repeat > 0);
        report.repeats    = repeat;
        report.add_work(discarded);
        if (!report.converged)
          return report;
        std::set<ForcedKey> was_candidate;
        for (const auto &c : last_candidates)
          was_candidate.insert(
              {c.body, c.node, c.wall >= 0 ? c.wall : -1 - static_cast<int>(c.other)});
        const std::size_t n_forced = forced.size();
        double            too_deep = 0;
        const auto        at_end   = detect(0, {}, &too_deep);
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
        // above use the geometry of the detection, which the step moved)
        double body_penetration = 0;
        for (const auto &c : at_end)
          {
            report.max_penetration = std::max(report.max_penetration, -c.gap0);
            if (c.contact.wall < 0)
              body_penetration = std::max(body_penetration, -c.gap0);
          }
        if (repeat == 3)
          {
            // the linearisation did not converge to the end state (in frictionless
            // packings at P/E > 0.01 a node slid 0.06 d back and forth along its
            // segment between the repeats, 5e-3 d inside at the end): a smaller
            // step, whose second-order gap error is a quarter
            if (body_penetration > settings.maximum_penetration * length_scale)
              {
                undo_step();
                report.converged = false;
                report.failure   = "the end state penetrates " +
                                 std::to_string(body_penetration / length_scale) +
                                 " body sizes after 3 relinearisations";
              }
            return report;
          }
        for (const auto &c : at_end)
          if (c.gap0 < -tolerance)
            {
              const ForcedKey k{c.contact.body,
                                c.contact.node,
                                c.contact.wall >= 0
                                    ? c.contact.wall
                                    : -1 - static_cast<int>(c.contact.other)};
              if (was_candidate.count(k) == 0)
                forced.insert(k);
            }
        // the contact geometry (segment, normal, weights) is that of the start of the
        // step; where a node slid past a vertex of its master polygon or the master
        // turned, the end state penetrates although the linearised gap is closed, and
        // the next step would push the node out at -gap / h (energy from nowhere: the
        // violent episodes of frictionless packings at P/E >= 0.3). Such a step is
        // repeated with the contacts linearised at its end state x1:
        //   g(x) ~ g(x1) + n1 . (x - x1), x - x1 = h theta (v_rel - v1_rel),
        // kept beside the start's (a node at a reflex vertex needs both segments)
        if (body_penetration <= tolerance && forced.size() == n_forced)
          return report;
        std::vector<Candidate> at_end_linearised;
        for (auto c : at_end)
          if (c.contact.wall < 0)
            {
              Tensor<1, 2> v_rel;
              for (unsigned int k = 0; k < c.n_terms; ++k)
                v_rel += c.terms[k].coefficient *
                         states[c.terms[k].body]->node_velocity(c.terms[k].node);
              c.gap0 -= h * settings.theta * (c.contact.normal * v_rel);
              at_end_linearised.push_back(c);
            }
        merge_by_key(relinearised, at_end_linearised);
        discarded = report; // includes the earlier attempts
        undo_step();
      }
  }

  MoreauJeanIntegrator::StepReport
  MoreauJeanIntegrator::attempt(const double                  h,
                                const std::set<ForcedKey>    &forced,
                                const std::vector<Candidate> &relinearised,
                                const bool                    repeat)
  {
    StepReport         report;
    const double       theta      = settings.theta;
    const double       step_scale = theta * h;
    const unsigned int n_w        = walls.size();
    const unsigned int n_b        = states.size();

    dealii::Timer detection_timer;
    auto          candidates = detect(h, forced);
    merge_by_key(candidates, relinearised);
    last_candidates.clear();
    for (const auto &c : candidates)
      last_candidates.push_back(c.contact);
    const unsigned int nc = candidates.size();
    report.candidates     = nc;
    // compliance slots: the nodes that appear in some contact's H, per body
    for (auto &state : states)
      {
        BodyState &s = *state;
        s.slot.assign(s.boundary.size(), -1);
        s.contact_nodes.clear();
      }
    for (const auto &c : candidates)
      for (unsigned int k = 0; k < c.n_terms; ++k)
        {
          BodyState &s = *states[c.terms[k].body];
          if (s.slot[c.terms[k].node] < 0)
            {
              s.slot[c.terms[k].node] = s.contact_nodes.size();
              s.contact_nodes.push_back(c.terms[k].node);
            }
        }
    // per body: the (contact, term) entries, for the blocks of W
    std::vector<std::vector<std::pair<unsigned int, unsigned int>>> entries(n_b);
    for (unsigned int c = 0; c < nc; ++c)
      for (unsigned int k = 0; k < candidates[c].n_terms; ++k)
        entries[candidates[c].terms[k].body].emplace_back(c, k);
    // The pattern of W, fixed within the step: row contact ca couples to every contact
    // that shares a body with it. The body blocks are summed into it in place, in the
    // order (body, term, term) in which setFromTriplets() would sum the same entries
    // (the same bits), without ~(terms per body)^2 x 4 triplets per Newton iteration
    // (5.8 million at N_p = 256 and P/E = 0.5).
    std::vector<std::vector<unsigned int>> body_contacts(n_b); // unique, by first term
    std::vector<std::vector<unsigned int>> entry_local(n_b);   // entry -> its index there
    std::vector<std::vector<unsigned int>> contact_columns(nc);
    {
      std::vector<int> local(nc, -1);
      for (unsigned int b = 0; b < n_b; ++b)
        {
          for (const auto &[c, k] : entries[b])
            {
              if (local[c] < 0)
                {
                  local[c] = body_contacts[b].size();
                  body_contacts[b].push_back(c);
                }
              entry_local[b].push_back(local[c]);
            }
          for (const unsigned int c : body_contacts[b])
            {
              local[c] = -1;
              contact_columns[c].insert(contact_columns[c].end(),
                                        body_contacts[b].begin(),
                                        body_contacts[b].end());
            }
        }
      for (auto &columns : contact_columns)
        {
          std::sort(columns.begin(), columns.end());
          columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
        }
    }
    // CSR of W (2 nc rows; rows 2c and 2c + 1 share the columns 2c', 2c' + 1)
    std::vector<int> W_outer(2 * nc + 1, 0), W_inner;
    for (unsigned int c = 0; c < nc; ++c)
      for (unsigned int i = 0; i < 2; ++i)
        W_outer[2 * c + i + 1] = W_outer[2 * c + i] + 2 * contact_columns[c].size();
    W_inner.resize(W_outer.back());
    for (unsigned int c = 0; c < nc; ++c)
      for (unsigned int i = 0; i < 2; ++i)
        for (std::size_t p = 0; p < contact_columns[c].size(); ++p)
          for (unsigned int j = 0; j < 2; ++j)
            W_inner[W_outer[2 * c + i] + 2 * p + j] = 2 * contact_columns[c][p] + j;
    // per body: the place of (local a, local b) in row a's columns
    std::vector<std::vector<unsigned int>> block_position(n_b);
    for (unsigned int b = 0; b < n_b; ++b)
      {
        const auto &list = body_contacts[b];
        block_position[b].resize(list.size() * list.size());
        for (std::size_t la = 0; la < list.size(); ++la)
          {
            const auto &columns = contact_columns[list[la]];
            for (std::size_t lb = 0; lb < list.size(); ++lb)
              block_position[b][la * list.size() + lb] =
                  std::lower_bound(columns.begin(), columns.end(), list[lb]) -
                  columns.begin();
          }
      }
    std::vector<std::vector<unsigned int>> on_wall(n_w);
    for (unsigned int c = 0; c < nc; ++c)
      if (candidates[c].contact.wall >= 0)
        on_wall[candidates[c].contact.wall].push_back(c);
    report.detection_seconds = detection_timer.wall_time();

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

    for (auto &state : states)
      {
        BodyState &s = *state;
        s.u0         = s.body->displacement();
        s.v0         = s.velocity;
        s.cells0     = s.body->cell_fields();
        s.v          = s.v0;
        s.columns.resize(s.v.size(), 2 * s.contact_nodes.size());
        s.assembly_seconds = s.factorization_seconds = s.condensation_seconds = 0;
        s.factorisations                                                      = 0;
        if (!repeat || !s.start_linearised)
          {
            s.dv_free.reinit(s.v.size());
            s.shifts           = 0;
            s.start_linearised = false;
          }
      }
    Eigen::VectorXd r(2 * nc);
    for (unsigned int c = 0; c < nc; ++c)
      {
        const auto it = warm_start.find(key(candidates[c].contact));
        r.segment<2>(2 * c) =
            it != warm_start.end() ? it->second : Eigen::Vector2d::Zero();
      }
    std::vector<double> wall_velocity(n_w);
    const auto          restore = [&](const std::string &why) {
      for (auto &state : states)
        {
          state->body->displacement() = state->u0;
          state->body->cell_fields()  = state->cells0;
          state->velocity             = state->v0;
        }
      report.converged = false;
      report.failure   = why;
      return report;
    };
    auto collect_timers = [&]() {
      for (const auto &state : states)
        {
          report.assembly_seconds += state->assembly_seconds;
          report.factorization_seconds += state->factorization_seconds;
          report.condensation_seconds += state->condensation_seconds;
          report.mass_shifts += state->shifts;
          report.body_factorisations += state->factorisations;
        }
    };

    // Newton iteration @p it of one body: its free velocity correction and its
    // compliance columns at the current iterate (independent of the other bodies). A
    // repeat of the step (same start, same h) has the same start iterate: its
    // assembly, factorisation and free velocity are kept from the first attempt, and
    // only the columns of nodes new to the contacts are computed (the same numbers as
    // computing all of them again)
    auto linearise = [&](BodyState &s, const unsigned int it) {
      s.ok = true;
      dealii::Timer   timer;
      Vector<double> &u = s.body->displacement();
      u                 = s.u0;
      u.add(h * theta, s.v, h * (1 - theta), s.v0);
      const auto &constraints = s.body->hanging_node_constraints();
      // A_f^-1 e in the factorisation's frame
      const auto condense = [&](const std::vector<unsigned int> &nodes) {
        if (nodes.empty())
          return Eigen::MatrixXd(u.size(), 0);
        Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(u.size(), 2 * nodes.size());
        for (unsigned int k = 0; k < nodes.size(); ++k)
          for (unsigned int d = 0; d < 2; ++d)
            unit(s.boundary[nodes[k]].dofs[d], 2 * k + d) = 1.0;
        Eigen::MatrixXd columns = s.ldlt.solve(unit);
        s.apply_rotation_term(columns);
        if (constraints.n_constraints() > 0)
          for (long j = 0; j < columns.cols(); ++j)
            {
              Vector<double> column(u.size());
              std::copy(columns.col(j).data(),
                        columns.col(j).data() + u.size(),
                        column.begin());
              constraints.distribute(column);
              std::copy(column.begin(), column.end(), columns.col(j).data());
            }
        return columns;
      };
      // the contact nodes' columns A^-1 e = Q A_f^-1 Q^T e: Q^T turns node k's unit
      // pair E_k into E_k R^T, so they are Q B_k R^T with B_k = A_f^-1 E_k from the
      // cache of the factorisation (only the nodes new to it are solved for)
      const auto contact_columns = [&]() {
        if (s.base_factor_id != s.factor_id)
          {
            s.base_slot.assign(s.boundary.size(), -1);
            s.n_base         = 0;
            s.base_factor_id = s.factor_id;
          }
        std::vector<unsigned int> missing;
        for (const unsigned int node : s.contact_nodes)
          if (s.base_slot[node] < 0)
            missing.push_back(node);
        if (!missing.empty())
          {
            const Eigen::MatrixXd fresh = condense(missing);
            if (s.n_base == 0)
              s.base_columns = fresh;
            else
              {
                s.base_columns.conservativeResize(Eigen::NoChange,
                                                  2 * (s.n_base + missing.size()));
                s.base_columns.rightCols(fresh.cols()) = fresh;
              }
            for (const unsigned int node : missing)
              s.base_slot[node] = s.n_base++;
          }
        for (unsigned int k = 0; k < s.contact_nodes.size(); ++k)
          {
            const auto base =
                s.base_columns.middleCols<2>(2 * s.base_slot[s.contact_nodes[k]]);
            if (!s.rotated_frame())
              s.columns.middleCols<2>(2 * k) = base;
            else
              {
                s.columns.col(2 * k) =
                    s.frame_cos * base.col(0) - s.frame_sin * base.col(1);
                s.columns.col(2 * k + 1) =
                    s.frame_sin * base.col(0) + s.frame_cos * base.col(1);
              }
          }
        if (s.rotated_frame())
          s.turn_pairs(s.columns, 1);
      };
      if (repeat && it == 1 && s.start_linearised)
        {
          contact_columns();
          s.condensation_seconds += timer.wall_time();
          return;
        }
      s.start_linearised = false;
      // the first iterate of a step may keep an earlier step's factorisation (same h)
      // if the body moved, less its translation, by at most the tolerance since
      bool keep = false;
      if (it == 1 && settings.tangent_reuse > 0 && s.factor_valid && s.factor_h == h)
        {
          // the rigid motion since: x - c = R (x_f - c_f) + the deformation, R the
          // mass-weighted best fit (2D Procrustes)
          double centre[2] = {0, 0}, centre_f[2] = {0, 0}, weight = 0;
          for (unsigned int i = 0; i < u.size(); ++i)
            {
              const unsigned int d = s.dof_component[i];
              const double       x = s.dof_reference[i][d];
              centre[d] += s.lumped_mass(i) * (x + u(i));
              centre_f[d] += s.lumped_mass(i) * (x + s.factor_u(i));
              if (d == 0)
                weight += s.lumped_mass(i);
            }
          for (unsigned int d = 0; d < 2; ++d)
            {
              centre[d] /= weight;
              centre_f[d] /= weight;
            }
          const auto relative =
              [&](const unsigned int i, const Vector<double> &w, const double *c) {
                const unsigned int j = s.dof_partner[i];
                return Tensor<1, 2>({s.dof_reference[i][0] + w(i) - c[0],
                                     s.dof_reference[j][1] + w(j) - c[1]});
              };
          double dot = 0, cross = 0;
          for (unsigned int i = 0; i < u.size(); ++i)
            if (s.dof_component[i] == 0)
              {
                const Tensor<1, 2> p = relative(i, u, centre),
                                   q = relative(i, s.factor_u, centre_f);
                dot += s.lumped_mass(i) * (q * p);
                cross += s.lumped_mass(i) * (q[0] * p[1] - q[1] * p[0]);
              }
          const double angle = std::atan2(cross, dot), c = std::cos(angle),
                       sn  = std::sin(angle);
          double deviation = 0;
          for (unsigned int i = 0; i < u.size(); ++i)
            if (s.dof_component[i] == 0)
              {
                const Tensor<1, 2> p = relative(i, u, centre),
                                   q = relative(i, s.factor_u, centre_f);
                deviation            = std::max(
                    deviation,
                    (p - Tensor<1, 2>({c * q[0] - sn * q[1], sn * q[0] + c * q[1]}))
                        .norm());
              }
          keep = deviation <= settings.tangent_reuse * length_scale;
          if (keep)
            {
              s.frame_cos = c;
              s.frame_sin = sn;
            }
          // three-field: and the pressure, whose geometric stiffness p J (F^-T x F^-T
          // - ...) is part of the tangent; in a nearly incompressible body a change
          // of p by mu takes a dilatation of only mu / kappa, far below the
          // displacement test (a stale tangent there made collisions at P/E = 1e-4
          // end in 'iteration matrix not positive definite' and nodes 0.15 d deep)
          const Vector<double> &cells   = s.body->cell_fields();
          const std::size_t     n_cells = s.cell_scale.size();
          const unsigned int    n_p     = n_cells > 0 ? cells.size() / (2 * n_cells) : 0;
          const double          mu      = s.body->material().shear_modulus();
          for (std::size_t c = 0; keep && c < n_cells; ++c)
            {
              double change = 0;
              for (unsigned int a = 0; a < n_p; ++a)
                {
                  const std::size_t k = (2 * c + 1) * n_p + a;
                  change += std::pow(cells(k) - s.factor_cells(k), 2);
                }
              keep = std::sqrt(change) * s.cell_scale[c] <= settings.tangent_reuse * mu;
            }
        }
      SparseMatrix<double> &K = s.tangent; // a kept factorisation's tangent if keep
      Vector<double>        rhs(u.size());
      const AssemblyStatus  status = s.body->assemble_serial(
          u,
          DeadLoad<2>(),
          0.0,
          constraints,
          keep ? nullptr : &K,
          &rhs,
          settings.rotation_load_stiffness && !keep ? &s.internal_force : nullptr);
      if (!status.admissible)
        {
          s.ok = false;
          s.failure =
              std::string(status.inadmissible) + " in a body (assembly at the iterate)";
          return;
        }
      s.min_J = status.min_J;
      s.max_J = status.max_J;
      // rhs = -f_int(u+) (three-field: condensed); the step's residual
      //   R = M (v - v+) + h theta (-f_int+) + h (1 - theta) previous_force - h C v+
      if (!keep)
        {
          s.iteration_matrix.copy_from(K);
          s.iteration_matrix *= h * settings.stiffness_damping + step_scale * step_scale;
          s.rotation_scale = 0;
          if (settings.rotation_load_stiffness)
            {
              s.rotation_term(u, s.internal_force);
              if (s.rotation_virial > 0)
                s.rotation_scale =
                    (h * settings.stiffness_damping + step_scale * step_scale) *
                    s.rotation_virial;
              s.rotation_neutral = s.rotation_scale;
            }
          s.iteration_matrix.add(1.0 + h * settings.mass_damping, s.mass);
        }
      Vector<double> residual(u.size()), tmp(u.size()), diff(s.v0);
      diff -= s.v;
      s.mass.vmult(residual, diff);
      residual.add(h * theta, rhs, h * (1 - theta), s.previous_force);
      if (settings.mass_damping > 0)
        {
          s.mass.vmult(tmp, s.v);
          residual.add(-h * settings.mass_damping, tmp);
        }
      if (settings.stiffness_damping > 0)
        {
          // Q K_f Q^T v for a kept factorisation's tangent
          Eigen::MatrixXd w = Eigen::Map<const Eigen::VectorXd>(s.v.begin(), s.v.size());
          if (keep)
            s.turn_pairs(w, -1);
          const Vector<double> turned(w.data(), w.data() + w.size());
          K.vmult(tmp, turned);
          Eigen::MatrixXd Kw = Eigen::Map<const Eigen::VectorXd>(tmp.begin(), tmp.size());
          if (keep)
            s.turn_pairs(Kw, 1);
          std::copy(Kw.data(), Kw.data() + Kw.size(), tmp.begin());
          residual.add(-h * settings.stiffness_damping, tmp);
        }
      constraints.set_zero(residual);
      s.assembly_seconds += timer.wall_time();
      timer.restart();
      // copy into Eigen (same pattern every time: analyse once); an indefinite A
      // (compressive geometric stiffness beyond rho/h^2) is shifted by s M, s = 1, 4,
      // 16, ... up to 'Maximum mass shift', or the step fails
      if (!keep)
        {
          s.factor_valid = false; // ldlt is overwritten
          s.frame_cos    = 1;
          s.frame_sin    = 0;
        }
      for (double shift = 0; !keep;)
        {
          if (!s.analysed)
            {
              std::vector<Eigen::Triplet<double>> entries;
              entries.reserve(s.iteration_matrix.n_nonzero_elements());
              for (unsigned int row = 0; row < s.iteration_matrix.m(); ++row)
                for (auto e = s.iteration_matrix.begin(row);
                     e != s.iteration_matrix.end(row);
                     ++e)
                  entries.emplace_back(row, e->column(), e->value());
              s.eigen_matrix.resize(u.size(), u.size());
              s.eigen_matrix.setFromTriplets(entries.begin(), entries.end());
              s.ldlt.analyzePattern(s.eigen_matrix);
              // where each entry of deal.II's pattern sits in Eigen's (both fixed)
              s.eigen_position.clear();
              s.eigen_position.reserve(entries.size());
              for (const auto &entry : entries)
                {
                  const int *begin = s.eigen_matrix.innerIndexPtr() +
                                     s.eigen_matrix.outerIndexPtr()[entry.col()];
                  const int *end = s.eigen_matrix.innerIndexPtr() +
                                   s.eigen_matrix.outerIndexPtr()[entry.col() + 1];
                  const int *at = std::lower_bound(begin, end, entry.row());
                  Assert(at != end && *at == entry.row(), dealii::ExcInternalError());
                  s.eigen_position.push_back(at - s.eigen_matrix.innerIndexPtr());
                }
              s.analysed = true;
            }
          else
            {
              // the values in place: the same numbers setFromTriplets() would store
              double     *values = s.eigen_matrix.valuePtr();
              std::size_t k      = 0;
              for (unsigned int row = 0; row < s.iteration_matrix.m(); ++row)
                for (auto e = s.iteration_matrix.begin(row);
                     e != s.iteration_matrix.end(row);
                     ++e)
                  values[s.eigen_position[k++]] = e->value();
            }
          s.ldlt.factorize(s.eigen_matrix);
          if (s.ldlt.info() == Eigen::Success)
            {
              const long negative = (s.ldlt.vectorD().array() <= 0).count();
              if (s.rotation_scale > 0)
                {
                  // (A + a g g^T): det scales by 1 + a g^T A^-1 g, and a positive
                  // rank-one term removes at most one negative eigenvalue, so it is
                  // positive definite iff A is (the factor is then positive), or A
                  // has one negative eigenvalue and the factor is negative. Neutral
                  // rotation (a = the virial) can leave a mode of rotation coupled
                  // to torsion slightly negative: then the rotation is stiffened,
                  // a = 2 / (-g^T A^-1 g) (twice the least that makes it definite),
                  // up to 10x the virial, before the mass shift
                  s.rotation_z    = s.ldlt.solve(s.rotation_g);
                  const double gz = s.rotation_g.dot(s.rotation_z);
                  if (negative == 1 && gz < 0 && (s.ldlt.vectorD().array() != 0).all())
                    {
                      s.rotation_scale = std::max(s.rotation_scale, -2 / gz);
                      if (s.rotation_scale <= 10 * s.rotation_neutral)
                        {
                          s.rotation_denominator = 1 + s.rotation_scale * gz;
                          break;
                        }
                      s.rotation_scale = s.rotation_neutral;
                    }
                  s.rotation_denominator = 1 + s.rotation_scale * gz;
                  if (negative == 0)
                    break;
                }
              else if (negative == 0)
                break;
            }
          const double next = shift == 0 ? 1.0 : 4 * shift;
          if (next > settings.max_mass_shift)
            {
              // an indefinite A makes W indefinite too
              s.ok      = false;
              s.failure = "iteration matrix not positive definite";
              return;
            }
          s.iteration_matrix.add(next - shift, s.mass);
          shift = next;
          ++s.shifts;
        }
      if (!keep)
        {
          s.factor_valid = true;
          s.factor_h     = h;
          s.factor_u     = u;
          s.factor_cells = s.body->cell_fields();
          ++s.factor_id;
          ++s.factorisations;
        }
      {
        const Eigen::Map<const Eigen::VectorXd> b(residual.begin(), residual.size());
        const Eigen::MatrixXd                   x = s.solve(b);
        std::copy(x.data(), x.data() + x.size(), s.dv_free.begin());
        constraints.distribute(s.dv_free);
      }
      s.start_linearised = it == 1;
      s.factorization_seconds += timer.wall_time();
      timer.restart();
      // condensation onto the contact nodes: A^-1 e for both DoFs of each, in one
      // multi-right-hand-side solve
      contact_columns();
      s.condensation_seconds += timer.wall_time();
    };

    for (unsigned int it = 1; it <= settings.max_newton; ++it)
      {
        report.newton_iterations = it;
        dealii::parallel::apply_to_subranges(
            0u,
            n_b,
            [&](const unsigned int begin, const unsigned int end) {
              for (unsigned int b = begin; b < end; ++b)
                linearise(*states[b], it);
            },
            1);
        report.min_J = 1e300;
        report.max_J = -1e300;
        for (const auto &state : states)
          {
            if (!state->ok)
              {
                collect_timers();
                return restore(state->failure);
              }
            report.min_J = std::min(report.min_J, state->min_J);
            report.max_J = std::max(report.max_J, state->max_J);
          }

        // --- the contact problem u_c = W r + q in local (normal, tangent) coordinates
        dealii::Timer contact_timer;
        if (nc > 0)
          {
            FrictionContactProblem problem;
            problem.n_contacts = nc;
            problem.q.setZero(2 * nc);
            problem.mu.resize(nc);
            double q_without_walls = 0;
            for (unsigned int c = 0; c < nc; ++c)
              {
                const Candidate   &cc = candidates[c];
                const Tensor<1, 2> n  = cc.contact.normal, t({-n[1], n[0]});
                Tensor<1, 2>       vf;
                for (unsigned int k = 0; k < cc.n_terms; ++k)
                  {
                    const BodyState &s    = *states[cc.terms[k].body];
                    const auto      &dofs = s.boundary[cc.terms[k].node].dofs;
                    for (unsigned int d = 0; d < 2; ++d)
                      vf[d] +=
                          cc.terms[k].coefficient * (s.v(dofs[d]) + s.dv_free(dofs[d]));
                  }
                const double wall_part =
                    cc.contact.wall >= 0 ? wall_free[cc.contact.wall] : 0.0;
                problem.q(2 * c)     = n * vf - wall_part + cc.gap0 / step_scale;
                problem.q(2 * c + 1) = t * vf;
                problem.mu(c)        = cc.mu;
                q_without_walls += std::pow(problem.q(2 * c) + wall_part, 2) +
                                   std::pow(problem.q(2 * c + 1), 2);
              }
            // the error's scale without the walls' free flight (FrictionContactProblem)
            problem.q_scale = std::sqrt(q_without_walls);
            // body blocks: sum over terms on the same body of c_k c_l F_a^T C F_b
            std::vector<double> W_values(W_inner.size(), 0.0);
            for (unsigned int b = 0; b < n_b; ++b)
              {
                const BodyState    &s        = *states[b];
                const std::size_t   n_local  = body_contacts[b].size();
                const unsigned int *position = block_position[b].data();
                for (std::size_t ea = 0; ea < entries[b].size(); ++ea)
                  {
                    const auto [ca, ka]     = entries[b][ea];
                    const Candidate    &A   = candidates[ca];
                    const Tensor<1, 2>  na  = A.contact.normal, ta({-na[1], na[0]});
                    const auto         &dof = s.boundary[A.terms[ka].node].dofs;
                    const unsigned int *row_position =
                        position + entry_local[b][ea] * n_local;
                    double *row_n = W_values.data() + W_outer[2 * ca];
                    double *row_t = W_values.data() + W_outer[2 * ca + 1];
                    for (std::size_t eb = 0; eb < entries[b].size(); ++eb)
                      {
                        const auto [cb, kb]     = entries[b][eb];
                        const Candidate   &B    = candidates[cb];
                        const Tensor<1, 2> nb   = B.contact.normal, tb({-nb[1], nb[0]});
                        const unsigned int slot = s.slot[B.terms[kb].node];
                        Tensor<2, 2>       C;
                        for (unsigned int i = 0; i < 2; ++i)
                          for (unsigned int j = 0; j < 2; ++j)
                            C[i][j] = s.columns(dof[i], 2 * slot + j);
                        C *= A.terms[ka].coefficient * B.terms[kb].coefficient;
                        const unsigned int at = 2 * row_position[entry_local[b][eb]];
                        row_n[at] += na * (C * nb);
                        row_n[at + 1] += na * (C * tb);
                        row_t[at] += ta * (C * nb);
                        row_t[at + 1] += ta * (C * tb);
                      }
                  }
              }
            for (unsigned int w = 0; w < n_w; ++w)
              if (wall_compliance[w] > 0 && !on_wall[w].empty())
                problem.rank_one.push_back({wall_compliance[w], on_wall[w]});
            problem.W = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>>(
                2 * nc,
                2 * nc,
                W_inner.size(),
                W_outer.data(),
                W_inner.data(),
                W_values.data());

            Eigen::VectorXd    u_local;
            NlgsSolver::Result contact_result;
            const auto        &contact = contact_settings;
            bool               solved  = false;
            // Lemke's LCP has one unknown per frictionless contact, four per frictional
            unsigned int lcp_size = 0;
            for (unsigned int c = 0; c < nc; ++c)
              lcp_size += problem.mu(c) > 0 ? 4 : 1;
            // the direct methods on @p p (W, or W regularised), the error measured on
            // p; a better iterate than r is kept as the NLGS's warm start. Frictionless
            // sets go to the active set methods first at any size (sparse, exact; Lemke
            // pivots on the dense LCP, O(m^3): 65 % of an N_p = 64 run's time at
            // ~170-400 contacts), Lemke where they fail
            const bool frictionless   = (problem.mu.array() == 0).all();
            const auto solve_directly = [&](const FrictionContactProblem &p) {
              if (contact.method == "auto" && frictionless)
                {
                  Eigen::VectorXd r_set = r, u_set;
                  const auto      set_result =
                      ActiveSetSolver::solve(p, r_set, u_set, contact.tolerance);
                  report.active_set_iterations += set_result.iterations;
                  report.primal_iterations += set_result.primal_iterations;
                  report.active_set_factorisations += set_result.factorisations;
                  const double error = set_result.error; // on p, at r_set
                  if (set_result.converged && error <= contact.tolerance)
                    {
                      r                        = r_set;
                      contact_result.converged = true;
                      contact_result.error     = error;
                      return true;
                    }
                  if (error < natural_map_error(p, r, p.velocity(r)))
                    r = r_set;
                }
              if (contact.method == "lemke" ||
                  (contact.method == "auto" && lcp_size <= contact.lemke_max_contacts))
                {
                  Eigen::VectorXd r_lemke;
                  if (solve_contact_lemke(p, r_lemke, u_local))
                    {
                      const double error   = natural_map_error(p, r_lemke, u_local);
                      contact_result.error = error;
                      if (error <= contact.tolerance)
                        {
                          r                        = r_lemke;
                          contact_result.converged = true;
                          return true;
                        }
                      if (error < natural_map_error(p, r, p.velocity(r)))
                        r = r_lemke;
                    }
                }
              return false;
            };
            // two passes make rows of W nearly dependent where a node sits in a notch
            // (held by both segments of the reflex vertex, while the vertex node is
            // held by the node's own segments); Lemke's pivoting then runs to its
            // limit without a solution, and the active set's factorisation fails, so
            // the direct methods solve W + eps I (a contact compliance eps W_mean,
            // 'Regularisation'); the NLGS fallback solves W itself
            if (contact.regularisation > 0 && contact.method != "nlgs")
              {
                FrictionContactProblem regularised = problem;
                const double shift = contact.regularisation * problem.W.diagonal().mean();
                for (unsigned int i = 0; i < 2 * nc; ++i)
                  regularised.W.coeffRef(i, i) += shift;
                solved = solve_directly(regularised);
              }
            else
              solved = solve_directly(problem);
            if (!solved && contact.method != "lemke")
              contact_result = nlgs.solve(problem, r, u_local);
            report.nlgs_iterations += contact_result.iterations;
            report.contact_seconds += contact_timer.wall_time();
            ++report.contact_solves;
            report.nlgs_error = contact_result.error;
            if (!contact_result.converged)
              {
                collect_timers();
                return restore("contact solver did not converge (error " +
                               std::to_string(contact_result.error) + ")");
              }
          }

        // --- update: dv = dv_free + A^-1 H r; walls: s' = free - r_n / m
        std::vector<std::vector<std::pair<unsigned int, Tensor<1, 2>>>> forces(n_b);
        for (unsigned int w = 0; w < n_w; ++w)
          wall_velocity[w] = wall_free[w];
        for (unsigned int c = 0; c < nc; ++c)
          {
            const Candidate   &cc = candidates[c];
            const Tensor<1, 2> n  = cc.contact.normal, t({-n[1], n[0]});
            const Tensor<1, 2> f  = r(2 * c) * n + r(2 * c + 1) * t;
            for (unsigned int k = 0; k < cc.n_terms; ++k)
              forces[cc.terms[k].body].emplace_back(cc.terms[k].node,
                                                    cc.terms[k].coefficient * f);
            if (cc.contact.wall >= 0)
              wall_velocity[cc.contact.wall] -=
                  wall_compliance[cc.contact.wall] * r(2 * c);
          }
        dealii::parallel::apply_to_subranges(
            0u,
            n_b,
            [&](const unsigned int begin, const unsigned int end) {
              for (unsigned int b = begin; b < end; ++b)
                {
                  BodyState     &s  = *states[b];
                  Vector<double> dv = s.dv_free;
                  for (const auto &[node, f] : forces[b])
                    {
                      const unsigned int slot = s.slot[node];
                      for (unsigned int i = 0; i < dv.size(); ++i)
                        dv(i) += f[0] * s.columns(i, 2 * slot) +
                                 f[1] * s.columns(i, 2 * slot + 1);
                    }
                  // three-field cell fields follow the displacement update h theta dv
                  dv *= step_scale;
                  s.body->cell_fields().add(1.0, s.body->cell_field_increment(dv));
                  s.v.add(1.0 / step_scale, dv);
                  s.update = dv.linfty_norm() / length_scale;
                }
            },
            1);
        double update = 0;
        for (const auto &state : states)
          update = std::max(update, state->update);
        if (update <= settings.newton_tolerance || (it > 1 && update <= 1e-14) ||
            settings.linearly_implicit)
          {
            report.converged = true;
            break;
          }
      }
    collect_timers();
    if (!report.converged)
      return restore("Newton did not converge in " + std::to_string(settings.max_newton) +
                     " iterations");
    // a linearly implicit step was assembled at its start, not its end: an element
    // inverted by the update would make every later step fail, whatever its length
    if (settings.linearly_implicit)
      {
        std::vector<double> min_J(n_b, 1.0);
        dealii::parallel::apply_to_subranges(
            0u,
            n_b,
            [&](const unsigned int begin, const unsigned int end) {
              for (unsigned int b = begin; b < end; ++b)
                {
                  const BodyState &s = *states[b];
                  Vector<double>   u = s.u0;
                  u.add(h * theta, s.v, h * (1 - theta), s.v0);
                  min_J[b] = s.body->min_jacobian(u);
                }
            },
            1);
        if (*std::min_element(min_J.begin(), min_J.end()) <= 0)
          return restore("J <= 0 at the end of the step");
      }
    // a node that moves further in one step than the depth the detection trusts (0.1
    // body sizes) can pass through a neighbour unseen; in quasi-static levels no node
    // comes near it (the creep from the N_p = 1500 deposit moved ~1e-3 d per step), so
    // such a step is a failure of the step, not physics (an N_p = 1500 run accepted one
    // that left a body with a velocity that put a node 4.3 d inside another the step
    // after, and no cut of h recovered from it)
    {
      double moved = 0;
      for (const auto &state : states)
        for (unsigned int i = 0; i < state->v.size(); ++i)
          moved = std::max(
              moved, std::abs(h * (theta * state->v(i) + (1 - theta) * state->v0(i))));
      if (moved > 0.1 * length_scale)
        return restore("a node moved " + std::to_string(moved / length_scale) +
                       " body sizes in one step");
    }

    // --- accept: u+, v+, walls, contact impulses
    dealii::parallel::apply_to_subranges(
        0u,
        n_b,
        [&](const unsigned int begin, const unsigned int end) {
          for (unsigned int b = begin; b < end; ++b)
            {
              BodyState      &s = *states[b];
              Vector<double> &u = s.body->displacement();
              u                 = s.u0;
              u.add(h * theta, s.v, h * (1 - theta), s.v0);
              s.velocity = s.v;
              // f_int at the new state, needed by the next step only for theta < 1
              if (theta < 1)
                s.body->assemble_serial(u,
                                        DeadLoad<2>(),
                                        0.0,
                                        s.body->hanging_node_constraints(),
                                        nullptr,
                                        &s.previous_force,
                                        nullptr);
            }
        },
        1);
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
        Contact &contact         = candidates[c].contact;
        contact.r                = r.segment<2>(2 * c);
        contact.force            = contact.r / h;
        warm_start[key(contact)] = contact.r;
        // the gap at the end of the step with the geometry of the detection
        const Candidate &cc = candidates[c];
        if (contact.wall >= 0)
          {
            contact.gap =
                walls[contact.wall].gap(states[contact.body]->position(contact.node));
            wall_force[contact.wall] += contact.force(0);
          }
        else
          {
            Tensor<1, 2> x;
            for (unsigned int k = 0; k < cc.n_terms; ++k)
              x += cc.terms[k].coefficient *
                   states[cc.terms[k].body]->position(cc.terms[k].node);
            // x = node - segment point; the normal's origin is the segment
            contact.gap = contact.normal * x;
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
    for (unsigned int b = 0; b < n_b; ++b)
      {
        const BodyState &s = *states[b];
        for (unsigned int a = 0; a < s.boundary.size(); ++a)
          for (unsigned int w = 0; w < n_w; ++w)
            {
              const double penetration = -walls[w].gap(s.position(a));
              if (penetration > report.max_penetration)
                {
                  report.max_penetration = penetration;
                  report.deepest_body    = b;
                }
            }
        Vector<double> Mv(s.velocity.size());
        s.mass.vmult(Mv, s.velocity);
        const double energy = 0.5 * (s.velocity * Mv);
        report.kinetic_energy += energy;
        if (energy > report.max_body_kinetic_energy)
          {
            report.max_body_kinetic_energy = energy;
            report.most_kinetic_body       = b;
          }
      }
    return report;
  }
} // namespace softgrain
