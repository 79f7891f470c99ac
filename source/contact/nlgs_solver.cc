#include <softgrain/contact/local_coulomb_solver.h>
#include <softgrain/contact/nlgs_solver.h>

#include <deal.II/base/timer.h>

#include <vector>

namespace softgrain
{
  NlgsSolver::NlgsSolver(const Parameters &parameters)
      : settings(parameters)
  {
  }

  NlgsSolver::Result
  NlgsSolver::solve(const FrictionContactProblem &problem,
                    Eigen::VectorXd              &r,
                    Eigen::VectorXd              &u) const
  {
    dealii::Timer      timer;
    const unsigned int nc = problem.n_contacts;
    const auto        &W  = problem.W;
    if (r.size() != 2 * nc)
      r = Eigen::VectorXd::Zero(2 * nc);

    // diagonal 2x2 blocks
    std::vector<Eigen::Matrix2d> diagonal(nc, Eigen::Matrix2d::Zero());
    for (unsigned int i = 0; i < nc; ++i)
      for (unsigned int a = 0; a < 2; ++a)
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(W, 2 * i + a);
             it;
             ++it)
          if (it.col() / 2 == i)
            diagonal[i](a, it.col() % 2) = it.value();

    // rank-one wall terms: contact i on term t sees c_t (sum of r_n on t)
    std::vector<int>    term_of(nc, -1);
    std::vector<double> term_sum(problem.rank_one.size(), 0.0);
    for (unsigned int t = 0; t < problem.rank_one.size(); ++t)
      for (const unsigned int i : problem.rank_one[t].contacts)
        {
          term_of[i] = t;
          diagonal[i](0, 0) += problem.rank_one[t].coefficient;
          term_sum[t] += r(2 * i);
        }

    Result result;
    u            = problem.velocity(r);
    result.error = natural_map_error(problem, r, u);
    if (result.error <= settings.tolerance)
      {
        result.converged = true;
        result.seconds   = timer.wall_time();
        return result;
      }

    const double omega = settings.relaxation;
    for (unsigned int sweep = 1; sweep <= settings.max_iterations; ++sweep)
      {
        for (unsigned int i = 0; i < nc; ++i)
          {
            // free velocity of contact i with the others' current impulses
            Eigen::Vector2d b = problem.q.segment<2>(2 * i);
            for (unsigned int a = 0; a < 2; ++a)
              for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(
                       W, 2 * i + a);
                   it;
                   ++it)
                b(a) += it.value() * r(it.col());
            const Eigen::Vector2d ri = r.segment<2>(2 * i);
            if (term_of[i] >= 0)
              b(0) += problem.rank_one[term_of[i]].coefficient * term_sum[term_of[i]];
            b -= diagonal[i] * ri;
            const LocalContactSolution local =
                solve_local_contact(diagonal[i], b, problem.mu(i));
            if (omega == 1.0)
              r.segment<2>(2 * i) = local.r;
            else
              r.segment<2>(2 * i) = project_on_coulomb_cone(
                  (1.0 - omega) * ri + omega * local.r, problem.mu(i));
            if (term_of[i] >= 0)
              term_sum[term_of[i]] += r(2 * i) - ri(0);
          }
        result.iterations = sweep;
        if (sweep % settings.check_interval == 0 || sweep == settings.max_iterations)
          {
            u            = problem.velocity(r);
            result.error = natural_map_error(problem, r, u);
            if (result.error <= settings.tolerance)
              {
                result.converged = true;
                break;
              }
          }
      }
    u              = problem.velocity(r);
    result.error   = natural_map_error(problem, r, u);
    result.seconds = timer.wall_time();
    return result;
  }
} // namespace softgrain
