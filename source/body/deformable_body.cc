#include <softgrain/base/exceptions.h>
#include <softgrain/body/deformable_body.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

namespace softgrain
{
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
    serial_pattern.copy_from(dsp);
    u.reinit(dofs.n_dofs());
    // J~ = 1 and p = 0: consistent with u = 0
    cell_state.reinit(tria.n_active_cells() * 2 * n_pressure_functions);
    condensation_cache.clear();
    condensation_cache_valid = false;
    build_reference_cells();
  }

  template <int dim>
  void
  DeformableBody<dim>::build_reference_cells()
  {
    FEValues<dim>      fe_values(*mapping_q,
                            fe,
                            quadrature,
                            update_values | update_gradients | update_JxW_values |
                                update_quadrature_points);
    const unsigned int n_u = fe.n_dofs_per_cell(), n_q = quadrature.size();
    const unsigned int n_p = n_pressure_functions, n_cells = tria.n_active_cells();
    const unsigned int p_degree = fe_parameters.degree - 1;
    ReferenceCells    &cache    = reference_cells;
    cache.n_q                   = n_q;
    cache.component.resize(n_u);
    for (unsigned int i = 0; i < n_u; ++i)
      cache.component[i] = fe.system_to_component_index(i).first;
    cache.JxW.resize(std::size_t(n_cells) * n_q);
    cache.points.resize(std::size_t(n_cells) * n_q);
    cache.shape_values.resize(std::size_t(n_cells) * n_u * n_q);
    cache.shape_grads.resize(std::size_t(n_cells) * n_u * n_q);
    cache.pressure_basis.resize(std::size_t(n_cells) * n_p * n_q);
    cache.dof_indices.resize(std::size_t(n_cells) * n_u);
    std::vector<types::global_dof_index> local_dofs(n_u);
    for (const auto &cell : dofs.active_cell_iterators())
      {
        fe_values.reinit(cell);
        const std::size_t c = cell->active_cell_index();
        for (unsigned int q = 0; q < n_q; ++q)
          {
            cache.JxW[c * n_q + q]    = fe_values.JxW(q);
            cache.points[c * n_q + q] = fe_values.quadrature_point(q);
          }
        for (unsigned int i = 0; i < n_u; ++i)
          for (unsigned int q = 0; q < n_q; ++q)
            {
              cache.shape_values[(c * n_u + i) * n_q + q] =
                  fe_values.shape_value_component(i, q, cache.component[i]);
              cache.shape_grads[(c * n_u + i) * n_q + q] = fe_values.shape_grad(i, q);
            }
        cell->get_dof_indices(local_dofs);
        std::copy(
            local_dofs.begin(), local_dofs.end(), cache.dof_indices.begin() + c * n_u);
        if (n_p == 0)
          continue;
        // pressure shape values N_p(a, q): monomials xi^i eta^j, i + j <= k - 1, in a
        // basis of P_{k-1} orthonormalised (modified Gram-Schmidt, twice) in the
        // discrete L2 product of this cell, so no mass matrix is inverted: on
        // distorted cells the monomial mass matrix has condition numbers that turned
        // round-off into a residual floor above the Newton tolerance.
        double          *N_p    = cache.pressure_basis.data() + c * n_p * n_q;
        const Point<dim> center = cell->center();
        const double     h      = cell->diameter();
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const Point<dim> x  = fe_values.quadrature_point(q);
            const double     xi = (x[0] - center[0]) / h, eta = (x[1] - center[1]) / h;
            unsigned int     a = 0;
            for (unsigned int total = 0; total <= p_degree; ++total)
              for (unsigned int j = 0; j <= total; ++j)
                N_p[(a++) * n_q + q] =
                    std::pow(xi, double(total - j)) * std::pow(eta, double(j));
          }
        for (unsigned int a = 0; a < n_p; ++a)
          for (unsigned int pass = 0; pass < 2; ++pass)
            {
              for (unsigned int b = 0; b < a; ++b)
                {
                  double projection = 0;
                  for (unsigned int q = 0; q < n_q; ++q)
                    projection += N_p[a * n_q + q] * N_p[b * n_q + q] * fe_values.JxW(q);
                  for (unsigned int q = 0; q < n_q; ++q)
                    N_p[a * n_q + q] -= projection * N_p[b * n_q + q];
                }
              double norm_sqr = 0;
              for (unsigned int q = 0; q < n_q; ++q)
                norm_sqr += N_p[a * n_q + q] * N_p[a * n_q + q] * fe_values.JxW(q);
              const double inverse_norm = 1.0 / std::sqrt(norm_sqr);
              for (unsigned int q = 0; q < n_q; ++q)
                N_p[a * n_q + q] *= inverse_norm;
            }
      }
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
    return assemble_system(
        state, load, load_factor, constraints, matrix, rhs, internal_force, true);
  }

  template <int dim>
  AssemblyStatus
  DeformableBody<dim>::assemble_serial(const Vector<double>            &state,
                                       const DeadLoad<dim>             &load,
                                       const double                     load_factor,
                                       const AffineConstraints<double> &constraints,
                                       SparseMatrix<double>            *matrix,
                                       Vector<double>                  *rhs,
                                       Vector<double>                  *internal_force,
                                       const bool                       measures) const
  {
    return assemble_system(
        state, load, load_factor, constraints, matrix, rhs, internal_force, measures);
  }

  template <int dim>
  template <typename MatrixType>
  AssemblyStatus
  DeformableBody<dim>::assemble_system(const Vector<double>            &state,
                                       const DeadLoad<dim>             &load,
                                       const double                     load_factor,
                                       const AffineConstraints<double> &constraints,
                                       MatrixType                      *matrix,
                                       Vector<double>                  *rhs,
                                       Vector<double>                  *internal_force,
                                       const bool                       measures) const
  {
    const bool three_field = fe_parameters.formulation == Formulation::three_field;
    const bool need_matrix =
        matrix != nullptr || (rhs != nullptr && constraints.has_inhomogeneities());
    Assert(reference_cells.JxW.size() ==
               std::size_t(tria.n_active_cells()) * quadrature.size(),
           ExcMessage("assemble() before setup()"));
    CellAssembly<dim>  c(fe, law, three_field, n_pressure_functions, quadrature.size());
    const unsigned int n_u = c.n_u, n_p = c.n_p, n_q = c.n_q;
    // only loads need the mapped quadrature points and the shape values: these objects
    // are built only for them (their construction cost as much as a small body's
    // assembly)
    std::optional<FEValues<dim>> load_values;
    if (load.body_force != nullptr)
      load_values.emplace(
          *mapping_q, fe, quadrature, update_values | update_quadrature_points);
    std::optional<FEFaceValues<dim>> load_face_values;
    if (!load.tractions.empty())
      load_face_values.emplace(*mapping_q,
                               fe,
                               face_quadrature,
                               update_values | update_JxW_values |
                                   update_quadrature_points);
    Vector<double>                       force_values(dim);
    std::vector<types::global_dof_index> local_dofs(n_u);
    const bool                           unconstrained = constraints.n_constraints() == 0;
    if (three_field &&
        condensation_cache.size() != tria.n_active_cells() * c.cache_size())
      condensation_cache.resize(tria.n_active_cells() * c.cache_size());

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
        const std::size_t cell_index = cell->active_cell_index();
        c.reinit(reference_cells.JxW.data() + cell_index * n_q,
                 reference_cells.shape_grads.data() + cell_index * n_u * n_q,
                 reference_cells.dof_indices.data() + cell_index * n_u,
                 reference_cells.pressure_basis.data() + cell_index * n_p * n_q);
        if (!c.deformation(state, status))
          return status;
        if (three_field &&
            !c.volumetric_fields(cell_state.begin() + cell_index * 2 * n_p, status))
          return status;
        c.stresses(need_matrix, measures, status);
        if (load.body_force != nullptr)
          {
            load_values->reinit(cell);
            for (unsigned int q = 0; q < n_q; ++q)
              {
                load.body_force->vector_value(load_values->quadrature_point(q),
                                              force_values);
                for (unsigned int i = 0; i < n_u; ++i)
                  c.cell_rhs(i) += load_factor * force_values(c.component[i]) *
                                   load_values->shape_value(i, q) * c.JxW[q];
              }
          }
        if (three_field)
          c.condense(need_matrix,
                     condensation_cache.data() + cell_index * c.cache_size());
        if (!load.tractions.empty())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const auto it = load.tractions.find(cell->face(f)->boundary_id());
                if (it == load.tractions.end())
                  continue;
                load_face_values->reinit(cell, f);
                for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                  {
                    it->second->vector_value(load_face_values->quadrature_point(q),
                                             force_values);
                    for (unsigned int i = 0; i < n_u; ++i)
                      c.cell_rhs(i) += load_factor * force_values(c.component[i]) *
                                       load_face_values->shape_value(i, q) *
                                       load_face_values->JxW(q);
                  }
              }

        std::copy(c.dof_indices, c.dof_indices + n_u, local_dofs.begin());
        if (measures)
          {
            for (unsigned int i = 0; i < n_u; ++i)
              status.energy -= c.cell_rhs(i) * state(local_dofs[i]); // dead-load work
            status.force_scale += c.cell_scale.norm_sqr();
          }
        c.cell_rhs -= c.cell_internal;
        if (internal_force)
          internal_force->add(local_dofs, c.cell_internal);
        if (unconstrained)
          {
            // the same sums entry by entry, without the constraints' row lookups
            // (3-6 % of a compression step at N_p = 1500)
            if (matrix)
              matrix->add(local_dofs, c.cell_matrix, false);
            if (rhs)
              rhs->add(local_dofs, c.cell_rhs);
          }
        else if (matrix && rhs)
          constraints.distribute_local_to_global(
              c.cell_matrix, c.cell_rhs, local_dofs, *matrix, *rhs);
        else if (matrix)
          constraints.distribute_local_to_global(c.cell_matrix, local_dofs, *matrix);
        else if (rhs)
          constraints.distribute_local_to_global(
              c.cell_rhs, local_dofs, *rhs, c.cell_matrix);
      }
    if (matrix)
      matrix->compress(VectorOperation::add);
    status.force_scale       = std::sqrt(status.force_scale);
    status.energy_is_merit   = !three_field;
    condensation_cache_valid = three_field;
    return status;
  }

  template <int dim>
  Vector<double>
  DeformableBody<dim>::cell_field_increment(const Vector<double> &du) const
  {
    Vector<double> increment(cell_state.size());
    if (cell_state.size() == 0)
      return increment;
    Assert(condensation_cache_valid,
           ExcMessage("cell_field_increment() needs a preceding three-field assemble()"));
    const unsigned int  n_u = fe.n_dofs_per_cell(), n_p = n_pressure_functions;
    const std::size_t   block = n_u * n_p + n_p * n_p + 2 * n_p;
    Vector<double>      du_cell(n_u);
    std::vector<double> dJ(n_p);
    for (const auto &cell : dofs.active_cell_iterators())
      {
        cell->get_dof_values(du, du_cell);
        const unsigned int c      = cell->active_cell_index();
        const double      *G      = condensation_cache.data() + c * block;
        const double      *H      = G + n_u * n_p;
        const double      *r_J    = H + n_p * n_p;
        const double      *r_p    = r_J + n_p;
        const std::size_t  offset = c * 2 * n_p;
        // dJ~ = G^T du + r_J, dp = H dJ~ + r_p
        for (unsigned int a = 0; a < n_p; ++a)
          {
            double s = r_J[a];
            for (unsigned int i = 0; i < n_u; ++i)
              s += G[i * n_p + a] * du_cell(i);
            dJ[a]                 = s;
            increment(offset + a) = s;
          }
        for (unsigned int a = 0; a < n_p; ++a)
          {
            double s = r_p[a];
            for (unsigned int b = 0; b < n_p; ++b)
              s += H[a * n_p + b] * dJ[b];
            increment(offset + n_p + a) = s;
          }
      }
    return increment;
  }

  template <int dim>
  template <typename Visitor>
  void
  DeformableBody<dim>::visit_quadrature_points(const Vector<double> &state,
                                               const bool            with_values,
                                               Visitor             &&visit) const
  {
    // grad u (and u) at the quadrature points from the reference cells, summed as
    // FEValues sums them (shape function outside, zero values skipped): the same bits
    // as get_function_gradients/values() without building FEValues and the mapping
    // (at N_p = 1500 that construction, per body and call, was 40 % of level 1)
    const ReferenceCells       &cache = reference_cells;
    const unsigned int          n_q = cache.n_q, n_u = cache.component.size();
    std::vector<Tensor<2, dim>> grad_u(n_q);
    std::vector<Tensor<1, dim>> u_q(with_values ? n_q : 0);
    for (std::size_t c = 0; c < tria.n_active_cells(); ++c)
      {
        const types::global_dof_index *dof_indices = cache.dof_indices.data() + c * n_u;
        sum_cell_gradients(state,
                           dof_indices,
                           cache.component.data(),
                           cache.shape_grads.data() + c * n_u * n_q,
                           n_u,
                           n_q,
                           grad_u.data());
        if (with_values)
          {
            for (auto &value : u_q)
              value = 0;
            for (unsigned int i = 0; i < n_u; ++i)
              {
                const double value = state(dof_indices[i]);
                if (value == 0.0)
                  continue;
                const double *value_i = cache.shape_values.data() + (c * n_u + i) * n_q;
                for (unsigned int q = 0; q < n_q; ++q)
                  u_q[q][cache.component[i]] += value * value_i[q];
              }
          }
        for (unsigned int q = 0; q < n_q; ++q)
          {
            Tensor<2, dim> F = grad_u[q];
            for (unsigned int d = 0; d < dim; ++d)
              F[d][d] += 1.0;
            const Point<dim> &X = cache.points[c * n_q + q];
            visit(determinant(F),
                  cache.JxW[c * n_q + q],
                  with_values ? Point<dim>(X + u_q[q]) : X);
          }
      }
  }

  template <int dim>
  AssemblyStatus
  DeformableBody<dim>::jacobian_range(const Vector<double> &state) const
  {
    AssemblyStatus status;
    status.min_J = std::numeric_limits<double>::max();
    status.max_J = -std::numeric_limits<double>::max();
    visit_quadrature_points(
        state, false, [&](const double J, double, const Point<dim> &) {
          status.min_J = std::min(status.min_J, J);
          status.max_J = std::max(status.max_J, J);
        });
    status.admissible = status.min_J > 0.0;
    if (!status.admissible)
      status.inadmissible = "det F <= 0";
    return status;
  }

  template <int dim>
  double
  DeformableBody<dim>::current_volume(const Vector<double> &state) const
  {
    double volume = 0;
    visit_quadrature_points(
        state, false, [&](const double J, const double JxW, const Point<dim> &) {
          volume += J * JxW;
        });
    return volume;
  }

  template <int dim>
  double
  DeformableBody<dim>::min_jacobian(const Vector<double> &state) const
  {
    return jacobian_range(state).min_J;
  }

  template <int dim>
  Point<dim>
  DeformableBody<dim>::current_centroid(const Vector<double> &state) const
  {
    double         volume = 0;
    Tensor<1, dim> moment;
    visit_quadrature_points(
        state, true, [&](const double J, const double JxW, const Point<dim> &x) {
          const double dv = J * JxW;
          volume += dv;
          moment += x * dv;
        });
    return Point<dim>(moment / volume);
  }

  template <int dim>
  std::vector<typename DeformableBody<dim>::CellOutline>
  DeformableBody<dim>::cell_outlines(const Vector<double> &state) const
  {
    static_assert(dim == 2, "outlines are drawn in 2D");
    // 8 points around the unit cell, counter-clockwise, and the quadrature for J
    const std::vector<Point<dim>> around = {Point<dim>(0, 0),
                                            Point<dim>(0.5, 0),
                                            Point<dim>(1, 0),
                                            Point<dim>(1, 0.5),
                                            Point<dim>(1, 1),
                                            Point<dim>(0.5, 1),
                                            Point<dim>(0, 1),
                                            Point<dim>(0, 0.5)};
    FEValues<dim>                 outline_values(*mapping_q,
                                 fe,
                                 Quadrature<dim>(around),
                                 update_values | update_quadrature_points);
    FEValues<dim>                 fe_values(
        *mapping_q, fe, quadrature, update_gradients | update_JxW_values);
    std::vector<Tensor<1, dim>> u_q(around.size());
    std::vector<Tensor<2, dim>> grad_u(quadrature.size());
    std::vector<CellOutline>    outlines;
    for (const auto &cell : dofs.active_cell_iterators())
      {
        CellOutline outline;
        outline_values.reinit(cell);
        outline_values[FEValuesExtractors::Vector(0)].get_function_values(state, u_q);
        for (unsigned int q = 0; q < around.size(); ++q)
          outline.points.push_back(outline_values.quadrature_point(q) + u_q[q]);
        fe_values.reinit(cell);
        fe_values[FEValuesExtractors::Vector(0)].get_function_gradients(state, grad_u);
        double current = 0, reference = 0;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          {
            Tensor<2, dim> F = grad_u[q];
            for (unsigned int d = 0; d < dim; ++d)
              F[d][d] += 1.0;
            current += determinant(F) * fe_values.JxW(q);
            reference += fe_values.JxW(q);
          }
        outline.J_minus_1 = current / reference - 1;
        outlines.push_back(outline);
      }
    return outlines;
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

  template <int dim>
  void
  DeformableBody<dim>::assemble_mass_matrix(const double                    density,
                                            TrilinosWrappers::SparseMatrix &mass) const
  {
    mass.reinit(tangent);
    assemble_mass(density, mass);
  }

  template <int dim>
  void
  DeformableBody<dim>::assemble_mass_matrix(const double          density,
                                            SparseMatrix<double> &mass) const
  {
    mass.reinit(serial_pattern);
    assemble_mass(density, mass);
  }

  template <int dim>
  template <typename MatrixType>
  void
  DeformableBody<dim>::assemble_mass(const double density, MatrixType &mass) const
  {
    mass = 0;
    FEValues<dim> fe_values(
        *mapping_q, fe, quadrature, update_values | update_JxW_values);
    const unsigned int                   n_u = fe.n_dofs_per_cell();
    FullMatrix<double>                   cell_mass(n_u, n_u);
    std::vector<types::global_dof_index> local_dofs(n_u);
    for (const auto &cell : dofs.active_cell_iterators())
      {
        fe_values.reinit(cell);
        cell_mass = 0;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          for (unsigned int i = 0; i < n_u; ++i)
            {
              const unsigned int ci = fe.system_to_component_index(i).first;
              for (unsigned int j = 0; j < n_u; ++j)
                if (fe.system_to_component_index(j).first == ci)
                  cell_mass(i, j) += density * fe_values.shape_value(i, q) *
                                     fe_values.shape_value(j, q) * fe_values.JxW(q);
            }
        cell->get_dof_indices(local_dofs);
        hanging_nodes.distribute_local_to_global(cell_mass, local_dofs, mass);
      }
    mass.compress(VectorOperation::add);
  }

  template <int dim>
  std::vector<typename DeformableBody<dim>::BoundaryNode>
  DeformableBody<dim>::boundary_nodes() const
  {
    std::map<types::global_dof_index, Point<dim>> support;
    DoFTools::map_dofs_to_support_points(*mapping_q, dofs, support);
    const IndexSet boundary = DoFTools::extract_boundary_dofs(dofs);
    // pair the x and y DoFs of each boundary support point
    std::map<std::pair<long, long>, BoundaryNode> by_position;
    Point<dim>                                    centre;
    for (const auto &vertex : tria.get_vertices())
      centre += vertex / double(tria.n_vertices());
    const double scale = GridTools::diameter(tria);
    // component of each DoF: from the cells (a DoF's component is fixed by the FESystem)
    std::vector<unsigned int>            component(dofs.n_dofs());
    std::vector<types::global_dof_index> local_dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      {
        cell->get_dof_indices(local_dofs);
        for (unsigned int i = 0; i < local_dofs.size(); ++i)
          component[local_dofs[i]] = fe.system_to_component_index(i).first;
      }
    for (const auto dof : boundary)
      {
        if (hanging_nodes.is_constrained(dof))
          continue;
        const Point<dim> &x       = support.at(dof);
        const auto        key     = std::make_pair(std::lround(x[0] / scale * 1e9),
                                        std::lround(x[1] / scale * 1e9));
        BoundaryNode     &node    = by_position[key];
        node.reference_position   = x;
        node.dofs[component[dof]] = dof;
      }
    std::vector<BoundaryNode> nodes;
    for (const auto &entry : by_position)
      nodes.push_back(entry.second);
    std::sort(
        nodes.begin(), nodes.end(), [&](const BoundaryNode &a, const BoundaryNode &b) {
          const Tensor<1, dim> da = a.reference_position - centre,
                               db = b.reference_position - centre;
          return std::atan2(da[1], da[0]) < std::atan2(db[1], db[0]);
        });
    return nodes;
  }

  template class DeformableBody<2>;
} // namespace softgrain
