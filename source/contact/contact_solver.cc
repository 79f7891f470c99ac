#include <softgrain/contact/active_set_solver.h>
#include <softgrain/contact/contact_solver.h>
#include <softgrain/contact/frictional_active_set_solver.h>
#include <softgrain/contact/lemke_solver.h>

namespace softgrain
{
  void
  ContactSolver::Parameters::declare(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    prm.enter_subsection("Contact solver");
    prm.declare_entry("Tolerance",
                      "1e-8",
                      Double(1e-16, 1),
                      "Natural-map error ||r - P_K(r - (u + mu |u_t| e_n))|| / "
                      "max(||r||, ||u||, ||q||) at which a contact solve is accepted "
                      "(every method) [-].");
    prm.declare_entry("Max iterations",
                      "10000",
                      Integer(1, 100000000),
                      "Largest number of NLGS sweeps over all contacts [-].");
    prm.declare_entry("Relaxation",
                      "1.0",
                      Double(0.05, 1.95),
                      "Relaxation factor omega of the NLGS update r <- (1 - omega) r + "
                      "omega r_local (projected back on the cone) [-].");
    prm.declare_entry(
        "Error check interval",
        "1",
        Integer(1, 1000),
        "NLGS sweeps between two evaluations of the natural-map error [-].");
    prm.declare_entry(
        "Progress window",
        "500",
        Integer(0, 100000000),
        "NLGS sweeps without a new lowest error after which a solve stops "
        "unconverged (the step is cut, as after 'Max iterations'), unless its error is "
        "within 3x of the tolerance; 0: never. At N_p = 1500, mu = 0.8 the NLGS's "
        "failures wandered at an error of 1e-4 from sweep 200 to 20000, where the "
        "converging solves of its last level had a new lowest error at least every 500 "
        "sweeps (doc/contact.md, \"Stalled sweeps\") [-].");
    prm.declare_entry(
        "Method",
        "auto",
        dealii::Patterns::Selection("nlgs|lemke|auto"),
        "Contact solver in time steps: nlgs (non-linear Gauss-Seidel), lemke "
        "(exact pivoting on the Stewart-Trinkle LCP, dense), auto (frictionless: "
        "the primal-dual active set method, then Lemke up to 'Lemke maximum "
        "contacts' where it fails; frictional: up to 'Newton maximum contacts' the "
        "semismooth Newton method, then Lemke up to its size; NLGS beyond and where "
        "those fail). A "
        "body pressed by pressure-controlled walls makes W nearly rank-one "
        "per wall, where Gauss-Seidel converges very slowly.");
    prm.declare_entry(
        "Active set",
        "plain",
        dealii::Patterns::Selection("plain|proximal"),
        "Active set method for frictionless problems: plain (each set solved with "
        "N_AA), proximal (each set solved with N_AA + 1e-3 D_AA and the last "
        "iterate's impulses, D the diagonal of N: for rows that are redundant, as "
        "'Contact discretisation/Method = points to curve' makes them, where N is "
        "only semidefinite and the plain method wanders; 2-3x faster there).");
    prm.declare_entry(
        "Newton maximum contacts",
        "75",
        Integer(0, 100000000),
        "Largest frictional problem (in contacts) that 'auto' gives to the semismooth "
        "Newton method (the frictional active set) first, before Lemke and the NLGS; "
        "larger ones go to the NLGS. From a warm start the NLGS is the cheaper there "
        "(N_p = 256, mu = 0.8: 218 s against 304 s with the Newton method at every "
        "size), and handing its failures over to the Newton method made that run's "
        "last level 4x dearer [-].");
    prm.declare_entry("Lemke maximum contacts",
                      "300",
                      Integer(1, 100000),
                      "Largest LCP that 'auto' gives to Lemke: one unknown per "
                      "frictionless contact, four per frictional one [-].");
    prm.declare_entry(
        "Regularisation",
        "1e-10",
        Double(0, 1e-2),
        "Compliance added to every contact in time steps for the direct methods (Lemke, "
        "active set): they solve W + eps I, eps this fraction of the Delassus matrix's "
        "mean diagonal entry; 0: W itself. Two passes make rows nearly dependent where "
        "a node sits in a notch of the other body (held by both segments of the reflex "
        "vertex, while the vertex node is held by the node's own segments), and there "
        "Lemke's pivoting fails on W. The NLGS, the fallback, solves W [-].");
    prm.leave_subsection();
  }

  void
  ContactSolver::Parameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Contact solver");
    tolerance                 = prm.get_double("Tolerance");
    nlgs.max_iterations       = prm.get_integer("Max iterations");
    nlgs.relaxation           = prm.get_double("Relaxation");
    nlgs.check_interval       = prm.get_integer("Error check interval");
    nlgs.progress_window      = prm.get_integer("Progress window");
    const std::string chosen  = prm.get("Method");
    method                    = chosen == "nlgs"    ? Method::nlgs
                                : chosen == "lemke" ? Method::lemke
                                                    : Method::automatic;
    const std::string variant = prm.get("Active set");
    active_set          = variant == "proximal" ? ActiveSet::proximal : ActiveSet::plain;
    lemke_max_contacts  = prm.get_integer("Lemke maximum contacts");
    newton_max_contacts = prm.get_integer("Newton maximum contacts");
    regularisation      = prm.get_double("Regularisation");
    prm.leave_subsection();
  }

  ContactSolver::ContactSolver(const Parameters &parameters)
      : settings(parameters)
  {
  }

  bool
  ContactSolver::solve_by_newton(const FrictionContactProblem &p,
                                 Eigen::VectorXd              &r,
                                 Result                       &result) const
  {
    Eigen::VectorXd r_set = r, u_set;
    const auto      set_result =
        FrictionalActiveSetSolver::solve(p, r_set, u_set, settings.tolerance);
    result.active_set_iterations += set_result.iterations;
    result.active_set_factorisations += set_result.iterations;
    if (set_result.converged)
      {
        r                = r_set;
        result.converged = true;
        result.error     = set_result.error;
        return true;
      }
    // (r stays: the Newton method's best iterate after a cycle, of lower error, is no
    // better start for the NLGS; handing the NLGS's failures to the Newton method and
    // back from that iterate, the N_p = 256, mu = 0.8 run had not finished after 13
    // minutes, nearly all in the NLGS, against 3.6 for the NLGS alone)
    return false;
  }

  bool
  ContactSolver::solve_directly(const FrictionContactProblem &p,
                                Eigen::VectorXd              &r,
                                Result                       &result) const
  {
    const unsigned int nc = p.n_contacts;
    // Lemke's LCP has one unknown per frictionless contact, four per frictional one
    unsigned int lcp_size = 0;
    for (unsigned int c = 0; c < nc; ++c)
      lcp_size += p.mu(c) > 0 ? 4 : 1;
    // frictionless sets go to the active set methods first at any size (sparse,
    // exact; Lemke pivots on the dense LCP, O(m^3): 65 % of an N_p = 64 run's time at
    // ~170-400 contacts), Lemke where they fail
    const bool frictionless = (p.mu.array() == 0).all();
    if (settings.method == Method::automatic && frictionless)
      {
        Eigen::VectorXd r_set = r, u_set;
        // (the proximal method takes more sets, each an update of one factorisation)
        const bool proximal   = settings.active_set == ActiveSet::proximal;
        const auto set_result = ActiveSetSolver::solve(
            p, r_set, u_set, settings.tolerance, proximal ? 60 : 30, proximal);
        result.active_set_iterations += set_result.iterations;
        result.primal_iterations += set_result.primal_iterations;
        result.active_set_factorisations += set_result.factorisations;
        const double error = set_result.error; // on p, at r_set
        if (set_result.converged && error <= settings.tolerance)
          {
            r                = r_set;
            result.converged = true;
            result.error     = error;
            return true;
          }
        if (error < natural_map_error(p, r, p.velocity(r)))
          r = r_set;
      }
    // small frictional sets go to the semismooth Newton method first (sparse, exact;
    // Lemke's dense pivoting took 80 % of a 16-disk, mu = 0.4 run), then to Lemke (the
    // larger ones to the NLGS: doc/contact.md, "Dispatch")
    if (settings.method == Method::automatic && !frictionless &&
        nc <= settings.newton_max_contacts && solve_by_newton(p, r, result))
      return true;
    if (settings.method == Method::lemke ||
        (settings.method == Method::automatic && lcp_size <= settings.lemke_max_contacts))
      {
        Eigen::VectorXd r_lemke, u_lemke;
        if (solve_contact_lemke(p, r_lemke, u_lemke))
          {
            const double error = natural_map_error(p, r_lemke, u_lemke);
            result.error       = error;
            if (error <= settings.tolerance)
              {
                r                = r_lemke;
                result.converged = true;
                return true;
              }
            if (error < natural_map_error(p, r, p.velocity(r)))
              r = r_lemke;
          }
      }
    return false;
  }

  ContactSolver::Result
  ContactSolver::solve(const FrictionContactProblem &problem, Eigen::VectorXd &r) const
  {
    Result result;
    bool   solved = false;
    // two passes make rows of W nearly dependent where a node sits in a notch (held by
    // both segments of the reflex vertex, while the vertex node is held by the node's
    // own segments); Lemke's pivoting then runs to its limit without a solution, and
    // the active set's factorisation fails, so the direct methods solve W + eps I (a
    // contact compliance eps W_mean, 'Regularisation'); the NLGS fallback solves W
    if (settings.regularisation > 0 && settings.method != Method::nlgs)
      {
        FrictionContactProblem regularised = problem;
        const double shift = settings.regularisation * problem.W.diagonal().mean();
        for (unsigned int i = 0; i < 2 * problem.n_contacts; ++i)
          regularised.W.coeffRef(i, i) += shift;
        solved = solve_directly(regularised, r, result);
      }
    else
      solved = solve_directly(problem, r, result);
    if (!solved && settings.method != Method::lemke)
      {
        NlgsSolver::Parameters sweeps = settings.nlgs;
        sweeps.tolerance              = settings.tolerance;
        Eigen::VectorXd u;
        const auto      answer = NlgsSolver(sweeps).solve(problem, r, u);
        result.converged       = answer.converged;
        result.error           = answer.error;
        result.nlgs_sweeps     = answer.iterations;
      }
    return result;
  }
} // namespace softgrain
