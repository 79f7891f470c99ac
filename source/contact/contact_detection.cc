#include <softgrain/contact/broad_phase.h>
#include <softgrain/contact/contact_detection.h>
#include <softgrain/contact/mortar_coupling.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace softgrain
{
  double
  ContactDetection::trusted_depth() const
  {
    return std::max(settings.alert_distance,
                    trusted_depth_fraction * settings.length_scale);
  }

  ContactDetection::ContactDetection(const Settings &settings_)
      : settings(settings_)
  {
    if (settings.discretisation.points_to_curve())
      points_to_curve.emplace(
          PointsToCurveDetection::Settings{settings.theta,
                                           settings.alert_distance,
                                           trusted_depth(),
                                           // a dip shallower than half the
                                           // penetration a step may end with needs
                                           // no row
                                           0.5 * settings.maximum_penetration,
                                           settings.body_contact.friction,
                                           settings.discretisation.points_per_face,
                                           settings.discretisation.midpoint_rows});
  }

  std::vector<ContactCandidate>
  ContactDetection::detect(const std::vector<BoundaryKinematics> &bodies,
                           const std::vector<RigidWall>          &walls,
                           const std::vector<double>             &wall_force,
                           const double                           h,
                           const std::set<NodeAntagonist>        &forced,
                           double                                *too_deep,
                           const std::set<NodeAntagonist>        &held) const
  {
    if (too_deep)
      *too_deep = 0;
    std::vector<ContactCandidate> candidates;
    add_wall_candidates(bodies, walls, wall_force, h, forced, held, candidates);
    if (!settings.body_contact.enabled || bodies.size() < 2)
      return candidates;

    // broad phase on the boxes of the boundary polygons (node to segment), or of the
    // curves (points to curve, mortar: a face bulges beyond its nodes' box)
    const bool curved =
        settings.discretisation.points_to_curve() || settings.discretisation.mortar();
    std::vector<dealii::BoundingBox<2>>              boxes;
    std::vector<std::vector<dealii::BoundingBox<2>>> face_boxes(curved ? bodies.size()
                                                                       : 0);
    double                                           fastest = 0; // node speed [m/s]
    for (unsigned int b = 0; b < bodies.size(); ++b)
      {
        const BoundaryKinematics &body = bodies[b];
        for (const auto &v : body.velocity)
          fastest = std::max(fastest, v.norm());
        if (!curved)
          {
            boxes.emplace_back(body.position);
            continue;
          }
        for (unsigned int f = 0; f < body.curve->n_faces(); ++f)
          face_boxes[b].push_back(body.curve->face_box(f, body.position));
        boxes.push_back(face_boxes[b][0]);
        for (const auto &face : face_boxes[b])
          boxes.back().merge_with(face);
      }
    // two nodes approaching each other at most at 2 x fastest, over twice the step
    const double reach = settings.alert_distance + 4 * h * fastest;
    auto         pairs = overlapping_pairs(boxes, reach);
    // a forced pair is a candidate whatever its gap, also where the broad phase does
    // not pair its bodies (after the broad phase's pairs: their order is unchanged)
    for (const auto &[body, node, antagonist] : forced)
      if (antagonist < 0)
        {
          const unsigned int                          other = -1 - antagonist;
          const std::pair<unsigned int, unsigned int> pair(std::min(body, other),
                                                           std::max(body, other));
          if (std::find(pairs.begin(), pairs.end(), pair) == pairs.end())
            pairs.push_back(pair);
        }
    const PairSearch search{
        bodies, h, reach, forced, held, too_deep, candidates, face_boxes};
    // mortar: the finer boundary of a pair is the slave (its nodes carry the
    // multipliers), the lower index on a tie; one pass, no master/slave bias to undo
    for (const auto &[i, j] : pairs)
      {
        if (settings.discretisation.points_to_curve())
          {
            points_to_curve->add_body_candidates(search, i, j, boxes[j]);
            if (settings.body_contact.two_passes)
              points_to_curve->add_body_candidates(search, j, i, boxes[i]);
            continue;
          }
        if (settings.discretisation.mortar())
          {
            const bool j_finer = bodies[j].curve->mean_face_length() <
                                 bodies[i].curve->mean_face_length() * (1 - 1e-9);
            const unsigned int slave = j_finer ? j : i, master = j_finer ? i : j;
            add_mortar_candidates(search, slave, master, boxes[master]);
            continue;
          }
        add_body_candidates(search, i, j, boxes[j]);
        if (settings.body_contact.two_passes)
          add_body_candidates(search, j, i, boxes[i]);
      }
    return candidates;
  }

  void
  ContactDetection::add_wall_candidates(const std::vector<BoundaryKinematics> &bodies,
                                        const std::vector<RigidWall>          &walls,
                                        const std::vector<double>             &wall_force,
                                        const double                           h,
                                        const std::set<NodeAntagonist>        &forced,
                                        const std::set<NodeAntagonist>        &held,
                                        std::vector<ContactCandidate> &candidates) const
  {
    const double alert = settings.alert_distance;
    // a wall that may approach by more than the alert distance during the step (a
    // light pressure wall, a fast velocity wall) widens its own search
    std::vector<double> wall_reach(walls.size(), alert);
    for (unsigned int w = 0; w < walls.size(); ++w)
      {
        const RigidWall &wall     = walls[w];
        double           approach = std::max(wall.velocity, 0.0);
        // free flight only where the contacts of the last step did not hold the wall
        if (wall.mode == RigidWall::Mode::pressure &&
            wall_force[w] < held_wall_fraction * wall.applied_force())
          approach += h * wall.applied_force() / wall.mass;
        else if (wall.mode == RigidWall::Mode::velocity)
          approach = std::max(wall.prescribed_velocity(h), 0.0);
        wall_reach[w] += h * approach;
      }
    if (settings.discretisation.points_to_curve())
      {
        for (unsigned int b = 0; b < bodies.size(); ++b)
          points_to_curve->add_wall_candidates(
              bodies, b, walls, wall_reach, h, forced, held, candidates);
        return;
      }
    for (unsigned int b = 0; b < bodies.size(); ++b)
      for (unsigned int a = 0; a < bodies[b].position.size(); ++a)
        {
          const bool          mortar = settings.discretisation.mortar();
          const Point<2>     &x      = bodies[b].position[a];
          const Tensor<1, 2> &v      = bodies[b].velocity[a];
          for (unsigned int w = 0; w < walls.size(); ++w)
            {
              // mortar: the point and velocity of the node's row, whose gap against
              // the plane is the weighted gap int N_a g dS / w_a
              double g = walls[w].gap(x), rate = walls[w].normal * v - walls[w].velocity;
              MortarRow row;
              if (mortar)
                {
                  row = mortar_wall_row(
                      *bodies[b].curve, bodies[b].position, a, walls[w].normal);
                  if (row.empty())
                    continue;
                  Point<2>     x_row;
                  Tensor<1, 2> v_row;
                  for (const auto &[node, coefficient] : row.slave)
                    {
                      x_row += coefficient * bodies[b].position[node];
                      v_row += coefficient * bodies[b].velocity[node];
                    }
                  g    = walls[w].gap(x_row);
                  rate = walls[w].normal * v_row - walls[w].velocity;
                }
              if (g < wall_reach[w] + 2 * h * std::max(-rate, 0.0) ||
                  forced.count({b, a, static_cast<int>(w)}) > 0)
                {
                  ContactCandidate c =
                      ContactCandidate::against_wall(b,
                                                     a,
                                                     w,
                                                     walls[w].normal,
                                                     walls[w].friction,
                                                     g + h * (1 - settings.theta) * rate);
                  c.n_terms  = 1;
                  c.terms[0] = {b, a, 1.0, {}};
                  if (mortar)
                    {
                      c.contact.weight = row.weight;
                      c.n_terms        = 0;
                      for (const auto &[node, coefficient] : row.slave)
                        c.terms[c.n_terms++] = {b, node, coefficient, {}};
                    }
                  candidates.push_back(c);
                }
            }
        }
  }

  void
  ContactDetection::add_body_candidates(const PairSearch             &search,
                                        const unsigned int            i,
                                        const unsigned int            j,
                                        const dealii::BoundingBox<2> &box_j) const
  {
    // plain references: a lambda may not capture structured bindings in C++17
    const auto                  &bodies     = search.bodies;
    const auto                  &h          = search.h;
    const auto                  &reach      = search.reach;
    const auto                  &forced     = search.forced;
    const auto                  &too_deep   = search.too_deep;
    auto                        &candidates = search.candidates;
    const double                 alert      = settings.alert_distance;
    const std::vector<Point<2>> &polygon    = bodies[j].position;
    const unsigned int           n_j        = polygon.size();
    // a node deeper than a tenth of the body size is not a contact we can trust (it
    // may be nearer another side of the polygon); not the alert distance, which may
    // be smaller than one step's penetration at high pressure
    const double trusted = trusted_depth();
    auto         box     = box_j;
    box.extend(reach);
    for (unsigned int a = 0; a < bodies[i].position.size(); ++a)
      {
        const Point<2> &x = bodies[i].position[a];
        const bool      must =
            !forced.empty() && forced.count({i, a, -1 - static_cast<int>(j)}) > 0;
        if (!must && !box.point_inside(x))
          continue;
        // the master points and their weights: the segment's ends, or the four spline
        // vertices s - 1 .. s + 2
        BodyContact::SplineProjection p;
        unsigned int                  n_master = 2, master[4];
        if (settings.body_contact.spline_surface)
          {
            p        = BodyContact::project_on_spline(x, polygon);
            n_master = 4;
            for (unsigned int k = 0; k < 4; ++k)
              master[k] = (p.segment + n_j - 1 + k) % n_j;
          }
        else
          {
            static_cast<BodyContact::Projection &>(p) =
                BodyContact::project_on_polygon(x, polygon);
            master[0]    = p.segment;
            master[1]    = (p.segment + 1) % n_j;
            p.weights[0] = 1 - p.xi;
            p.weights[1] = p.xi;
          }
        if (p.gap <= -trusted && too_deep)
          *too_deep = std::max(*too_deep, -p.gap);
        const auto add = [&](const BodyContact::SplineProjection &p,
                             const unsigned int                  *master,
                             const unsigned int                   n_master) {
          if ((!must && p.gap >= reach) || p.gap <= -trusted)
            return;
          Tensor<1, 2> v_rel = bodies[i].velocity[a];
          for (unsigned int k = 0; k < n_master; ++k)
            v_rel -= p.weights[k] * bodies[j].velocity[master[k]];
          if (!must && p.gap >= alert + 2 * h * std::max(-(p.normal * v_rel), 0.0))
            return;
          ContactCandidate c = ContactCandidate::against_body(
              i, a, j, p.segment, p.xi, p.normal, settings.body_contact.friction);
          c.n_terms  = 1 + n_master;
          c.terms[0] = {i, a, 1.0, {}};
          for (unsigned int k = 0; k < n_master; ++k)
            c.terms[1 + k] = {j, master[k], -p.weights[k], {}};
          c.gap0 = p.gap + h * (1 - settings.theta) * (p.normal * v_rel);
          candidates.push_back(c);
        };
        add(p, master, n_master);
        // at a reflex vertex of the polygon (a notch, typically pressed in by this very
        // node) the node must stay outside both segments: with the nearer one alone it
        // slid along that line into the other (0.1 d inside in one step at P/E = 0.5)
        if (settings.body_contact.spline_surface)
          continue;
        const unsigned int vertex = p.xi < 0.5 ? p.segment : (p.segment + 1) % n_j;
        if (!BodyContact::is_reflex_vertex(polygon, vertex))
          continue;
        const unsigned int other_segment =
            p.xi < 0.5 ? (p.segment + n_j - 1) % n_j : vertex;
        BodyContact::SplineProjection q;
        static_cast<BodyContact::Projection &>(q) =
            BodyContact::project_on_segment(x, polygon, other_segment);
        const unsigned int other_master[2] = {other_segment, (other_segment + 1) % n_j};
        q.weights[0]                       = 1 - q.xi;
        q.weights[1]                       = q.xi;
        add(q, other_master, 2);
      }
  }

  void
  ContactDetection::add_mortar_candidates(const PairSearch             &search,
                                          const unsigned int            i,
                                          const unsigned int            j,
                                          const dealii::BoundingBox<2> &box_j) const
  {
    const auto &[bodies, h, reach, forced, held, too_deep, candidates, face_boxes] =
        search;
    const double                 alert  = settings.alert_distance;
    const BoundaryCurve         &slave  = *bodies[i].curve;
    const BoundaryCurve         &master = *bodies[j].curve;
    const std::vector<Point<2>> &xs = bodies[i].position, &xm = bodies[j].position;
    const double                 trusted = trusted_depth();
    auto                         box     = box_j;
    box.extend(reach);
    // the closest polygon segment of each slave node, computed when first needed: it
    // says which master faces the node's faces may face
    std::vector<char>                    projected(xs.size(), 0);
    std::vector<BodyContact::Projection> projection(xs.size());
    const auto project = [&](const unsigned int b) -> const BodyContact::Projection & {
      if (!projected[b])
        {
          projection[b] = BodyContact::project_on_polygon(xs[b], xm);
          projected[b]  = 1;
        }
      return projection[b];
    };
    for (unsigned int a = 0; a < xs.size(); ++a)
      {
        const bool must =
            !forced.empty() && forced.count({i, a, -1 - static_cast<int>(j)}) > 0;
        bool near = must;
        for (const auto &[f, local] : slave.faces_of(a))
          near = near || box.get_neighbor_type(face_boxes[i][f]) !=
                             dealii::NeighborType::not_neighbors;
        if (!near)
          continue;
        // the nearest polygon gap over the support of psi_a, and the master faces
        // (with their neighbours) that its nodes face
        double                    nearest = std::numeric_limits<double>::max();
        std::vector<unsigned int> faces;
        for (const auto &[f, local] : slave.faces_of(a))
          for (const unsigned int b : slave.face(f))
            {
              const auto        &p    = project(b);
              const unsigned int face = master.face_of_segment(p.segment);
              nearest                 = std::min(nearest, p.gap);
              for (const unsigned int g : {face + master.n_faces() - 1, face, face + 1})
                faces.push_back(g % master.n_faces());
            }
        std::sort(faces.begin(), faces.end());
        faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
        if (project(a).gap <= -trusted)
          {
            if (too_deep)
              *too_deep = std::max(*too_deep, -project(a).gap);
            continue;
          }
        // the curves may be nearer than the polygons by the faces' bulges
        double bulge = 0;
        if (!must && nearest >= reach)
          {
            for (const auto &[f, local] : slave.faces_of(a))
              bulge = std::max(bulge, slave.face_bulge(f, xs));
            double master_bulge = 0;
            for (const unsigned int g : faces)
              master_bulge = std::max(master_bulge, master.face_bulge(g, xm));
            bulge += master_bulge;
          }
        if (!must && nearest >= reach + bulge)
          continue;
        const MortarRow row = mortar_row(slave, xs, a, master, xm, faces);
        if (row.empty())
          continue;
        // the rate of the weighted gap
        double rate = 0;
        for (const auto &[b, d] : row.slave_normals)
          rate += d * bodies[i].velocity[b];
        for (const auto &[b, m] : row.master_normals)
          rate -= m * bodies[j].velocity[b];
        if (!must && row.gap >= alert + 2 * h * std::max(-rate, 0.0))
          continue;
        const std::size_t n_terms = row.slave_normals.size() + row.master_normals.size();
        if (n_terms > ContactCandidate::max_terms)
          throw std::runtime_error(
              "mortar contact: the row of node " + std::to_string(a) + " of body " +
              std::to_string(i) + " has " + std::to_string(n_terms) +
              " nodes, more than " + std::to_string(ContactCandidate::max_terms) +
              " (a master mesh much finer than the slave's)");
        ContactCandidate c;
        c.contact.body      = i;
        c.contact.node      = a;
        c.contact.wall      = -1;
        c.contact.other     = j;
        c.contact.segment   = 0; // one row per slave node and master body
        c.contact.normal    = row.normal;
        c.contact.weight    = row.weight;
        c.mu                = settings.body_contact.friction;
        c.pointwise_normals = true;
        c.n_terms           = 0;
        for (const auto &[b, d] : row.slave_normals)
          c.terms[c.n_terms++] = {i, b, 1.0, d};
        for (const auto &[b, m] : row.master_normals)
          c.terms[c.n_terms++] = {j, b, -1.0, m};
        c.gap0 = row.gap + h * (1 - settings.theta) * rate;
        candidates.push_back(c);
      }
  }
} // namespace softgrain
