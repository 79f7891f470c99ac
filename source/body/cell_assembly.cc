#include <softgrain/body/cell_assembly.h>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  template <int dim>
  CellAssembly<dim>::CellAssembly(const FiniteElement<dim>    &fe,
                                  const NeoHookeanPlaneStrain &law_,
                                  const bool                   three_field_,
                                  const unsigned int           n_pressure_functions,
                                  const unsigned int           n_quadrature_points)
      : n_u(fe.n_dofs_per_cell())
      , n_p(n_pressure_functions)
      , n_q(n_quadrature_points)
      , component(n_u)
      , cell_matrix(n_u, n_u)
      , cell_internal(n_u)
      , cell_scale(n_u)
      , cell_rhs(n_u)
      , law(law_)
      , three_field(three_field_)
      , G(n_u, n_p)
      , H(n_p, n_p)
      , GB(n_u, n_p)
      , b_J(n_p)
      , b_p(n_p)
      , r_J(n_p)
      , r_p(n_p)
      , Hr(n_p)
      , condensed_force(n_u)
      , grad_u(n_q)
      , F(n_q)
      , J(n_q)
      , J_minus_1(n_q)
      , J_tilde(n_q)
      , p(n_q)
      , A_grad(n_u)
  {
    for (unsigned int i = 0; i < n_u; ++i)
      component[i] = fe.system_to_component_index(i).first;
  }

  template <int dim>
  void
  CellAssembly<dim>::reinit(const double                  *JxW_,
                            const Tensor<1, dim>          *shape_gradients_,
                            const types::global_dof_index *dof_indices_,
                            const double                  *pressure_basis_)
  {
    JxW             = JxW_;
    shape_gradients = shape_gradients_;
    dof_indices     = dof_indices_;
    pressure_basis  = pressure_basis_;
  }

  template <int dim>
  bool
  CellAssembly<dim>::deformation(const Vector<double> &state, AssemblyStatus &status)
  {
    // grad u at the quadrature points, summed as FEValues does (shape function
    // outside, zero values skipped): the same bits as get_function_gradients()
    sum_cell_gradients(
        state, dof_indices, component.data(), shape_gradients, n_u, n_q, grad_u.data());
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
            status.admissible   = false;
            status.inadmissible = "det F <= 0";
            return false;
          }
      }
    return true;
  }

  template <int dim>
  bool
  CellAssembly<dim>::volumetric_fields(const double *cell_fields, AssemblyStatus &status)
  {
    // cell-wise L2 projections: J~ - 1 = Pi(det F - 1), p = Pi(U'(J~)), in the cell's
    // orthonormal basis N_p of P_{k-1}
    b_J = 0;
    for (unsigned int q = 0; q < n_q; ++q)
      {
        // det(I + grad u) - 1 without the cancellation of det F - 1
        const Tensor<2, dim> &Du = grad_u[q];
        J_minus_1[q] = Du[0][0] + Du[1][1] + Du[0][0] * Du[1][1] - Du[0][1] * Du[1][0];
        for (unsigned int a = 0; a < n_p; ++a)
          b_J(a) += J_minus_1[q] * N_p(a, q) * JxW[q];
      }
    b_p = 0;
    H   = 0;
    for (unsigned int q = 0; q < n_q; ++q)
      {
        double J_tilde_minus_1 = 0;
        p[q]                   = 0;
        for (unsigned int a = 0; a < n_p; ++a)
          {
            J_tilde_minus_1 += cell_fields[a] * N_p(a, q);
            p[q] += cell_fields[n_p + a] * N_p(a, q);
          }
        J_tilde[q] = 1.0 + J_tilde_minus_1;
        if (!(J_tilde[q] > 0.0))
          {
            status.admissible   = false;
            status.inadmissible = "J~ <= 0";
            return false;
          }
        const double dU  = law.pressure(J_tilde[q]);
        const double d2U = law.pressure_derivative(J_tilde[q]);
        for (unsigned int a = 0; a < n_p; ++a)
          {
            const double Na = N_p(a, q) * JxW[q];
            b_p(a) += dU * Na;
            for (unsigned int b = 0; b < n_p; ++b)
              H(a, b) += d2U * Na * N_p(b, q);
          }
      }
    // cell residuals r_J = int N (J - J~), r_p = int N (U'(J~) - p)
    for (unsigned int a = 0; a < n_p; ++a)
      {
        r_J(a) = b_J(a) - cell_fields[a];
        r_p(a) = b_p(a) - cell_fields[n_p + a];
        status.cell_residual_sqr +=
            law.shear_modulus() * law.shear_modulus() * r_J(a) * r_J(a) + r_p(a) * r_p(a);
      }
    G = 0;
    return true;
  }

  template <int dim>
  void
  CellAssembly<dim>::stresses(const bool      need_matrix,
                              const bool      need_measures,
                              AssemblyStatus &status)
  {
    cell_matrix   = 0;
    cell_internal = 0;
    cell_scale    = 0;
    cell_rhs      = 0;
    for (unsigned int q = 0; q < n_q; ++q)
      {
        Tensor<2, dim> P;
        Tensor<4, dim> A;
        if (!need_matrix) // the same P without A
          {
            if (three_field)
              {
                P = law.isochoric_stress(F[q]);
                NeoHookeanPlaneStrain::add_pressure_stress(F[q], p[q], P);
              }
            else
              P = law.stress(F[q]);
          }
        else if (three_field)
          {
            law.isochoric_stress_and_tangent(F[q], P, A);
            NeoHookeanPlaneStrain::add_pressure_stress_and_tangent(F[q], p[q], P, A);
          }
        else
          law.stress_and_tangent(F[q], P, A);

        const double JxW_q = JxW[q];
        if (need_measures)
          status.energy += (three_field ? law.isochoric_energy(F[q]) +
                                              law.volumetric_energy(J_tilde[q]) +
                                              p[q] * (J_minus_1[q] + 1.0 - J_tilde[q])
                                        : law.energy(F[q])) *
                           JxW_q;
        Tensor<2, dim> JF_iT;
        if (three_field)
          JF_iT = J[q] * transpose(invert(F[q]));

        const double P_size = need_measures ? P.norm() + law.bulk_modulus() : 0.0;
        for (unsigned int i = 0; i < n_u; ++i)
          {
            const unsigned int    ci     = component[i];
            const Tensor<1, dim> &grad_i = shape_gradients[i * n_q + q];
            cell_internal(i) += (P[ci] * grad_i) * JxW_q;
            if (need_measures)
              cell_scale(i) += P_size * grad_i.norm() * JxW_q;
            if (need_matrix)
              {
                for (unsigned int c = 0; c < dim; ++c)
                  for (unsigned int L = 0; L < dim; ++L)
                    {
                      double s = 0;
                      for (unsigned int Jd = 0; Jd < dim; ++Jd)
                        s += A[ci][Jd][c][L] * grad_i[Jd];
                      A_grad[i][c][L] = s * JxW_q;
                    }
              }
            if (three_field)
              {
                const double g = (JF_iT[ci] * grad_i) * JxW_q;
                for (unsigned int a = 0; a < n_p; ++a)
                  G(i, a) += g * N_p(a, q);
              }
          }
        if (need_matrix)
          for (unsigned int i = 0; i < n_u; ++i)
            for (unsigned int j = 0; j <= i; ++j)
              cell_matrix(i, j) += A_grad[i][component[j]] * shape_gradients[j * n_q + q];
      }
    if (need_matrix)
      for (unsigned int i = 0; i < n_u; ++i)
        for (unsigned int j = i + 1; j < n_u; ++j)
          cell_matrix(i, j) = cell_matrix(j, i);
  }

  template <int dim>
  void
  CellAssembly<dim>::condense(const bool need_matrix, double *cache)
  {
    if (need_matrix)
      {
        // K += G H G^T (the pressure basis is orthonormal: M = I)
        G.mmult(GB, H);
        GB.mTmult(cell_matrix, G, true);
      }
    // condensed residual: f_ext - f_int - G (H r_J + r_p)
    H.vmult(Hr, r_J);
    Hr += r_p;
    G.vmult(condensed_force, Hr);
    cell_rhs -= condensed_force;
    // G, H, r_J, r_p for the recovery of the cell increments
    double *c = cache;
    for (unsigned int i = 0; i < n_u; ++i)
      for (unsigned int a = 0; a < n_p; ++a)
        *c++ = G(i, a);
    for (unsigned int a = 0; a < n_p; ++a)
      for (unsigned int b = 0; b < n_p; ++b)
        *c++ = H(a, b);
    for (unsigned int a = 0; a < n_p; ++a)
      *c++ = r_J(a);
    for (unsigned int a = 0; a < n_p; ++a)
      *c++ = r_p(a);
  }

  template class CellAssembly<2>;
} // namespace softgrain
