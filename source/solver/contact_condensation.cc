#include <softgrain/solver/contact_condensation.h>

#include <algorithm>
#include <cmath>

namespace softgrain
{
  ContactCondensation::ContactCondensation(
      const std::vector<ContactCandidate> &candidates_,
      const std::vector<unsigned int>     &n_boundary_nodes,
      const std::vector<RigidWall>        &walls,
      const double                         h)
      : candidates(candidates_)
  {
    const unsigned int n_b = n_boundary_nodes.size();
    const unsigned int nc  = candidates.size();
    // compliance slots: the nodes that appear in some contact's H, per body
    slots.resize(n_b);
    nodes.resize(n_b);
    for (unsigned int b = 0; b < n_b; ++b)
      slots[b].assign(n_boundary_nodes[b], -1);
    for (const auto &c : candidates)
      for (unsigned int k = 0; k < c.n_terms; ++k)
        {
          const ContactTerm &term = c.terms[k];
          if (slots[term.body][term.node] < 0)
            {
              slots[term.body][term.node] = nodes[term.body].size();
              nodes[term.body].push_back(term.node);
            }
        }
    entries.resize(n_b);
    for (unsigned int c = 0; c < nc; ++c)
      for (unsigned int k = 0; k < candidates[c].n_terms; ++k)
        entries[candidates[c].terms[k].body].emplace_back(c, k);
    build_pattern();

    // walls: their contacts; pressure walls are driven by P x length and yield to
    // their contacts with the compliance 1 / m
    const unsigned int n_w = walls.size();
    on_wall.resize(n_w);
    for (unsigned int c = 0; c < nc; ++c)
      if (candidates[c].contact.wall >= 0)
        on_wall[candidates[c].contact.wall].push_back(c);
    wall_free.resize(n_w);
    wall_compliance.assign(n_w, 0.0);
    for (unsigned int w = 0; w < n_w; ++w)
      {
        const RigidWall &wall = walls[w];
        if (wall.mode == RigidWall::Mode::pressure)
          {
            wall_free[w]       = wall.velocity + h * wall.applied_force() / wall.mass;
            wall_compliance[w] = 1.0 / wall.mass;
          }
        else if (wall.mode == RigidWall::Mode::velocity)
          wall_free[w] = wall.prescribed_velocity(h);
        else
          wall_free[w] = 0;
      }
  }

  void
  ContactCondensation::build_pattern()
  {
    // The pattern of W is fixed within the step. The body blocks are summed into it in
    // place, in the order (body, term, term) in which setFromTriplets() would sum the
    // same entries (the same bits), without ~(terms per body)^2 x 4 triplets per
    // Newton iteration (5.8 million at N_p = 256 and P/E = 0.5).
    const unsigned int                     n_b = entries.size();
    const unsigned int                     nc  = candidates.size();
    std::vector<std::vector<unsigned int>> contact_columns(nc);
    body_contacts.assign(n_b, {});
    entry_local.assign(n_b, {});
    {
      std::vector<int> local(nc, -1);
      for (unsigned int b = 0; b < n_b; ++b)
        {
          for (const auto &[c, k] : entries[b])
            {
              if (local[c] < 0)
                {
                  local[c] = body_contacts[b].size();
                  body_contacts[b].push_back(c);
                }
              entry_local[b].push_back(local[c]);
            }
          for (const unsigned int c : body_contacts[b])
            {
              local[c] = -1;
              contact_columns[c].insert(contact_columns[c].end(),
                                        body_contacts[b].begin(),
                                        body_contacts[b].end());
            }
        }
      for (auto &columns : contact_columns)
        {
          std::sort(columns.begin(), columns.end());
          columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
        }
    }
    W_outer.assign(2 * nc + 1, 0);
    for (unsigned int c = 0; c < nc; ++c)
      for (unsigned int i = 0; i < 2; ++i)
        W_outer[2 * c + i + 1] = W_outer[2 * c + i] + 2 * contact_columns[c].size();
    W_inner.resize(W_outer.back());
    for (unsigned int c = 0; c < nc; ++c)
      for (unsigned int i = 0; i < 2; ++i)
        for (std::size_t p = 0; p < contact_columns[c].size(); ++p)
          for (unsigned int j = 0; j < 2; ++j)
            W_inner[W_outer[2 * c + i] + 2 * p + j] = 2 * contact_columns[c][p] + j;
    block_position.assign(n_b, {});
    for (unsigned int b = 0; b < n_b; ++b)
      {
        const auto &list = body_contacts[b];
        block_position[b].resize(list.size() * list.size());
        for (std::size_t la = 0; la < list.size(); ++la)
          {
            const auto &columns = contact_columns[list[la]];
            for (std::size_t lb = 0; lb < list.size(); ++lb)
              block_position[b][la * list.size() + lb] =
                  std::lower_bound(columns.begin(), columns.end(), list[lb]) -
                  columns.begin();
          }
      }
  }

  void
  ContactCondensation::add_body_blocks(const unsigned int   b,
                                       const BodyIterate   &body,
                                       std::vector<double> &W_values) const
  {
    const std::size_t   n_local  = body_contacts[b].size();
    const unsigned int *position = block_position[b].data();
    for (std::size_t ea = 0; ea < entries[b].size(); ++ea)
      {
        const auto [ca, ka]              = entries[b][ea];
        const ContactCandidate &A        = candidates[ca];
        const auto [na, ta]              = A.term_directions(ka);
        const auto         &dof          = (*body.boundary)[A.terms[ka].node].dofs;
        const unsigned int *row_position = position + entry_local[b][ea] * n_local;
        double             *row_n        = W_values.data() + W_outer[2 * ca];
        double             *row_t        = W_values.data() + W_outer[2 * ca + 1];
        for (std::size_t eb = 0; eb < entries[b].size(); ++eb)
          {
            const auto [cb, kb]       = entries[b][eb];
            const ContactCandidate &B = candidates[cb];
            const auto [nb, tb]       = B.term_directions(kb);
            const unsigned int s      = slots[b][B.terms[kb].node];
            Tensor<2, 2>       C;
            for (unsigned int i = 0; i < 2; ++i)
              for (unsigned int j = 0; j < 2; ++j)
                C[i][j] = (*body.columns)(dof[i], 2 * s + j);
            C *= A.terms[ka].coefficient * B.terms[kb].coefficient;
            const unsigned int at = 2 * row_position[entry_local[b][eb]];
            row_n[at] += na * (C * nb);
            row_n[at + 1] += na * (C * tb);
            row_t[at] += ta * (C * nb);
            row_t[at + 1] += ta * (C * tb);
          }
      }
  }

  FrictionContactProblem
  ContactCondensation::problem(const std::vector<BodyIterate> &bodies,
                               const double                    step_scale) const
  {
    const unsigned int     nc = candidates.size();
    FrictionContactProblem problem;
    problem.n_contacts = nc;
    problem.q.setZero(2 * nc);
    problem.mu.resize(nc);
    double q_without_walls = 0;
    for (unsigned int c = 0; c < nc; ++c)
      {
        const ContactCandidate &cc = candidates[c];
        const auto [vn, vt]        = cc.normal_and_tangent([&](const ContactTerm &term) {
          const BodyIterate &body = bodies[term.body];
          const auto        &dofs = (*body.boundary)[term.node].dofs;
          Tensor<1, 2>       v;
          for (unsigned int d = 0; d < 2; ++d)
            v[d] = (*body.velocity)(dofs[d]) + (*body.free_correction)(dofs[d]);
          return v;
        });
        const double wall_part = cc.contact.wall >= 0 ? wall_free[cc.contact.wall] : 0.0;
        problem.q(2 * c)       = vn - wall_part + cc.gap0 / step_scale;
        problem.q(2 * c + 1)   = vt;
        problem.mu(c)          = cc.mu;
        q_without_walls +=
            std::pow(problem.q(2 * c) + wall_part, 2) + std::pow(problem.q(2 * c + 1), 2);
      }
    // the error's scale without the walls' free flight (FrictionContactProblem)
    problem.q_scale = std::sqrt(q_without_walls);
    std::vector<double> W_values(W_inner.size(), 0.0);
    for (unsigned int b = 0; b < bodies.size(); ++b)
      add_body_blocks(b, bodies[b], W_values);
    for (unsigned int w = 0; w < on_wall.size(); ++w)
      if (wall_compliance[w] > 0 && !on_wall[w].empty())
        problem.rank_one.push_back({wall_compliance[w], on_wall[w]});
    problem.W = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>>(
        2 * nc, 2 * nc, W_inner.size(), W_outer.data(), W_inner.data(), W_values.data());
    return problem;
  }

  void
  ContactCondensation::distribute(
      const Eigen::VectorXd                                           &r,
      std::vector<std::vector<std::pair<unsigned int, Tensor<1, 2>>>> &impulses,
      std::vector<double> &wall_velocity) const
  {
    impulses.assign(slots.size(), {});
    wall_velocity = wall_free;
    for (unsigned int c = 0; c < candidates.size(); ++c)
      {
        const ContactCandidate &cc = candidates[c];
        for (unsigned int k = 0; k < cc.n_terms; ++k)
          {
            const auto [n, t] = cc.term_directions(k);
            impulses[cc.terms[k].body].emplace_back(
                cc.terms[k].node,
                cc.terms[k].coefficient * (r(2 * c) * n + r(2 * c + 1) * t));
          }
        if (cc.contact.wall >= 0)
          wall_velocity[cc.contact.wall] -= wall_compliance[cc.contact.wall] * r(2 * c);
      }
  }
} // namespace softgrain
