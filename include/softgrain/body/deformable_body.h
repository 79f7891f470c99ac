#pragma once

#include <softgrain/body/cell_assembly.h>
#include <softgrain/body/finite_element_parameters.h>
#include <softgrain/material/neo_hookean_plane_strain.h>

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace softgrain
{
  using namespace dealii;

  /// Dead loads on a body, scaled by a load factor: a body force per reference
  /// volume and tractions per reference boundary length on boundary ids.
  template <int dim> struct DeadLoad
  {
    const Function<dim>                                *body_force = nullptr;
    std::map<types::boundary_id, const Function<dim> *> tractions;
  };

  /// One hyperelastic body on its own Triangulation and DoFHandler (total Lagrangian,
  /// plane strain). The global unknown is the displacement only. In the three-field
  /// formulation the dilatation J~ and the pressure p are cell unknowns kept in the body
  /// (cell_fields()), as in step-44: Newton linearises all three equations
  ///   R_u = int (P_iso + p J F^-T) : grad N - f_ext,  r_J = int N (J - J~),
  ///   r_p = int N (U'(J~) - p),
  /// and condenses (dJ~, dp) per cell, so the global system is
  ///   (K_uu + G H G^T) du = -R_u - G (H r_J + r_p),
  /// followed by dJ~ = G^T du + r_J, dp = H dJ~ + r_p (cell_field_increment()). The
  /// constraint J~ = Pi(det F) is only met at convergence; eliminating it exactly
  /// instead turns the reduced problem into a penalty of stiffness kappa and Newton's
  /// basin shrinks like mu/kappa (Cook's membrane needed 20 step cuts at 1e6).
  /// The pressure/dilatation space is P_{k-1} in real coordinates (complete on curved
  /// cells, as FE_DGPNonparametric), orthonormalised per cell in the discrete L2
  /// product (so the cell mass matrix is the identity and never inverted).
  template <int dim> class DeformableBody
  {
  public:
    DeformableBody(const FiniteElementParameters &fe_parameters,
                   const NeoHookeanPlaneStrain   &material);
    ~DeformableBody();

    Triangulation<dim> &
    triangulation()
    {
      return tria;
    }
    const Triangulation<dim> &
    triangulation() const
    {
      return tria;
    }

    /// Distributes DoFs and allocates the tangent; call after the mesh is made.
    void
    setup();

    const DoFHandler<dim> &
    dof_handler() const
    {
      return dofs;
    }
    const Mapping<dim> &
    mapping() const
    {
      return *mapping_q;
    }
    const FiniteElement<dim> &
    finite_element() const
    {
      return fe;
    }
    const NeoHookeanPlaneStrain &
    material() const
    {
      return law;
    }
    const FiniteElementParameters &
    parameters() const
    {
      return fe_parameters;
    }

    /// The hanging-node constraints of the mesh (Dirichlet data is added by solvers).
    const AffineConstraints<double> &
    hanging_node_constraints() const
    {
      return hanging_nodes;
    }

    /// The sparsity of the displacement system (for solvers that build matrices).
    TrilinosWrappers::SparseMatrix &
    tangent_matrix()
    {
      return tangent;
    }

    Vector<double> &
    displacement()
    {
      return u;
    }
    const Vector<double> &
    displacement() const
    {
      return u;
    }

    /// Assembles, at displacement @p state and load factor @p load_factor:
    /// - @p internal_force (if given): f_int = int P : grad N, raw (constrained DoFs
    ///   keep their reaction);
    /// - @p rhs (if given): load_factor f_ext - f_int distributed with @p constraints,
    ///   whose inhomogeneities are the wanted increments of constrained DoFs;
    /// - @p matrix (if given): the tangent, distributed with @p constraints.
    /// Nothing is written if the state is not admissible.
    AssemblyStatus
    assemble(const Vector<double>            &state,
             const DeadLoad<dim>             &load,
             double                           load_factor,
             const AffineConstraints<double> &constraints,
             TrilinosWrappers::SparseMatrix  *matrix,
             Vector<double>                  *rhs,
             Vector<double>                  *internal_force) const;

    /// The same into a serial deal.II matrix with sparsity_pattern(): no MPI, no
    /// Trilinos, so bodies can be assembled concurrently on several threads. Without
    /// @p measures the status has no energy and no force_scale (zero), which only
    /// the static solver reads; the rest is the same to the bit.
    AssemblyStatus
    assemble_serial(const Vector<double>            &state,
                    const DeadLoad<dim>             &load,
                    double                           load_factor,
                    const AffineConstraints<double> &constraints,
                    SparseMatrix<double>            *matrix,
                    Vector<double>                  *rhs,
                    Vector<double>                  *internal_force,
                    bool                             measures = true) const;

    /// The sparsity of the displacement system as a serial pattern.
    const SparsityPattern &
    sparsity_pattern() const
    {
      return serial_pattern;
    }

    /// Three-field: per active cell, the coefficients of J~ - 1 and then of p in the
    /// cell's orthonormal P_{k-1} basis (empty for the displacement formulation).
    /// Part of the state: save and restore it together with displacement().
    Vector<double> &
    cell_fields()
    {
      return cell_state;
    }
    const Vector<double> &
    cell_fields() const
    {
      return cell_state;
    }

    /// Three-field: the increment of cell_fields() that goes with the displacement
    /// increment @p du of a Newton step, from the cell matrices of the last assemble().
    /// Empty for the displacement formulation.
    Vector<double>
    cell_field_increment(const Vector<double> &du) const;

    /// Consistent mass matrix rho int N . N dX (reference configuration), with the
    /// sparsity of tangent_matrix() so that the two can be added.
    void
    assemble_mass_matrix(double density, TrilinosWrappers::SparseMatrix &mass) const;
    void
    assemble_mass_matrix(double density, SparseMatrix<double> &mass) const;

    /// A support point of the boundary: its reference position and its two DoFs.
    struct BoundaryNode
    {
      Point<dim>                               reference_position;
      std::array<types::global_dof_index, dim> dofs;
    };

    /// All boundary support points (vertices and, for k >= 2, face nodes): the contact
    /// candidates of the body, sorted by angle around the body's centre.
    std::vector<BoundaryNode>
    boundary_nodes() const;

    /// Range of det F over the quadrature points (false if some J <= 0).
    AssemblyStatus
    jacobian_range(const Vector<double> &state) const;

    /// Current area/volume: int det F dX.
    double
    current_volume(const Vector<double> &state) const;
    /// The smallest det F over the quadrature points at displacement @p state (no
    /// assembly: a step that was not assembled at its end state is checked with it).
    double
    min_jacobian(const Vector<double> &state) const;

    /// Current centroid: int x det F dX / int det F dX.
    Point<dim>
    current_centroid(const Vector<double> &state) const;

    /// Per active cell, its deformed outline (the images of 2 points per edge, corners
    /// first, counter-clockwise) and its volumetric strain (current / reference area -
    /// 1): what a plot of the deformed body coloured by J - 1 needs.
    struct CellOutline
    {
      std::vector<Point<dim>> points;
      double                  J_minus_1 = 0;
    };
    std::vector<CellOutline>
    cell_outlines(const Vector<double> &state) const;

    /// Reference area/volume.
    double
    reference_volume() const;

    /// Writes VTU of displacement, J - 1 and the pressure-like field.
    void
    write_vtu(const std::string &filename, const Vector<double> &state) const;

    std::size_t
    n_dofs() const
    {
      return dofs.n_dofs();
    }

  private:
    template <typename MatrixType>
    AssemblyStatus
    assemble_system(const Vector<double>            &state,
                    const DeadLoad<dim>             &load,
                    double                           load_factor,
                    const AffineConstraints<double> &constraints,
                    MatrixType                      *matrix,
                    Vector<double>                  *rhs,
                    Vector<double>                  *internal_force,
                    bool                             measures) const;
    template <typename MatrixType>
    void
    assemble_mass(double density, MatrixType &mass) const;

    FiniteElementParameters        fe_parameters;
    NeoHookeanPlaneStrain          law;
    Triangulation<dim>             tria;
    FESystem<dim>                  fe;
    unsigned int                   n_pressure_functions; ///< dim of P_{k-1}
    std::unique_ptr<MappingQ<dim>> mapping_q;
    QGauss<dim>                    quadrature;
    QGauss<dim - 1>                face_quadrature;
    DoFHandler<dim>                dofs;
    AffineConstraints<double>      hanging_nodes;
    TrilinosWrappers::SparseMatrix tangent;
    SparsityPattern                serial_pattern;
    Vector<double>                 u;
    Vector<double>                 cell_state;
    /// Reference-configuration data of every cell, built by setup(): the mesh never
    /// moves (the state is the displacement from it), so the assembly reads these
    /// instead of re-evaluating the mapping (a spherical manifold) and
    /// re-orthonormalising the pressure basis on every call
    struct ReferenceCells
    {
      unsigned int                         n_q = 0;
      std::vector<unsigned int>            component;      ///< (i): its nonzero one
      std::vector<double>                  JxW;            ///< (cell, q)
      std::vector<Point<dim>>              points;         ///< (cell, q)
      std::vector<double>                  shape_values;   ///< (cell, i, q)
      std::vector<Tensor<1, dim>>          shape_grads;    ///< (cell, i, q)
      std::vector<double>                  pressure_basis; ///< (cell, a, q): N_p
      std::vector<types::global_dof_index> dof_indices;    ///< (cell, i)
    };
    ReferenceCells reference_cells;
    void
    build_reference_cells();
    /// Calls visit(det F, JxW, x) at every quadrature point of displacement @p state,
    /// x the current position with @p with_values, else the reference one.
    template <typename Visitor>
    void
    visit_quadrature_points(const Vector<double> &state,
                            bool                  with_values,
                            Visitor             &&visit) const;

    /// per cell, from the last assemble(): G (n_u x n_p), H (n_p x n_p),
    /// r_J, r_p; the Newton step's cell increments are recovered from them
    mutable std::vector<double> condensation_cache;
    mutable bool                condensation_cache_valid = false;
  };
} // namespace softgrain
