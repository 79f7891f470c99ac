#include <softgrain/base/exceptions.h>
#include <softgrain/base/wall_clock.h>
#include <softgrain/solver/integrated_body.h>

#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace softgrain
{
  namespace
  {
    /// the boundary nodes counter-clockwise (boundary_nodes() sorts them by angle;
    /// the sign of the polygon's area tells the sense)
    std::vector<DeformableBody<2>::BoundaryNode>
    counter_clockwise_boundary(const DeformableBody<2> &body)
    {
      auto   boundary = body.boundary_nodes();
      double area     = 0;
      for (std::size_t a = 0; a < boundary.size(); ++a)
        {
          const auto &p = boundary[a].reference_position,
                     &q = boundary[(a + 1) % boundary.size()].reference_position;
          area += p[0] * q[1] - q[0] * p[1];
        }
      if (area < 0)
        std::reverse(boundary.begin(), boundary.end());
      return boundary;
    }

    /// the indices of the boundary nodes that are mesh vertices
    std::vector<unsigned int>
    vertex_nodes(const DeformableBody<2>                            &body,
                 const std::vector<DeformableBody<2>::BoundaryNode> &boundary)
    {
      std::vector<unsigned int> vertices;
      const double              scale = GridTools::diameter(body.triangulation());
      for (const auto &cell : body.triangulation().active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            for (unsigned int v = 0; v < 2; ++v)
              {
                unsigned int nearest = 0;
                double       best    = std::numeric_limits<double>::max();
                for (unsigned int a = 0; a < boundary.size(); ++a)
                  {
                    const double d =
                        boundary[a].reference_position.distance(face->vertex(v));
                    if (d < best)
                      best = d, nearest = a;
                  }
                if (best < 1e-9 * scale)
                  vertices.push_back(nearest);
              }
      std::sort(vertices.begin(), vertices.end());
      vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
      return vertices;
    }

    /// assembles the consistent mass matrix, keeps its nonzero entries in @p pattern
    /// and @p mass, and returns M 1. The body's pattern couples both components of
    /// every pair of nodes, the mass only equal ones: half of its entries are zeros,
    /// which cost a product as much as the others (M v is formed three times per
    /// step). The entries keep their order in each row (diagonal first), so a
    /// product sums the same terms in the same order: the same bits.
    Vector<double>
    assemble_mass(const DeformableBody<2> &body,
                  const double             density,
                  SparsityPattern         &pattern,
                  SparseMatrix<double>    &mass)
    {
      SparseMatrix<double> full;
      body.assemble_mass_matrix(density, full);
      copy_nonzero_entries(full, pattern, mass);
      Vector<double> ones(body.n_dofs()), lumped(body.n_dofs());
      ones = 1.0;
      mass.vmult(lumped, ones);
      return lumped;
    }
  } // namespace

  IntegratedBody::IntegratedBody(DeformableBody<2> &body,
                                 const double       density,
                                 const bool         linear_multipliers)
      : deformable(&body)
      , boundary_nodes(counter_clockwise_boundary(body))
      // mass is constructed before lumped_mass (declaration order) and filled here
      , lumped_mass(assemble_mass(body, density, mass_pattern, mass))
      , rigid(body, lumped_mass)
      , iteration_matrix(body.sparsity_pattern(), mass, rigid)
      , reuse(body)
      , accepted_velocity(body.n_dofs())
      , previous_force(body.n_dofs())
      , internal_force(body.n_dofs())
  {
    tangent.reinit(body.sparsity_pattern());
    std::vector<Point<2>> reference;
    for (const auto &node : boundary_nodes)
      reference.push_back(node.reference_position);
    try
      {
        curve = BoundaryCurve(body.finite_element().degree,
                              reference,
                              vertex_nodes(body, boundary_nodes),
                              linear_multipliers);
      }
    catch (const std::exception &e)
      {
        no_curve = e.what();
      }
  }

  const BoundaryCurve &
  IntegratedBody::boundary_curve() const
  {
    if (!no_curve.empty())
      throw std::runtime_error("mortar contact needs a boundary of one closed chain of "
                               "faces: " +
                               no_curve);
    return curve;
  }

  Point<2>
  IntegratedBody::position(const unsigned int a) const
  {
    const auto &node = boundary_nodes[a];
    const auto &u    = deformable->displacement();
    return node.reference_position + Tensor<1, 2>({u(node.dofs[0]), u(node.dofs[1])});
  }

  Tensor<1, 2>
  IntegratedBody::node_velocity(const unsigned int a) const
  {
    const auto &node = boundary_nodes[a];
    return Tensor<1, 2>(
        {accepted_velocity(node.dofs[0]), accepted_velocity(node.dofs[1])});
  }

  BoundaryKinematics
  IntegratedBody::kinematics() const
  {
    BoundaryKinematics k;
    k.position.reserve(boundary_nodes.size());
    k.velocity.reserve(boundary_nodes.size());
    for (unsigned int a = 0; a < boundary_nodes.size(); ++a)
      {
        k.position.push_back(position(a));
        k.velocity.push_back(node_velocity(a));
      }
    if (no_curve.empty())
      k.curve = &curve;
    return k;
  }

  const Vector<double> &
  IntegratedBody::accepted_momentum() const
  {
    // the velocity may also be set from outside (initial conditions, checkpoints)
    if (momentum_of.size() != accepted_velocity.size() ||
        !(momentum_of == accepted_velocity))
      {
        momentum.reinit(accepted_velocity.size());
        mass.vmult(momentum, accepted_velocity);
        momentum_of = accepted_velocity;
      }
    return momentum;
  }

  double
  IntegratedBody::kinetic_energy() const
  {
    return 0.5 * (accepted_velocity * accepted_momentum());
  }

  void
  IntegratedBody::begin_attempt(const Step &step, const unsigned int n_contact_nodes)
  {
    u0     = deformable->displacement();
    v0     = accepted_velocity;
    cells0 = deformable->cell_fields();
    f0     = previous_force;
    v      = v0;
    compliance_columns.resize(v.size(), 2 * n_contact_nodes);
    assembly_seconds = factorisation_seconds = condensation_seconds = 0;
    factorisations                                                  = 0;
    if (!step.repeat || !start_linearised)
      {
        dv_free.reinit(v.size());
        shifts           = 0;
        start_linearised = false;
      }
  }

  void
  IntegratedBody::linearise(const Step                      &step,
                            const unsigned int               it,
                            const std::vector<unsigned int> &contact_nodes)
  {
    admissible = true;
    WallClock                   timer;
    const MoreauJeanParameters &settings = *step.settings;
    const double                h = step.h, theta = settings.theta;
    Vector<double>             &u = deformable->displacement();
    u                             = u0;
    u.add(h * theta, v, h * (1 - theta), v0);
    const auto &constraints = deformable->hanging_node_constraints();
    if (step.repeat && it == 1 && start_linearised)
      {
        compliance.compute(iteration_matrix,
                           boundary_nodes,
                           constraints,
                           contact_nodes,
                           compliance_columns);
        condensation_seconds += timer.seconds();
        return;
      }
    start_linearised = false;
    // the first iterate of a step may keep an earlier step's factorisation (same h),
    // turned by the body's rigid rotation since
    bool keep = false;
    if (it == 1 && settings.tangent_reuse > 0)
      {
        RigidMotion::Fit fit;
        keep = reuse.may_keep(h,
                              u,
                              deformable->cell_fields(),
                              rigid,
                              settings.tangent_reuse * step.length_scale,
                              settings.tangent_reuse *
                                  deformable->material().shear_modulus(),
                              fit);
        if (keep)
          iteration_matrix.set_frame(fit.cos, fit.sin);
      }
    Vector<double> residual(u.size());
    if (!assemble(step, keep, residual))
      return;
    assembly_seconds += timer.seconds();
    timer.restart();
    if (!keep && !factorise(step))
      return;
    {
      const Eigen::Map<const Eigen::VectorXd> b(residual.begin(), residual.size());
      const Eigen::MatrixXd                   x = iteration_matrix.solve(b);
      std::copy(x.data(), x.data() + x.size(), dv_free.begin());
      constraints.distribute(dv_free);
    }
    start_linearised = it == 1;
    factorisation_seconds += timer.seconds();
    timer.restart();
    // condensation onto the contact nodes: A^-1 e for both DoFs of each
    compliance.compute(
        iteration_matrix, boundary_nodes, constraints, contact_nodes, compliance_columns);
    condensation_seconds += timer.seconds();
  }

  bool
  IntegratedBody::assemble(const Step &step, const bool keep, Vector<double> &residual)
  {
    const MoreauJeanParameters &settings = *step.settings;
    const double                h = step.h, theta = settings.theta;
    const Vector<double>       &u           = deformable->displacement();
    const auto                 &constraints = deformable->hanging_node_constraints();
    Vector<double>              rhs(u.size());
    // the tangent is overwritten here: a kept factorisation stays usable (its LDL^T
    // is untouched), except with stiffness damping, whose kept steps multiply by the
    // tangent too (an assembly that fails part-way would leave it half-written)
    if (!keep && settings.stiffness_damping > 0)
      reuse.invalidate();
    const AssemblyStatus status = deformable->assemble_serial(
        u,
        DeadLoad<2>(),
        0.0,
        constraints,
        keep ? nullptr : &tangent, // a kept factorisation's tangent if keep
        &rhs,
        settings.rotation_load_stiffness && !keep ? &internal_force : nullptr,
        false); // no energy, no force scale: a step reads neither
    if (!status.admissible)
      {
        admissible = false;
        why = std::string(status.inadmissible) + " in a body (assembly at the iterate)";
        return false;
      }
    min_J = status.min_J;
    max_J = status.max_J;
    // rhs = -f_int(u+) (three-field: condensed); the step's residual
    //   R = M (v - v+) + h theta (-f_int+) + h (1 - theta) previous_force - h C v+
    // at a step's first iterate v = v0: the inertial term is zero and M v is the
    // accepted momentum, which the last step's kinetic energy formed (the same
    // products, so the same bits, without two of a step's three M v)
    Vector<double> tmp(u.size());
    const bool     at_start = v == v0;
    if (at_start)
      residual = 0;
    else
      {
        Vector<double> diff(v0);
        diff -= v;
        mass.vmult(residual, diff);
      }
    residual.add(h * theta, rhs, h * (1 - theta), previous_force);
    if (settings.mass_damping > 0)
      {
        if (at_start)
          tmp = accepted_momentum();
        else
          mass.vmult(tmp, v);
        residual.add(-h * settings.mass_damping, tmp);
      }
    if (settings.stiffness_damping > 0)
      {
        // Q K_f Q^T v for a kept factorisation's tangent
        Eigen::MatrixXd w = Eigen::Map<const Eigen::VectorXd>(v.begin(), v.size());
        if (keep)
          rigid.turn_pairs(w, iteration_matrix.cos(), -iteration_matrix.sin());
        const Vector<double> turned(w.data(), w.data() + w.size());
        tangent.vmult(tmp, turned);
        Eigen::MatrixXd Kw = Eigen::Map<const Eigen::VectorXd>(tmp.begin(), tmp.size());
        if (keep)
          iteration_matrix.turn_to_current_frame(Kw);
        std::copy(Kw.data(), Kw.data() + Kw.size(), tmp.begin());
        residual.add(-h * settings.stiffness_damping, tmp);
      }
    constraints.set_zero(residual);
    return true;
  }

  bool
  IntegratedBody::factorise(const Step &step)
  {
    const MoreauJeanParameters &settings = *step.settings;
    const double                h = step.h, step_scale = settings.theta * h;
    const double                stiffness_coefficient =
        h * settings.stiffness_damping + step_scale * step_scale;
    iteration_matrix.assemble(
        tangent, stiffness_coefficient, 1.0 + h * settings.mass_damping);
    if (settings.rotation_load_stiffness)
      {
        // a g g^T with a the virial -f_int . (x - c) of the compressed body: exactly
        // minus its geometric stiffness in rotation r^T K r (frame invariance), so
        // the rotation is neutral again
        Vector<double> r;
        const double   virial =
            rigid.rotation(deformable->displacement(), internal_force, r);
        iteration_matrix.set_rotation_term(
            r, virial > 0 ? stiffness_coefficient * virial : 0.0);
      }
    reuse.invalidate(); // the factorisation is overwritten
    if (!iteration_matrix.factorise(settings.max_mass_shift, shifts))
      {
        admissible = false;
        why        = "iteration matrix not positive definite";
        return false;
      }
    reuse.record(h, deformable->displacement(), deformable->cell_fields());
    ++factorisations;
    return true;
  }

  double
  IntegratedBody::end_state_min_jacobian(const Step &step) const
  {
    const double   h = step.h, theta = step.settings->theta;
    Vector<double> u = u0;
    u.add(h * theta, v, h * (1 - theta), v0);
    return deformable->min_jacobian(u);
  }

  double
  IntegratedBody::largest_step_displacement(const Step &step) const
  {
    const double h = step.h, theta = step.settings->theta;
    double       moved = 0;
    for (unsigned int i = 0; i < v.size(); ++i)
      moved = std::max(moved, std::abs(h * (theta * v(i) + (1 - theta) * v0(i))));
    return moved;
  }

  void
  IntegratedBody::accept(const Step &step)
  {
    const double    h = step.h, theta = step.settings->theta;
    Vector<double> &u = deformable->displacement();
    u                 = u0;
    u.add(h * theta, v, h * (1 - theta), v0);
    accepted_velocity = v;
    // f_int at the new state, needed by the next step only for theta < 1
    if (theta < 1)
      deformable->assemble_serial(u,
                                  DeadLoad<2>(),
                                  0.0,
                                  deformable->hanging_node_constraints(),
                                  nullptr,
                                  &previous_force,
                                  nullptr,
                                  false);
  }

  void
  IntegratedBody::rebuild_kept_factorisation(const MoreauJeanParameters &settings,
                                             const double                length_scale)
  {
    compliance                = ComplianceCache();
    double                h   = 0;
    const Vector<double> *u_f = nullptr;
    const Vector<double> *c_f = nullptr;
    if (!reuse.kept(h, u_f, c_f))
      return;
    // the state it was assembled at (copies: factorise() records them anew)
    const Vector<double> u_kept = *u_f, cells_kept = *c_f;
    Vector<double>      &u     = deformable->displacement();
    Vector<double>      &c     = deformable->cell_fields();
    const Vector<double> u_now = u, cells_now = c;
    u = u_kept;
    c = cells_kept;
    // assemble() also forms the residual (not used here) from v0, v and the previous
    // force: sized and set so that it reads nothing stale
    v0 = accepted_velocity;
    v  = v0;
    const Step         step{h, length_scale, false, &settings};
    Vector<double>     residual(u.size());
    const unsigned int shifts_before = shifts;
    const bool         rebuilt       = assemble(step, false, residual) && factorise(step);
    shifts                           = shifts_before;
    factorisations                   = 0;
    u                                = u_now;
    c                                = cells_now;
    start_linearised                 = false;
    if (!rebuilt)
      throw SolverFailure("the kept factorisation of a body could not be rebuilt from "
                          "the checkpoint (" +
                          why + ")");
  }

  void
  IntegratedBody::restore()
  {
    deformable->displacement() = u0;
    deformable->cell_fields()  = cells0;
    accepted_velocity          = v0;
    previous_force             = f0;
  }
} // namespace softgrain
