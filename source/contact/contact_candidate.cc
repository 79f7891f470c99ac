#include <softgrain/contact/contact_candidate.h>

#include <algorithm>

namespace softgrain
{
  ContactCandidate
  ContactCandidate::against_wall(const unsigned int  body,
                                 const unsigned int  point,
                                 const unsigned int  wall,
                                 const Tensor<1, 2> &normal,
                                 const double        mu,
                                 const double        gap0)
  {
    ContactCandidate c;
    c.contact.body   = body;
    c.contact.node   = point;
    c.contact.wall   = wall;
    c.contact.normal = normal;
    c.gap0           = gap0;
    c.mu             = mu;
    return c;
  }

  ContactCandidate
  ContactCandidate::against_body(const unsigned int  body,
                                 const unsigned int  point,
                                 const unsigned int  other,
                                 const unsigned int  segment,
                                 const double        xi,
                                 const Tensor<1, 2> &normal,
                                 const double        mu)
  {
    ContactCandidate c;
    c.contact.body    = body;
    c.contact.node    = point;
    c.contact.wall    = -1;
    c.contact.other   = other;
    c.contact.segment = segment;
    c.contact.xi      = xi;
    c.contact.normal  = normal;
    c.mu              = mu;
    return c;
  }

  ContactKey
  contact_key(const Contact &c)
  {
    if (c.wall >= 0)
      return {c.body, c.node, c.wall, 0, 0};
    return {c.body, c.node, -1, c.other, c.segment};
  }

  NodeAntagonist
  node_antagonist(const Contact &c)
  {
    return {c.body, c.node, c.wall >= 0 ? c.wall : -1 - static_cast<int>(c.other)};
  }

  ContactCandidate
  blended_row(const ContactCandidate &previous,
              const ContactCandidate &next,
              const double            weight)
  {
    if (weight == 1)
      return next;
    // per node (body, node): sum of the weighted vector coefficients
    std::vector<ContactTerm> sum;
    const auto               add = [&](const ContactCandidate &row, const double w) {
      for (unsigned int k = 0; k < row.n_terms; ++k)
        {
          const ContactTerm  &term = row.terms[k];
          const Tensor<1, 2> &n    = row.term_directions(k).first;
          auto same = std::find_if(sum.begin(), sum.end(), [&](const auto &t) {
            return t.body == term.body && t.node == term.node;
          });
          if (same == sum.end())
            {
              sum.push_back({term.body, term.node, 0.0, Tensor<1, 2>()});
              same = sum.end() - 1;
            }
          same->normal += w * term.coefficient * n;
        }
    };
    add(previous, 1 - weight);
    add(next, weight);
    if (sum.size() > ContactCandidate::max_terms)
      return next;
    ContactCandidate blend  = next;
    blend.gap0              = (1 - weight) * previous.gap0 + weight * next.gap0;
    blend.pointwise_normals = true;
    blend.n_terms           = 0;
    for (const auto &t : sum)
      {
        const double length = t.normal.norm();
        if (length == 0)
          continue;
        blend.terms[blend.n_terms++] = {t.body, t.node, length, t.normal / length};
      }
    const Tensor<1, 2> n =
        (1 - weight) * previous.contact.normal + weight * next.contact.normal;
    blend.contact.normal = n / n.norm();
    blend.contact.xi     = (1 - weight) * previous.contact.xi + weight * next.contact.xi;
    return blend;
  }

  void
  merge_by_key(std::vector<ContactCandidate>       &into,
               const std::vector<ContactCandidate> &from)
  {
    if (from.empty())
      return;
    std::map<ContactKey, std::size_t> index;
    for (std::size_t c = 0; c < into.size(); ++c)
      index[contact_key(into[c].contact)] = c;
    for (const auto &c : from)
      {
        const auto [it, added] = index.emplace(contact_key(c.contact), into.size());
        if (added)
          into.push_back(c);
        else
          into[it->second] = c;
      }
  }
} // namespace softgrain
