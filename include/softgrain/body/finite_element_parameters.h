#pragma once

#include <deal.II/base/parameter_handler.h>

namespace softgrain
{
  using dealii::ParameterHandler;

  enum class Formulation
  {
    /// u-p-J, Q_k x DGP_{k-1} x DGP_{k-1}, pressure and dilatation condensed per cell
    three_field,
    /// pure displacement Q_k (locks when nearly incompressible)
    displacement
  };

  /// Discretisation of one body (prm subsection "Finite element").
  struct FiniteElementParameters
  {
    Formulation  formulation      = Formulation::three_field;
    unsigned int degree           = 2;
    unsigned int mapping_degree   = 0; ///< 0: same as the element degree
    unsigned int extra_quadrature = 0; ///< Gauss points per direction beyond k+1

    static void
    declare(ParameterHandler &prm);
    void
    parse(ParameterHandler &prm);

    unsigned int
    effective_mapping_degree() const
    {
      return mapping_degree == 0 ? degree : mapping_degree;
    }
  };
} // namespace softgrain
