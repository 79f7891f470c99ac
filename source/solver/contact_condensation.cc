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
    // place, without ~(terms per body)^2 x 4 triplets per Newton iteration (5.8
    // million at N_p = 256 and P/E = 0.5).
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
    // W_ab = sum over a's terms k and b's terms l of c_k c_l F_k^T C(node_k, node_l)
    // F_l, in two passes: first V(s, b) = sum_l c_l C(node s, node_l) F_l for every
    // slot s and local contact b, then the rows from V. Each term then meets each
    // slot once and each contact once, not each other term: (terms x slots +
    // terms x contacts) instead of terms^2 (points to curve has three terms per
    // contact and side, so ~5x fewer operations than the direct double sum).
    const std::size_t n_local = body_contacts[b].size();
    const std::size_t n_slots = nodes[b].size();
    const auto       &list    = entries[b];
    const std::size_t n_e     = list.size();
    if (n_e == 0)
      return;
    // per entry: its slot, and c_k times its two directions (n, t)
    std::vector<unsigned int> slot_of(n_e);
    std::vector<Tensor<1, 2>> scaled_n(n_e), scaled_t(n_e);
    for (std::size_t e = 0; e < n_e; ++e)
      {
        const auto [c, k]         = list[e];
        const ContactCandidate &A = candidates[c];
        const auto [n, t]         = A.term_directions(k);
        slot_of[e]                = slots[b][A.terms[k].node];
        scaled_n[e]               = A.terms[k].coefficient * n;
        scaled_t[e]               = A.terms[k].coefficient * t;
      }
    // V(s, l): 2 x 2, component i of slot s's displacement under the unit impulses
    // of contact l along n (column 0) and t (column 1)
    std::vector<double>    V(n_slots * n_local * 4, 0.0);
    const Eigen::MatrixXd &C = *body.columns;
    for (std::size_t s = 0; s < n_slots; ++s)
      {
        const auto &dof = (*body.boundary)[nodes[b][s]].dofs;
        double     *Vs  = V.data() + s * n_local * 4;
        for (std::size_t e = 0; e < n_e; ++e)
          {
            const unsigned int  col = 2 * slot_of[e];
            const double        c00 = C(dof[0], col), c01 = C(dof[0], col + 1);
            const double        c10 = C(dof[1], col), c11 = C(dof[1], col + 1);
            const Tensor<1, 2> &n = scaled_n[e], &t = scaled_t[e];
            double             *v = Vs + entry_local[b][e] * 4;
            v[0] += c00 * n[0] + c01 * n[1];
            v[1] += c00 * t[0] + c01 * t[1];
            v[2] += c10 * n[0] + c11 * n[1];
            v[3] += c10 * t[0] + c11 * t[1];
          }
      }
    const unsigned int *position = block_position[b].data();
    for (std::size_t e = 0; e < n_e; ++e)
      {
        const unsigned int  ca           = list[e].first;
        const unsigned int  la           = entry_local[b][e];
        const unsigned int *row_position = position + la * n_local;
        const Tensor<1, 2> &n = scaled_n[e], &t = scaled_t[e];
        const double       *Vs    = V.data() + slot_of[e] * n_local * 4;
        double             *row_n = W_values.data() + W_outer[2 * ca];
        double             *row_t = W_values.data() + W_outer[2 * ca + 1];
        for (std::size_t lb = 0; lb < n_local; ++lb)
          {
            const double      *v  = Vs + lb * 4;
            const unsigned int at = 2 * row_position[lb];
            row_n[at] += n[0] * v[0] + n[1] * v[2];
            row_n[at + 1] += n[0] * v[1] + n[1] * v[3];
            row_t[at] += t[0] * v[0] + t[1] * v[2];
            row_t[at + 1] += t[0] * v[1] + t[1] * v[3];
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
