#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <Eigen/Dense>

#include <map>
#include <tuple>
#include <utility>
#include <vector>

namespace softgrain
{
  using dealii::Point;
  using dealii::Tensor;

  /// One contact: boundary node @p node of body @p body against wall @p wall, or
  /// (wall < 0) against the segment (segment, segment + 1) of body @p other at the
  /// parameter @p xi along it. @p normal points from the antagonist to the node.
  struct Contact
  {
    unsigned int    body = 0, node = 0;
    int             wall  = -1;
    unsigned int    other = 0, segment = 0;
    double          xi = 0;
    Tensor<1, 2>    normal;
    Eigen::Vector2d r = Eigen::Vector2d::Zero(); ///< impulse (normal, tangent) [N s/m]
    /// r / h of the step that produced it (normal, tangent) [N/m]: the force to use in
    /// stresses (the caller's next h may differ from the last step's)
    Eigen::Vector2d force = Eigen::Vector2d::Zero();
    double          gap   = 0; ///< at the end of the step [m]
    /// mortar: the reference length w_a of the node's row, so that force / weight is
    /// the nominal traction [m]; node to segment: 0
    double weight = 0;
    /// where its force acts at the end of the step (stresses): the node, or for a
    /// sample point of a face (points to curve) that point [m]
    Point<2> point;

    /// all of it (checkpoints)
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &body &node &wall &other &segment &xi &normal &r[0] & r[1] & force[0] &
          force[1] & gap &weight                       &point;
    }
  };

  /// One term of a contact's H: the velocity of boundary node (body, node) times
  /// the coefficient (1 for the contact's own node, minus a master weight otherwise).
  struct ContactTerm
  {
    unsigned int body = 0, node = 0;
    double       coefficient = 0;
    /// with ContactCandidate::pointwise_normals: the term's own direction n_k (not a
    /// unit vector), so that the contact's normal velocity is sum_k c_k n_k . v_k and
    /// its tangential one sum_k c_k t_k . v_k, t_k = n_k turned by +90 degrees;
    /// otherwise unused: every term moves along the contact's normal
    Tensor<1, 2> normal;
  };

  /// A contact found by the detection at the start of a step, with its linearised gap
  /// and the nodes whose velocities make its relative velocity.
  struct ContactCandidate
  {
    /// node to segment: the node, then up to four master nodes (the two ends of a
    /// segment, or the four vertices of a Catmull-Rom span); mortar: the 2k + 1 slave
    /// nodes of a node's faces and the master nodes of the faces they face; points to
    /// curve: the k + 1 nodes of the slave face and of the master face
    static constexpr unsigned int max_terms = 24;

    Contact contact;
    double  gap0 = 0; ///< g + h (1 - theta) dg/dt at the start: the gap offset [m]
    double  mu   = 0; ///< Coulomb coefficient [-]
    /// whether the terms carry their own normals (a mortar row against a curved
    /// master: the master normal under each quadrature point, so that a uniform
    /// multiplier is a uniform pressure on the curve, not on its chords)
    bool pointwise_normals = false;
    /// whether contact.node is a point of a face (points to curve: sample q of face f
    /// is f * points_per_face + q, the midpoint row between samples q and q + 1 is
    /// that + n_faces * points_per_face), whose terms are the face's nodes with
    /// N_b(xi) at the point
    bool        sample_point = false;
    unsigned    n_terms      = 0;
    ContactTerm terms[max_terms];

    /// The normal and tangential parts of sum_k c_k y_k, for a node quantity
    /// y_k = @p value(terms[k]) (a velocity or a position), each term along its own
    /// normal where pointwise_normals is set. (Without it the sum comes first, in the
    /// same order of operations as ever, so that node-to-segment runs do not change.)
    template <typename NodeValue>
    std::pair<double, double>
    normal_and_tangent(const NodeValue &value) const
    {
      const Tensor<1, 2> &n = contact.normal;
      if (!pointwise_normals)
        {
          Tensor<1, 2> y;
          for (unsigned int k = 0; k < n_terms; ++k)
            y += terms[k].coefficient * value(terms[k]);
          return {n * y, n[0] * y[1] - n[1] * y[0]};
        }
      double yn = 0, yt = 0;
      for (unsigned int k = 0; k < n_terms; ++k)
        {
          const Tensor<1, 2>  y  = terms[k].coefficient * value(terms[k]);
          const Tensor<1, 2> &nk = terms[k].normal;
          yn += nk * y;
          yt += nk[0] * y[1] - nk[1] * y[0];
        }
      return {yn, yt};
    }

    /// a row of boundary point @p point of body @p body against wall @p wall (its
    /// outward @p normal and Coulomb coefficient @p mu), with the gap offset @p gap0,
    /// without its terms
    static ContactCandidate
    against_wall(unsigned int        body,
                 unsigned int        point,
                 unsigned int        wall,
                 const Tensor<1, 2> &normal,
                 double              mu,
                 double              gap0);
    /// a row of boundary point @p point of body @p body against body @p other, at
    /// @p xi on its segment or face @p segment with the normal @p normal, without its
    /// terms
    static ContactCandidate
    against_body(unsigned int        body,
                 unsigned int        point,
                 unsigned int        other,
                 unsigned int        segment,
                 double              xi,
                 const Tensor<1, 2> &normal,
                 double              mu);

    /// the directions (normal, tangent) of term @p k
    std::pair<Tensor<1, 2>, Tensor<1, 2>>
    term_directions(const unsigned int k) const
    {
      const Tensor<1, 2> &n = pointwise_normals ? terms[k].normal : contact.normal;
      return {n, Tensor<1, 2>({-n[1], n[0]})};
    }
  };

  /// What identifies a contact from one step to the next (its warm start): the node,
  /// and its wall or its master body and segment.
  using ContactKey =
      std::tuple<unsigned int, unsigned int, int, unsigned int, unsigned int>;
  ContactKey
  contact_key(const Contact &c);

  /// A node and its antagonist: (body, node, wall), or (body, node, -1 - other body)
  /// for a node against another body (any of its segments).
  using NodeAntagonist = std::tuple<unsigned int, unsigned int, int>;
  NodeAntagonist
  node_antagonist(const Contact &c);

  /// Each candidate of @p from replaces the one of the same key in @p into, or is
  /// appended (in the order of @p from).
  void
  merge_by_key(std::vector<ContactCandidate>       &into,
               const std::vector<ContactCandidate> &from);

  /// The row (1 - @p weight) @p previous + @p weight @p next of two linearisations of
  /// one contact's gap (the same key): gap offsets and, per node, the vector
  /// coefficients c_k n_k blended, held as pointwise normals; the contact's normal and
  /// xi blended too. A repeated step's rows under-relaxed this way stop the period-two
  /// cycle of a node on a turning master segment (doc/contact.md, "Repeated and
  /// rejected steps"). @p weight = 1, or terms that would not fit: @p next itself.
  ContactCandidate
  blended_row(const ContactCandidate &previous,
              const ContactCandidate &next,
              double                  weight);

  /// The impulses of the last step by contact key: the warm start of the next.
  using WarmStart = std::map<ContactKey, Eigen::Vector2d>;
} // namespace softgrain
