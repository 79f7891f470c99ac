#include <softgrain/base/wall_clock.h>
#include <softgrain/contact/local_coulomb_solver.h>
#include <softgrain/contact/nlgs_solver.h>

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
    const WallClock    clock;
    const unsigned int nc = problem.n_contacts;
    const auto        &W  = problem.W;
    if (r.size() != 2 * nc)
      r = Eigen::VectorXd::Zero(2 * nc);

    // W as 2x2 blocks, row by row (block row i: the blocks (i, j) with their column j,
    // the diagonal one apart): a sweep reads each block once with one index, instead
    // of W's two scalar rows with an index per entry (those took 1.6x the time per
    // sweep of Siconos' NSGS on sparse blocks, the blocks 0.8x: doc/benchmarks.md)
    std::vector<Eigen::Matrix2d> diagonal(nc, Eigen::Matrix2d::Zero());
    std::vector<int>             block_start(nc + 1, 0), block_column;
    std::vector<Eigen::Matrix2d> blocks;
    block_column.reserve(W.nonZeros() / 4 + nc);
    blocks.reserve(W.nonZeros() / 4 + nc);
    for (unsigned int i = 0; i < nc; ++i)
      {
        // merge W's rows 2i and 2i + 1 by block column (every entry lands in one
        // block; should a row be unsorted, a block column comes twice and both count)
        using Iterator  = Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator;
        Iterator row[2] = {Iterator(W, 2 * i), Iterator(W, 2 * i + 1)};
        for (;;)
          {
            int j = -1;
            for (unsigned int a = 0; a < 2; ++a)
              if (row[a] && (j < 0 || row[a].col() / 2 < j))
                j = row[a].col() / 2;
            if (j < 0)
              break;
            Eigen::Matrix2d block = Eigen::Matrix2d::Zero();
            for (unsigned int a = 0; a < 2; ++a)
              for (; row[a] && row[a].col() / 2 == j; ++row[a])
                block(a, row[a].col() % 2) = row[a].value();
            if (static_cast<unsigned int>(j) == i)
              diagonal[i] += block;
            else
              {
                block_column.push_back(j);
                blocks.push_back(block);
              }
          }
        block_start[i + 1] = blocks.size();
      }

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
        result.seconds   = clock.seconds();
        return result;
      }

    // a solve whose lowest error has not fallen for progress_window sweeps has failed
    // (at N_p = 1500, mu = 0.8, P/E = 0.5 the failures wandered at 1e-4..7e-4 from
    // sweep 200 to 20000, 40 s each, with a new lowest error every few thousand
    // sweeps; each converging solve of that level had one at least every 500). Not
    // within 3x of the tolerance: there a solve may still meet it at once (solves sat
    // at 1.2-1.3e-5 for 3000 sweeps and then met 1e-5), and a step given up costs a
    // cut and a level of small steps.
    double       lowest       = result.error;
    unsigned int lowest_sweep = 0;
    const auto   stagnated    = [&](const unsigned int sweep) {
      if (result.error < lowest)
        {
          lowest       = result.error;
          lowest_sweep = sweep;
          return false;
        }
      return settings.progress_window > 0 && lowest > 3 * settings.tolerance &&
             sweep - lowest_sweep >= settings.progress_window;
    };

    const double omega = settings.relaxation;
    for (unsigned int sweep = 1; sweep <= settings.max_iterations; ++sweep)
      {
        for (unsigned int i = 0; i < nc; ++i)
          {
            // free velocity of contact i with the others' current impulses
            Eigen::Vector2d b = problem.q.segment<2>(2 * i);
            for (int k = block_start[i]; k < block_start[i + 1]; ++k)
              b.noalias() += blocks[k] * r.segment<2>(2 * block_column[k]);
            const Eigen::Vector2d ri = r.segment<2>(2 * i);
            if (term_of[i] >= 0)
              b(0) += problem.rank_one[term_of[i]].coefficient *
                      (term_sum[term_of[i]] - ri(0));
            const LocalContactSolution local =
                solve_local_contact(diagonal[i], b, problem.mu(i), false);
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
            // u = W r + q from the blocks (as problem.velocity(r), in the sweep's
            // order of the sums)
            for (unsigned int i = 0; i < nc; ++i)
              {
                Eigen::Vector2d ui = problem.q.segment<2>(2 * i);
                ui.noalias() += diagonal[i] * r.segment<2>(2 * i);
                for (int k = block_start[i]; k < block_start[i + 1]; ++k)
                  ui.noalias() += blocks[k] * r.segment<2>(2 * block_column[k]);
                if (term_of[i] >= 0)
                  ui(0) += problem.rank_one[term_of[i]].coefficient *
                           (term_sum[term_of[i]] - r(2 * i));
                u.segment<2>(2 * i) = ui;
              }
            result.error = natural_map_error(problem, r, u);
            if (result.error <= settings.tolerance)
              {
                result.converged = true;
                break;
              }
            if (stagnated(sweep))
              {
                result.given_up = true;
                break;
              }
          }
      }
    u              = problem.velocity(r);
    result.error   = natural_map_error(problem, r, u);
    result.seconds = clock.seconds();
    return result;
  }
} // namespace softgrain
