#include <softgrain/base/exceptions.h>
#include <softgrain/body/body_meshes.h>
#include <softgrain/scene/annulus_problem.h>

#include <deal.II/base/function_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>

namespace softgrain
{
  namespace
  {
    /// u = (lambda_a - 1) X on the inner circle.
    class RadialStretch : public Function<2>
    {
    public:
      explicit RadialStretch(const double lambda)
          : Function<2>(2)
          , lambda(lambda)
      {
      }
      double
      value(const Point<2> &p, const unsigned int c) const override
      {
        return (lambda - 1.0) * p[c];
      }

    private:
      double lambda;
    };

    /// Incompressible exact field u = (r(R)/R - 1) X, r^2 = R^2 + a^2 - A^2.
    class AnnulusExact : public Function<2>
    {
    public:
      AnnulusExact(const double A, const double a)
          : Function<2>(2)
          , shift(a * a - A * A)
      {
      }
      double
      value(const Point<2> &p, const unsigned int c) const override
      {
        const double R2 = p.norm_square();
        return (std::sqrt((R2 + shift) / R2) - 1.0) * p[c];
      }
      Tensor<1, 2>
      gradient(const Point<2> &p, const unsigned int c) const override
      {
        // u_c = (s - 1) X_c with s = sqrt(1 + shift / R^2)
        const double R2 = p.norm_square();
        const double s  = std::sqrt(1.0 + shift / R2);
        const double ds = -shift / (s * R2 * R2); // ds/dX_j = ds * X_j
        Tensor<1, 2> g;
        for (unsigned int j = 0; j < 2; ++j)
          g[j] = (c == j ? s - 1.0 : 0.0) + ds * p[j] * p[c];
        return g;
      }

    private:
      double shift;
    };

    /// X / |X|: a radial unit field for the virtual-work reaction.
    class RadialUnit : public Function<2>
    {
    public:
      RadialUnit()
          : Function<2>(2)
      {
      }
      double
      value(const Point<2> &p, const unsigned int c) const override
      {
        return p[c] / p.norm();
      }
    };
  } // namespace

  void
  AnnulusProblem::Parameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Annulus");
    prm.declare_entry("Inner radius",
                      "1",
                      Patterns::Double(1e-6, 1e6),
                      "Reference inner radius A [length].");
    prm.declare_entry("Outer radius",
                      "2",
                      Patterns::Double(1e-6, 1e6),
                      "Reference outer radius B [length], B > A.");
    prm.declare_entry("Inner stretch",
                      "1.5",
                      Patterns::Double(0.05, 10),
                      "lambda_a = a/A, the prescribed stretch of the inner radius [-]; "
                      "< 1 compresses towards cavity closure.");
    prm.leave_subsection();
  }

  void
  AnnulusProblem::Parameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Annulus");
    inner_radius  = prm.get_double("Inner radius");
    outer_radius  = prm.get_double("Outer radius");
    inner_stretch = prm.get_double("Inner stretch");
    prm.leave_subsection();
    if (!(outer_radius > inner_radius))
      throw InputError("parameter 'Annulus/Outer radius': must be larger than "
                       "'Annulus/Inner radius'");
    const double lb2 = 1.0 + (inner_stretch * inner_stretch - 1.0) * inner_radius *
                                 inner_radius / (outer_radius * outer_radius);
    if (!(lb2 > 0))
      throw InputError("parameter 'Annulus/Inner stretch': closes the annulus "
                       "(lambda_b^2 <= 0)");
  }

  AnnulusProblem::AnnulusProblem(const Parameters            &parameters,
                                 const NeoHookeanPlaneStrain &material)
      : settings(parameters)
      , law(material)
      , inner_motion(std::make_unique<RadialStretch>(parameters.inner_stretch))
      , exact(std::make_unique<AnnulusExact>(
            parameters.inner_radius, parameters.inner_stretch * parameters.inner_radius))
      , zero(std::make_unique<Functions::ZeroFunction<2>>(2))
  {
  }

  AnnulusProblem::~AnnulusProblem() = default;

  void
  AnnulusProblem::make_mesh(Triangulation<2> &tria, const unsigned int refinement) const
  {
    body_meshes::quarter_annulus(
        tria, settings.inner_radius, settings.outer_radius, refinement);
  }

  std::vector<DirichletCondition<2>>
  AnnulusProblem::dirichlet_conditions() const
  {
    // the inner circle first: where it meets a symmetry edge its values win
    return {{0, inner_motion.get(), ComponentMask(2, true)},
            {2, zero.get(), ComponentMask(std::vector<bool>{true, false})},
            {3, zero.get(), ComponentMask(std::vector<bool>{false, true})}};
  }

  double
  AnnulusProblem::quantity(const DeformableBody<2> &body) const
  {
    Vector<double>            f_int(body.n_dofs());
    AffineConstraints<double> none;
    none.close();
    body.assemble(body.displacement(), {}, 0.0, none, nullptr, nullptr, &f_int);
    Vector<double> radial(body.n_dofs());
    VectorTools::interpolate(body.mapping(), body.dof_handler(), RadialUnit(), radial);
    const IndexSet inner =
        DoFTools::extract_boundary_dofs(body.dof_handler(), ComponentMask(2, true), {0});
    double work = 0;
    for (const auto i : inner)
      work += f_int(i) * radial(i);
    const double a = settings.inner_stretch * settings.inner_radius;
    // quarter of the current inner circumference
    return work / (0.5 * M_PI * a) / law.shear_modulus();
  }

  double
  AnnulusProblem::exact_inner_pressure_over_mu(const double A,
                                               const double B,
                                               const double lambda_a)
  {
    const double lb2 = 1.0 + (lambda_a * lambda_a - 1.0) * A * A / (B * B);
    return std::log(lambda_a / std::sqrt(lb2)) +
           0.5 * (1.0 / lb2 - 1.0 / (lambda_a * lambda_a));
  }

  double
  AnnulusProblem::reference_quantity() const
  {
    return exact_inner_pressure_over_mu(
        settings.inner_radius, settings.outer_radius, settings.inner_stretch);
  }

  const Function<2> *
  AnnulusProblem::exact_displacement() const
  {
    return exact.get();
  }

  void
  AnnulusProblem::add_to_summary(const DeformableBody<2> &,
                                 const double q,
                                 JsonSummary &summary) const
  {
    const double exact_value = reference_quantity();
    summary.set("inner_pressure_over_mu", q);
    summary.set("exact_inner_pressure_over_mu", exact_value);
    summary.set("relative_error", std::abs(q - exact_value) / std::abs(exact_value));
  }
} // namespace softgrain
