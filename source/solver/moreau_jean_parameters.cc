#include <softgrain/solver/moreau_jean_parameters.h>

namespace softgrain
{
  void
  MoreauJeanParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Time integration");
    prm.declare_entry("Theta",
                      "1.0",
                      Patterns::Double(0.5, 1.0),
                      "Moreau-Jean theta in [0.5, 1]; theta > 0.5 damps numerically, "
                      "which a quasi-static compression wants [-].");
    prm.declare_entry("Rayleigh mass damping",
                      "0",
                      Patterns::Double(0, 1e12),
                      "alpha of C = alpha M + beta K [1/s].");
    prm.declare_entry("Rayleigh stiffness damping",
                      "0",
                      Patterns::Double(0, 1e12),
                      "beta of C = alpha M + beta K [s].");
    prm.declare_entry("Max Newton iterations",
                      "25",
                      Patterns::Integer(1, 1000),
                      "Newton iterations per time step before the step is cut [-].");
    prm.declare_entry(
        "Maximum mass shift",
        "0",
        Patterns::Double(0, 1e12),
        "Where the iteration matrix A is not positive definite (the compressive "
        "geometric stiffness of a body under high pressure makes its rotation look "
        "unstable beyond rho/h^2: the contacts' load stiffness is not in A), add "
        "s M to A with s = 1, 4, 16, ... up to this value. The residual keeps the "
        "true M: a converged Newton step is unchanged, a linearly implicit step "
        "gains inertia, which leaves states at rest unchanged. 0: cut the step [-].");
    prm.declare_entry(
        "Rotation load stiffness",
        "true",
        Patterns::Bool(),
        "Add to each compressed body's iteration matrix the rank-one term a g g^T that "
        "makes its rigid rotation r neutral again (g = M r / r^T M r, a = -f_int . (x - "
        "c), the virial: exactly minus the geometric stiffness r^T K r of the stressed "
        "body). The contacts' load stiffness, which keeps a body among round "
        "frictionless neighbours neutral in rotation, is not in A; without it a body "
        "under pressure p turns unstable in rotation once p > ~rho R^2 / (4 h^2), and "
        "a mass shift then slows the whole packing. Applied by Sherman-Morrison, so "
        "the sparse factorisation is kept; only the iteration matrix changes, not the "
        "residual, so equilibria are the same [-].");
    prm.declare_entry(
        "Linearly implicit",
        "false",
        Patterns::Bool(),
        "Accept every step after one Newton iteration (the linearly implicit "
        "Moreau-Jean scheme): the error of a step is of second order in its "
        "increment and a state at rest is an exact equilibrium (the residual of "
        "one step drives the next), so quasi-static levels reach the same states "
        "with one contact solve per step instead of one per Newton iteration.");
    prm.declare_entry("Newton tolerance",
                      "1e-10",
                      Patterns::Double(1e-16, 1e-2),
                      "Newton stops when the largest displacement update is below this "
                      "fraction of the body size [-].");
    prm.declare_entry(
        "Alert distance",
        "0.05",
        Patterns::Double(0, 10),
        "Node-wall and node-segment pairs closer than this fraction of the "
        "body size at the start of a step, plus twice the distance their "
        "approach velocity covers in the step, are contact candidates [-].");
    prm.declare_entry(
        "Maximum penetration",
        "5e-3",
        Patterns::Double(1e-6, 1),
        "A step whose end state has a node (or contact point) deeper than this "
        "fraction of the body size inside another body is repeated with the contacts "
        "linearised at the end state; if it is still deeper after three repeats, it "
        "is rejected, and the scene cuts the time step. The linearised gap misses the "
        "change of a node sliding along a turning segment, which is second order in "
        "the step. Points to curve's midpoint rows take the dips deeper than half of "
        "it [-].");
    prm.declare_entry(
        "Relinearisation weight",
        "0.5",
        Patterns::Double(0.05, 1),
        "A repeated step's row of a contact is this weight times its linearisation at "
        "the end state of the attempt before plus the rest times that attempt's row "
        "(under-relaxation). 1: the end state's alone, which made a node on a "
        "turning master segment jump between two end states from repeat to repeat, "
        "so that most repeated steps of frictionless packings at P/E > 0.01 ended "
        "still too deep and were cut [-].");
    prm.declare_entry(
        "Tangent reuse tolerance",
        "0",
        Patterns::Double(0, 0.1),
        "A body keeps the factorised iteration matrix (and the compliance columns of "
        "its contact nodes) of an earlier step of the same h while its displacement, "
        "less its rigid motion (the best-fit translation and rotation), differs from "
        "the state that matrix was assembled at by at most this fraction of the body "
        "size, and (three-field) the RMS pressure of every cell by at most this "
        "fraction of mu. The kept matrix is turned by that rotation (frame invariance: "
        "the tangent of a rotated body is the rotated tangent), so rolling and "
        "spinning bodies keep it. Its residual is assembled at every step, so states "
        "at rest are the same equilibria, only the path is that of a modified Newton "
        "iteration. A strain or pressure change of this size changes the tangent by "
        "about as much. 0: assemble and factorise every body at every step [-].");
    prm.leave_subsection();
  }

  void
  MoreauJeanParameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Time integration");
    theta                   = prm.get_double("Theta");
    mass_damping            = prm.get_double("Rayleigh mass damping");
    stiffness_damping       = prm.get_double("Rayleigh stiffness damping");
    max_newton              = prm.get_integer("Max Newton iterations");
    linearly_implicit       = prm.get_bool("Linearly implicit");
    max_mass_shift          = prm.get_double("Maximum mass shift");
    rotation_load_stiffness = prm.get_bool("Rotation load stiffness");
    newton_tolerance        = prm.get_double("Newton tolerance");
    alert_distance          = prm.get_double("Alert distance");
    maximum_penetration     = prm.get_double("Maximum penetration");
    relinearisation_weight  = prm.get_double("Relinearisation weight");
    tangent_reuse           = prm.get_double("Tangent reuse tolerance");
    prm.leave_subsection();
  }

} // namespace softgrain
