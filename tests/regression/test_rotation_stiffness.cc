// The identity behind "Rotation load stiffness": the stored energy is frame invariant,
// so along the rigid rotation r = e_z x (x - c) of any deformed state the tangent gives
// r^T K r = f_int . (x - c) (negative in compression: a compressed body alone is
// unstable in rotation). The integrator adds -f_int . (x - c) on r to make it neutral;
// this checks the identity on the assembled tangent and internal force of a disk.
#include <softgrain/body/body_meshes.h>
#include <softgrain/body/deformable_body.h>

#include <deal.II/base/function.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace softgrain;

namespace
{
  /// A smooth non-affine deformation: compression in x, extension in y, bending.
  class Deformation : public Function<2>
  {
  public:
    Deformation()
        : Function<2>(2)
    {
    }
    double
    value(const Point<2> &X, const unsigned int c) const override
    {
      return c == 0 ? -0.12 * X[0] + 0.03 * X[0] * X[1]
                    : 0.04 * X[1] - 0.02 * X[0] * X[0];
    }
  };

  /// (x - c) (rotated by e_z x if @p rotate) with x = X + u(X), as a vector field
  class Arm : public Function<2>
  {
  public:
    Arm(const bool rotate, const Point<2> &c)
        : Function<2>(2)
        , rotate(rotate)
        , c(c)
    {
    }
    double
    value(const Point<2> &X, const unsigned int k) const override
    {
      const Deformation u;
      const double      x = X[0] + u.value(X, 0) - c[0], y = X[1] + u.value(X, 1) - c[1];
      if (!rotate)
        return k == 0 ? x : y;
      return k == 0 ? -y : x;
    }

  private:
    bool     rotate;
    Point<2> c;
  };
} // namespace

TEST(DeformableBody, RotationStiffnessEqualsTheVirialOfTheInternalForce)
{
  FiniteElementParameters parameters;
  parameters.formulation = Formulation::displacement;
  for (const unsigned int degree : {1u, 2u, 3u})
    {
      parameters.degree = degree;
      DeformableBody<2> body(parameters,
                             NeoHookeanPlaneStrain::from_young_poisson(1.0, 0.3));
      body_meshes::disk(body.triangulation(), Point<2>(0.1, -0.2), 0.5, 1);
      body.setup();
      Vector<double> u(body.n_dofs()), r(body.n_dofs()), arm(body.n_dofs()),
          f_int(body.n_dofs());
      VectorTools::interpolate(body.mapping(), body.dof_handler(), Deformation(), u);
      // about a point other than the centre: the identity holds for any c
      const Point<2> c(0.3, 0.1);
      VectorTools::interpolate(body.mapping(), body.dof_handler(), Arm(true, c), r);
      VectorTools::interpolate(body.mapping(), body.dof_handler(), Arm(false, c), arm);
      SparseMatrix<double>      K(body.sparsity_pattern());
      AffineConstraints<double> none;
      none.close();
      const auto status =
          body.assemble_serial(u, DeadLoad<2>(), 0.0, none, &K, nullptr, &f_int);
      ASSERT_TRUE(status.admissible);
      const double rKr    = K.matrix_norm_square(r);
      const double virial = f_int * arm;
      SCOPED_TRACE("degree " + std::to_string(degree));
      // compressed on average: the rotation is unstable by itself
      EXPECT_LT(rKr, 0);
      EXPECT_NEAR(rKr, virial, 1e-9 * std::abs(virial));
    }
}
