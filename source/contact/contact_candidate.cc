#include <softgrain/contact/contact_candidate.h>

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
