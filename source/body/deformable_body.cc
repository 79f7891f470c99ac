#include <softgrain/base/exceptions.h>
#include <softgrain/body/deformable_body.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <fstream>
#include <limits>

namespace softgrain
{
  void
  FiniteElementParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Finite element");
    prm.declare_entry("Formulation",
                      "three-field",
                      Patterns::Selection("three-field|displacement"),
                      "three-field: u-p-J mixed Q_k x DGP_{k-1} x DGP_{k-1} with p and J "
                      "condensed per cell (locking-free); displacement: pure Q_k (locks "
                      "for nearly incompressible material).");
    prm.declare_entry("Polynomial degree",
                      "2",
                      Patterns::Integer(1, 4),
                      "Degree k of the displacement element Q_k [-].");
    prm.declare_entry("Mapping degree",
                      "0",
                      Patterns::Integer(0, 4),
                      "Degree of the geometry mapping [-]; 0 means the element degree "
                      "(isoparametric, needed on curved boundaries).");
    prm.declare_entry("Extra quadrature points",
                      "0",
                      Patterns::Integer(0, 3),
                      "Gauss points per direction beyond k+1 [-].");
    prm.leave_subsection();
  }

  void
  FiniteElementParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Finite element");
    formulation      = prm.get("Formulation") == "three-field" ? Formulation::three_field
                                                               : Formulation::displacement;
    degree           = prm.get_integer("Polynomial degree");
    mapping_degree   = prm.get_integer("Mapping degree");
    extra_quadrature = prm.get_integer("Extra quadrature points");
    prm.leave_subsection();
  }

  namespace
  {
    /// J - 1 at the output points, from the displacement gradient.
    template <int dim> class VolumetricStrain : public DataPostprocessorScalar<dim>
    {
    public:
      VolumetricStrain()
          : DataPostprocessorScalar<dim>("J_minus_1", update_gradients)
      {
      }

      void
      evaluate_vector_field(const DataPostprocessorInputs::Vector<dim> &inputs,
                            std::vector<Vector<double>> &computed) const override
      {
        for (unsigned int q = 0; q < inputs.solution_gradients.size(); ++q)
          {
            Tensor<2, dim> F;
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int j = 0; j < dim; ++j)
                F[i][j] = (i == j ? 1.0 : 0.0) + inputs.solution_gradients[q][i][j];
            computed[q](0) = determinant(F) - 1.0;
          }
      }
    };
  } // namespace

  template <int dim>
  DeformableBody<dim>::DeformableBody(const FiniteElementParameters &parameters,
                                      const NeoHookeanPlaneStrain   &material)
      : fe_parameters(parameters)
      , law(material)
      , fe(FE_Q<dim>(parameters.degree), dim)
      , mapping_q(std::make_unique<MappingQ<dim>>(parameters.effective_mapping_degree()))
      , quadrature(parameters.degree + 1 + parameters.extra_quadrature)
      , face_quadrature(parameters.degree + 1 + parameters.extra_quadrature)
      , dofs(tria)
  {
    static_assert(dim == 2, "the plane-strain law is two-dimensional");
    n_pressure_functions = parameters.formulation == Formulation::three_field
                               ? parameters.degree * (parameters.degree + 1) / 2
                               : 0;
  }

  template <int dim> DeformableBody<dim>::~DeformableBody()
  {
    dofs.clear();
  }

  template <int dim>
  void
  DeformableBody<dim>::setup()
  {
    dofs.distribute_dofs(fe);
    hanging_nodes.clear();
    DoFTools::make_hanging_node_constraints(dofs, hanging_nodes);
    hanging_nodes.close();
    DynamicSparsityPattern dsp(dofs.n_dofs(), dofs.n_dofs());
    DoFTools::make_sparsity_pattern(dofs, dsp, hanging_nodes, true);
    tangent.reinit(dsp);
    u.reinit(dofs.n_dofs());
  }

  template <int dim>
  AssemblyStatus
  DeformableBody<dim>::assemble(const Vector<double>            &state,
                                const DeadLoad<dim>             &load,
                                const double                     load_factor,
                                const AffineConstraints<double> &constraints,
                                TrilinosWrappers::SparseMatrix  *matrix,
                                Vector<double>                  *rhs,
                                Vector<double>                  *internal_force) const
  {
    const bool three_field = fe_parameters.formulation == Formulation::three_field;
    const bool need_matrix =
        matrix != nullptr || (rhs != nullptr && constraints.has_inhomogeneities());

    FEValues<dim>     fe_values(*mapping_q,
                            fe,
                            quadrature,
                            update_values | update_gradients | update_JxW_values |
                                update_quadrature_points);
    FEFaceValues<dim> fe_face_values(*mapping_q,
                                     fe,
                                     face_quadrature,
                                     update_values | update_JxW_values |
                                         update_quadrature_points);

    const unsigned int n_u = fe.n_dofs_per_cell();
    const unsigned int n_p = n_pressure_functions;
    // pressure shape values N_p(a, q): monomials xi^i eta^j, i + j <= k - 1
    FullMatrix<double> N_p(n_p, quadrature.size());
    const unsigned int p_degree = fe_parameters.degree - 1;
    const unsigned int n_q      = quadrature.size();

    FullMatrix<double> cell_matrix(n_u, n_u), G(n_u, n_p), M(n_p, n_p), M_inv(n_p, n_p),
        H(n_p, n_p), B(n_p, n_p), GB(n_u, n_p), tmp(n_p, n_p);
    Vector<double> cell_internal(n_u), cell_scale(n_u), cell_rhs(n_u), b_J(n_p), b_p(n_p),
        J_coef(n_p), p_coef(n_p);
    std::vector<types::global_dof_index> local_dofs(n_u);
    std::vector<Tensor<2, dim>>          grad_u(n_q);
    std::vector<double>                  J(n_q), J_tilde(n_q), p(n_q);
    std::vector<Tensor<2, dim>>          F(n_q);
    std::vector<unsigned int>            component(n_u);
    for (unsigned int i = 0; i < n_u; ++i)
      component[i] = fe.system_to_component_index(i).first;
    std::vector<std::array<Tensor<1, dim>, dim>> A_grad(n_u);
    Vector<double>                               force_values(dim);

    const FEValuesExtractors::Vector displacement_field(0);

    AssemblyStatus status;
    status.min_J = std::numeric_limits<double>::max();
    status.max_J = -std::numeric_limits<double>::max();

    if (matrix)
      *matrix = 0;
    if (rhs)
      *rhs = 0;
    if (internal_force)
      *internal_force = 0;

    for (const auto &cell : dofs.active_cell_iterators())
      {
        fe_values.reinit(cell);
        fe_values[displacement_field].get_function_gradients(state, grad_u);
        for (unsigned int q = 0; q < n_q; ++q)
          {
            F[q] = grad_u[q];
            for (unsigned int d = 0; d < dim; ++d)
              F[q][d][d] += 1.0;
            J[q]         = determinant(F[q]);
            status.min_J = std::min(status.min_J, J[q]);
            status.max_J = std::max(status.max_J, J[q]);
            if (!(J[q] > 0.0))
              {
                status.admissible = false;
                return status;
              }
          }

        if (three_field)
          {
            // cell-wise L2 projections: J~ = Pi(det F), p = Pi(U'(J~))
            {
              const Point<dim> center = cell->center();
              const double     h      = cell->diameter();
              for (unsigned int q = 0; q < n_q; ++q)
                {
                  const Point<dim> x = fe_values.quadrature_point(q);
                  const double xi = (x[0] - center[0]) / h, eta = (x[1] - center[1]) / h;
                  unsigned int a = 0;
                  for (unsigned int total = 0; total <= p_degree; ++total)
                    for (unsigned int j = 0; j <= total; ++j)
                      N_p(a++, q) =
                          std::pow(xi, double(total - j)) * std::pow(eta, double(j));
                }
            }
            M   = 0;
            b_J = 0;
            for (unsigned int q = 0; q < n_q; ++q)
              for (unsigned int a = 0; a < n_p; ++a)
                {
                  const double Na = N_p(a, q) * fe_values.JxW(q);
                  b_J(a) += J[q] * Na;
                  for (unsigned int b = 0; b < n_p; ++b)
                    M(a, b) += Na * N_p(b, q);
                }
            M_inv.invert(M);
            M_inv.vmult(J_coef, b_J);
            b_p = 0;
            H   = 0;
            for (unsigned int q = 0; q < n_q; ++q)
              {
                J_tilde[q] = 0;
                for (unsigned int a = 0; a < n_p; ++a)
                  J_tilde[q] += J_coef(a) * N_p(a, q);
                if (!(J_tilde[q] > 0.0))
                  {
                    status.admissible = false;
                    return status;
                  }
                const double dU  = law.pressure(J_tilde[q]);
                const double d2U = law.pressure_derivative(J_tilde[q]);
                for (unsigned int a = 0; a < n_p; ++a)
                  {
                    const double Na = N_p(a, q) * fe_values.JxW(q);
                    b_p(a) += dU * Na;
                    for (unsigned int b = 0; b < n_p; ++b)
                      H(a, b) += d2U * Na * N_p(b, q);
                  }
              }
            M_inv.vmult(p_coef, b_p);
            for (unsigned int q = 0; q < n_q; ++q)
              {
                p[q] = 0;
                for (unsigned int a = 0; a < n_p; ++a)
                  p[q] += p_coef(a) * N_p(a, q);
              }
            G = 0;
          }

        cell_matrix   = 0;
        cell_internal = 0;
        cell_scale    = 0;
        cell_rhs      = 0;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            Tensor<2, dim> P;
            Tensor<4, dim> A;
            if (three_field)
              {
                law.isochoric_stress_and_tangent(F[q], P, A);
                NeoHookeanPlaneStrain::add_pressure_stress_and_tangent(F[q], p[q], P, A);
              }
            else
              law.stress_and_tangent(F[q], P, A);

            const double JxW = fe_values.JxW(q);
            status.energy += (three_field ? law.isochoric_energy(F[q]) +
                                                law.volumetric_energy(J_tilde[q])
                                          : law.energy(F[q])) *
                             JxW;
            Tensor<2, dim> JF_iT;
            if (three_field)
              JF_iT = J[q] * transpose(invert(F[q]));

            const double P_size = P.norm() + law.bulk_modulus();
            for (unsigned int i = 0; i < n_u; ++i)
              {
                const unsigned int    ci     = component[i];
                const Tensor<1, dim> &grad_i = fe_values.shape_grad(i, q);
                cell_internal(i) += (P[ci] * grad_i) * JxW;
                cell_scale(i) += P_size * grad_i.norm() * JxW;
                if (need_matrix)
                  {
                    for (unsigned int c = 0; c < dim; ++c)
                      for (unsigned int L = 0; L < dim; ++L)
                        {
                          double s = 0;
                          for (unsigned int Jd = 0; Jd < dim; ++Jd)
                            s += A[ci][Jd][c][L] * grad_i[Jd];
                          A_grad[i][c][L] = s * JxW;
                        }
                    if (three_field)
                      {
                        const double g = (JF_iT[ci] * grad_i) * JxW;
                        for (unsigned int a = 0; a < n_p; ++a)
                          G(i, a) += g * N_p(a, q);
                      }
                  }
              }
            if (need_matrix)
              for (unsigned int i = 0; i < n_u; ++i)
                for (unsigned int j = 0; j <= i; ++j)
                  cell_matrix(i, j) +=
                      A_grad[i][component[j]] * fe_values.shape_grad(j, q);

            if (load.body_force != nullptr)
              {
                load.body_force->vector_value(fe_values.quadrature_point(q),
                                              force_values);
                for (unsigned int i = 0; i < n_u; ++i)
                  cell_rhs(i) += load_factor * force_values(component[i]) *
                                 fe_values.shape_value(i, q) * JxW;
              }
          }
        if (need_matrix)
          {
            for (unsigned int i = 0; i < n_u; ++i)
              for (unsigned int j = i + 1; j < n_u; ++j)
                cell_matrix(i, j) = cell_matrix(j, i);
            if (three_field)
              {
                // K += G M^-1 H M^-1 G^T
                M_inv.mmult(tmp, H);
                tmp.mmult(B, M_inv);
                G.mmult(GB, B);
                GB.mTmult(cell_matrix, G, true);
              }
          }

        if (!load.tractions.empty())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const auto it = load.tractions.find(cell->face(f)->boundary_id());
                if (it == load.tractions.end())
                  continue;
                fe_face_values.reinit(cell, f);
                for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                  {
                    it->second->vector_value(fe_face_values.quadrature_point(q),
                                             force_values);
                    for (unsigned int i = 0; i < n_u; ++i)
                      cell_rhs(i) += load_factor * force_values(component[i]) *
                                     fe_face_values.shape_value(i, q) *
                                     fe_face_values.JxW(q);
                  }
              }

        cell->get_dof_indices(local_dofs);
        for (unsigned int i = 0; i < n_u; ++i)
          status.energy -= cell_rhs(i) * state(local_dofs[i]); // dead-load work
        cell_rhs -= cell_internal;
        status.force_scale += cell_scale.norm_sqr();
        if (internal_force)
          internal_force->add(local_dofs, cell_internal);
        if (matrix && rhs)
          constraints.distribute_local_to_global(
              cell_matrix, cell_rhs, local_dofs, *matrix, *rhs);
        else if (matrix)
          constraints.distribute_local_to_global(cell_matrix, local_dofs, *matrix);
        else if (rhs)
          constraints.distribute_local_to_global(cell_rhs, local_dofs, *rhs, cell_matrix);
      }
    if (matrix)
      matrix->compress(VectorOperation::add);
    status.force_scale = std::sqrt(status.force_scale);
    return status;
  }

  template <int dim>
  AssemblyStatus
  DeformableBody<dim>::jacobian_range(const Vector<double> &state) const
  {
    FEValues<dim>               fe_values(*mapping_q, fe, quadrature, update_gradients);
    std::vector<Tensor<2, dim>> grad_u(quadrature.size());
    AssemblyStatus              status;
    status.min_J = std::numeric_limits<double>::max();
    status.max_J = -std::numeric_limits<double>::max();
    for (const auto &cell : dofs.active_cell_iterators())
      {
        fe_values.reinit(cell);
        fe_values[FEValuesExtractors::Vector(0)].get_function_gradients(state, grad_u);
        for (const auto &g : grad_u)
          {
            Tensor<2, dim> F = g;
            for (unsigned int d = 0; d < dim; ++d)
              F[d][d] += 1.0;
            const double J = determinant(F);
            status.min_J   = std::min(status.min_J, J);
            status.max_J   = std::max(status.max_J, J);
          }
      }
    status.admissible = status.min_J > 0.0;
    return status;
  }

  template <int dim>
  double
  DeformableBody<dim>::current_volume(const Vector<double> &state) const
  {
    FEValues<dim> fe_values(
        *mapping_q, fe, quadrature, update_gradients | update_JxW_values);
    std::vector<Tensor<2, dim>> grad_u(quadrature.size());
    double                      volume = 0;
    for (const auto &cell : dofs.active_cell_iterators())
      {
        fe_values.reinit(cell);
        fe_values[FEValuesExtractors::Vector(0)].get_function_gradients(state, grad_u);
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            Tensor<2, dim> F = grad_u[q];
            for (unsigned int d = 0; d < dim; ++d)
              F[d][d] += 1.0;
            volume += determinant(F) * fe_values.JxW(q);
          }
      }
    return volume;
  }

  template <int dim>
  double
  DeformableBody<dim>::reference_volume() const
  {
    return current_volume(Vector<double>(dofs.n_dofs()));
  }

  template <int dim>
  void
  DeformableBody<dim>::write_vtu(const std::string    &filename,
                                 const Vector<double> &state) const
  {
    VolumetricStrain<dim> volumetric_strain;
    DataOut<dim>          data_out;
    data_out.attach_dof_handler(dofs);
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation(
        dim, DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(state,
                             std::vector<std::string>(dim, "displacement"),
                             DataOut<dim>::type_dof_data,
                             interpretation);
    data_out.add_data_vector(state, volumetric_strain);
    data_out.build_patches(
        *mapping_q, fe_parameters.degree, DataOut<dim>::curved_inner_cells);
    std::ofstream out(filename);
    data_out.write_vtu(out);
    if (!out)
      throw SolverFailure("cannot write '" + filename + "'");
  }

  template class DeformableBody<2>;
} // namespace softgrain
