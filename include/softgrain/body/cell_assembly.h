#pragma once

#include <softgrain/material/neo_hookean_plane_strain.h>

#include <deal.II/base/tensor.h>
#include <deal.II/fe/fe.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <vector>

namespace softgrain
{
  using namespace dealii;

  /// grad u at a cell's @p n_q quadrature points from the values of @p state at the
  /// cell's @p n_u DoFs, with their shape gradients (i, q) and components: summed as
  /// FEValues sums them (shape function outside, zero values skipped), so the same
  /// bits as get_function_gradients(). Shared by the assembly and the body's
  /// measures (det F, areas, centroids).
  template <int dim>
  inline void
  sum_cell_gradients(const Vector<double>          &state,
                     const types::global_dof_index *dof_indices,
                     const unsigned int            *component,
                     const Tensor<1, dim>          *shape_gradients,
                     const unsigned int             n_u,
                     const unsigned int             n_q,
                     Tensor<2, dim>                *grad_u)
  {
    for (unsigned int q = 0; q < n_q; ++q)
      grad_u[q] = 0;
    for (unsigned int i = 0; i < n_u; ++i)
      {
        const double value = state(dof_indices[i]);
        if (value == 0.0)
          continue;
        const Tensor<1, dim> *grad_i = shape_gradients + i * n_q;
        for (unsigned int q = 0; q < n_q; ++q)
          grad_u[q][component[i]] += value * grad_i[q];
      }
  }

  /// What an assembly found: whether the state is admissible (J > 0 at every
  /// quadrature point and, for three-field, projected dilatation > 0) and the range of J.
  struct AssemblyStatus
  {
    bool admissible = true;
    /// why not admissible: "det F <= 0" or "J~ <= 0" (three-field dilatation)
    const char *inadmissible = "";
    double      min_J        = 1.0;
    double      max_J        = 1.0;
    /// sum over DoFs of (sum_q (|P| + kappa) |grad N| JxW)^2, square-rooted: the size
    /// of the terms whose cancellation forms the residual, for its round-off floor
    double force_scale = 0.0;
    /// displacement formulation: potential energy int psi dV - load_factor f_ext . u,
    /// whose negative gradient is the residual. Three-field: the Hu-Washizu functional
    /// int psi_iso + U(J~) + p (J - J~) dV - work, a saddle point, so not a merit.
    double energy = 0.0;
    /// whether @p energy may be used as a line-search merit (minimum at equilibrium)
    bool energy_is_merit = true;
    /// three-field: sum over cells of (mu |r_J|)^2 + |r_p|^2 with the cell residuals
    /// r_J = int N (J - J~) dV and r_p = int N (U'(J~) - p) dV (units of force);
    /// add to the squared displacement residual to judge convergence
    double cell_residual_sqr = 0.0;
  };

  /// One cell of a body's assembly, at the cell's quadrature points, from its
  /// reference data (the mesh never moves: JxW, shape gradients, DoF indices and the
  /// orthonormal pressure basis are computed once, by the body): the deformation
  /// gradient and det F; three-field, the projections J~ - 1 = Pi(det F - 1) and
  /// p = Pi(U'(J~)) with the cell residuals r_J = int N (J - J~), r_p = int N (U'(J~) -
  /// p) and H; the first Piola-Kirchhoff stress, the internal force, the tangent and G;
  /// then the static condensation of (dJ~, dp): K += G H G^T, f -= G (H r_J + r_p).
  /// The caller sequences the steps (loads come between stresses() and condense()) and
  /// distributes the results.
  template <int dim> class CellAssembly
  {
  public:
    CellAssembly(const FiniteElement<dim>    &fe,
                 const NeoHookeanPlaneStrain &law,
                 bool                         three_field,
                 unsigned int                 n_pressure_functions,
                 unsigned int                 n_quadrature_points);

    /// The cell's reference data: JxW (n_q), shape gradients (n_u x n_q), DoF indices
    /// (n_u), pressure basis (n_p x n_q).
    void
    reinit(const double                  *JxW,
           const Tensor<1, dim>          *shape_gradients,
           const types::global_dof_index *dof_indices,
           const double                  *pressure_basis);

    /// grad u, F and J from the displacement @p state; false where det F <= 0
    bool
    deformation(const Vector<double> &state, AssemblyStatus &status);
    /// three-field, from the cell's 2 n_p coefficients @p cell_fields (J~ - 1, then
    /// p): J~ and p at the quadrature points, the projections, H and the residuals;
    /// false where J~ <= 0
    bool
    volumetric_fields(const double *cell_fields, AssemblyStatus &status);
    /// cell_internal, the tangent (with @p need_matrix, symmetric) and G; with
    /// @p need_measures also cell_scale and the energy into @p status (the static
    /// solver's round-off floor and line search; the time integrator reads neither,
    /// and they cost a third of a residual); cell_matrix and cell_rhs are reset
    void
    stresses(bool need_matrix, bool need_measures, AssemblyStatus &status);
    /// three-field: K += G H G^T (with @p need_matrix), cell_rhs -= G (H r_J + r_p),
    /// and G, H, r_J, r_p into @p cache (cache_size() values)
    void
    condense(bool need_matrix, double *cache);
    std::size_t
    cache_size() const
    {
      return n_u * n_p + n_p * n_p + 2 * n_p;
    }

    const unsigned int        n_u, n_p, n_q;
    std::vector<unsigned int> component; ///< of each cell DoF
    /// the cell's results
    FullMatrix<double> cell_matrix;
    Vector<double>     cell_internal, cell_scale, cell_rhs;
    /// the cell's reference data (reinit())
    const double                  *JxW         = nullptr;
    const types::global_dof_index *dof_indices = nullptr;

  private:
    /// the pressure basis function @p a at quadrature point @p q
    double
    N_p(const unsigned int a, const unsigned int q) const
    {
      return pressure_basis[a * n_q + q];
    }

    const NeoHookeanPlaneStrain                 &law;
    const bool                                   three_field;
    const Tensor<1, dim>                        *shape_gradients = nullptr;
    const double                                *pressure_basis  = nullptr;
    const double                                *fields          = nullptr;
    FullMatrix<double>                           G, H, GB;
    Vector<double>                               b_J, b_p, r_J, r_p, Hr, condensed_force;
    std::vector<Tensor<2, dim>>                  grad_u, F;
    std::vector<double>                          J, J_minus_1, J_tilde, p;
    std::vector<std::array<Tensor<1, dim>, dim>> A_grad;
  };
} // namespace softgrain
