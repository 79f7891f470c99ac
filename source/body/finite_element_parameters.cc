#include <softgrain/body/finite_element_parameters.h>

namespace softgrain
{
  using namespace dealii;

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
} // namespace softgrain
