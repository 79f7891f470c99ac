#include <softgrain/contact/body_contact.h>
#include <softgrain/contact/mortar_coupling.h>
#include <softgrain/contact/points_to_curve_detection.h>

#include <deal.II/base/quadrature_lib.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softgrain
{
  namespace
  {
    /// How far a smooth gap dips between two samples: g(t) on [0, 1], whose values
    /// at the ends are @p ga and @p gb, from @p gap(t) = (g(t), what goes with it).
    /// The parabola through g(0), g(1/2), g(1) gives a first guess of the lowest
    /// point, the parabola through the lowest point and its neighbours a second
    /// (skipped once a point lies @p depth below min(ga, gb)). Returns the lowest
    /// value met; @p lowest gets where it is.
    template <typename Gap>
    double
    interval_dip(const Gap   &gap,
                 const double ga,
                 const double gb,
                 const double depth,
                 double      &lowest)
    {
      // the vertex of the parabola through three points, or -1
      const auto vertex = [](const double t0,
                             const double g0,
                             const double t1,
                             const double g1,
                             const double t2,
                             const double g2) {
        const double p = (t1 - t0) * (g1 - g2), q = (t1 - t2) * (g1 - g0);
        const double denominator = p - q;
        if (!(std::abs(denominator) > 0))
          return -1.0;
        const double t = t1 - 0.5 * ((t1 - t0) * p - (t1 - t2) * q) / denominator;
        return t > 0 && t < 1 ? t : -1.0;
      };
      const double low   = std::min(ga, gb);
      const double g_mid = gap(0.5).first;
      double       best  = g_mid;
      lowest             = 0.5;
      const auto keep    = [&](const double t, const double g) {
        if (g < best)
          {
            best   = g;
            lowest = t;
          }
      };
      // a gap that is not convex between the samples does not dip below both
      const double t1 = vertex(0, ga, 0.5, g_mid, 1, gb);
      if (t1 > 0 && ga + gb - 2 * g_mid > 0 && best >= low - depth)
        {
          const double g1 = gap(t1).first;
          keep(t1, g1);
          // the parabola through the lowest of the four points and its neighbours
          const double ts[4]   = {0, std::min(t1, 0.5), std::max(t1, 0.5), 1};
          const double gs[4]   = {ga, t1 < 0.5 ? g1 : g_mid, t1 < 0.5 ? g_mid : g1, gb};
          const unsigned int m = gs[1] <= gs[2] ? 1 : 2;
          const double       t2 =
              vertex(ts[m - 1], gs[m - 1], ts[m], gs[m], ts[m + 1], gs[m + 1]);
          if (t2 > 0 && best >= low - depth)
            keep(t2, gap(t2).first);
        }
      return best;
    }

    /// The row of a dip at @p lowest (in [0, 1] between two samples): the nearest of
    /// the fixed points r / (rows + 1), r = 1 ... rows, of the interval. A row at the
    /// lowest point itself chased it from step to step (the pressed lens moved, and
    /// steps rocked); one row at the middle missed a lens that sat near one sample (9
    /// disks, 5 points per face: a corner of one body 4e-3 d inside the next, the
    /// middle 3e-3 d outside).
    unsigned int
    dip_row(const double lowest)
    {
      const unsigned int n = PointsToCurveDetection::dip_rows_per_interval;
      const long         r = std::lround(lowest * (n + 1));
      return static_cast<unsigned int>(std::clamp<long>(r, 1, n)) - 1;
    }
    double
    dip_row_position(const unsigned int row)
    {
      return (row + 1.0) / (PointsToCurveDetection::dip_rows_per_interval + 1);
    }

    /// Calls @p add_row(r) for the rows of an interval whose gap dips @p dip below
    /// the lower sample (at @p lowest): the row nearest the lowest point where the dip
    /// is deeper than @p depth; a row that carried force in the last step (@p kept)
    /// while its interval dips at all, down to @p depth above the lower sample
    /// (without this margin a row that closed its dip went, and came back with it:
    /// steps rocked); the @p must rows always.
    template <typename AddRow>
    void
    for_each_dip_row(const double  dip,
                     const double  depth,
                     const double  lowest,
                     const bool   *must,
                     const bool   *kept,
                     const AddRow &add_row)
    {
      const unsigned int n      = PointsToCurveDetection::dip_rows_per_interval;
      const unsigned int chosen = dip < -depth ? dip_row(lowest) : n;
      for (unsigned int r = 0; r < n; ++r)
        if (r == chosen || must[r] || (kept[r] && dip < depth))
          add_row(r);
    }
  } // namespace

  PointsToCurveDetection::PointsToCurveDetection(const Settings &settings_)
      : settings(settings_)
  {
    // the Gauss-Lobatto points of n + 1 points without xi = 1: each vertex once
    const dealii::QGaussLobatto<1> points(settings.points_per_face + 1);
    for (unsigned int q = 0; q < points.size(); ++q)
      if (points.point(q)[0] < 1 - 1e-12)
        sample_xi.push_back(points.point(q)[0]);
    std::sort(sample_xi.begin(), sample_xi.end());
  }

  void
  PointsToCurveDetection::add_wall_candidates(
      const std::vector<BoundaryKinematics> &bodies,
      const unsigned int                     b,
      const std::vector<RigidWall>          &walls,
      const std::vector<double>             &wall_reach,
      const double                           h,
      const std::set<NodeAntagonist>        &forced,
      const std::set<NodeAntagonist>        &held,
      std::vector<ContactCandidate>         &candidates) const
  {
    const BoundaryCurve         &curve     = *bodies[b].curve;
    const std::vector<Point<2>> &x         = bodies[b].position;
    const unsigned int           n_q       = sample_xi.size();
    const unsigned int           k         = curve.degree();
    const unsigned int           n_samples = curve.n_faces() * n_q;
    // the point xi of face f: where it is, how fast it moves, its weights N_a(xi)
    struct FacePoint
    {
      double       xi = 0, N[16];
      Point<2>     p;
      Tensor<1, 2> v;
    };
    const auto at = [&](const unsigned int f, const double xi) {
      FacePoint fp;
      fp.xi = xi;
      double dN[16];
      curve.shape(xi, fp.N, dN);
      for (unsigned int a = 0; a <= k; ++a)
        {
          fp.p += fp.N[a] * x[curve.face(f)[a]];
          fp.v += fp.N[a] * bodies[b].velocity[curve.face(f)[a]];
        }
      return fp;
    };
    const auto add = [&](const unsigned int f,
                         const FacePoint   &fp,
                         const unsigned int point,
                         const unsigned int w,
                         const bool         must) {
      const double g    = walls[w].gap(fp.p);
      const double rate = walls[w].normal * fp.v - walls[w].velocity;
      if (!must && g >= wall_reach[w] + 2 * h * std::max(-rate, 0.0))
        return;
      ContactCandidate c =
          ContactCandidate::against_wall(b,
                                         point,
                                         w,
                                         walls[w].normal,
                                         walls[w].friction,
                                         g + h * (1 - settings.theta) * rate);
      c.sample_point = true;
      c.n_terms      = k + 1;
      for (unsigned int a = 0; a <= k; ++a)
        c.terms[a] = {b, curve.face(f)[a], fp.N[a], {}};
      candidates.push_back(c);
    };
    for (unsigned int f = 0; f < curve.n_faces(); ++f)
      {
        std::vector<FacePoint> samples;
        for (unsigned int q = 0; q <= n_q; ++q)
          samples.push_back(at(f, q < n_q ? sample_xi[q] : 1.0));
        for (unsigned int q = 0; q < n_q; ++q)
          for (unsigned int w = 0; w < walls.size(); ++w)
            add(f,
                samples[q],
                f * n_q + q,
                w,
                forced.count({b, f * n_q + q, static_cast<int>(w)}) > 0);
        // a row at the middle of two samples where the face dips below them
        if (!settings.midpoint_rows)
          continue;
        for (unsigned int w = 0; w < walls.size(); ++w)
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const unsigned int first =
                  n_samples + (f * n_q + q) * dip_rows_per_interval;
              const int wall = static_cast<int>(w);
              bool      must[dip_rows_per_interval], kept[dip_rows_per_interval];
              bool      any_must = false;
              for (unsigned int r = 0; r < dip_rows_per_interval; ++r)
                {
                  must[r] = forced.count({b, first + r, wall}) > 0;
                  kept[r] = held.count({b, first + r, wall}) > 0;
                  any_must |= must[r];
                }
              const double ga = walls[w].gap(samples[q].p),
                           gb = walls[w].gap(samples[q + 1].p);
              if (!any_must && std::min(ga, gb) >= wall_reach[w] + settings.dip_depth)
                continue;
              const double xa = samples[q].xi, xb = samples[q + 1].xi;
              double       lowest = 0.5;
              const double best   = interval_dip(
                  [&](const double t) {
                    FacePoint fp = at(f, xa + t * (xb - xa));
                    return std::make_pair(walls[w].gap(fp.p), fp);
                  },
                  ga,
                  gb,
                  settings.dip_depth,
                  lowest);
              for_each_dip_row(best - std::min(ga, gb),
                               settings.dip_depth,
                               lowest,
                               must,
                               kept,
                               [&](const unsigned int r) {
                                 add(f,
                                     at(f, xa + dip_row_position(r) * (xb - xa)),
                                     first + r,
                                     w,
                                     must[r]);
                               });
            }
      }
  }

  void
  PointsToCurveDetection::add_body_candidates(const PairSearch             &search,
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
    const unsigned int           n_q = sample_xi.size();
    const unsigned int           ks = slave.degree(), km = master.degree();
    const unsigned int           n_samples = slave.n_faces() * n_q;
    const double                 trusted   = settings.trusted_depth;
    auto                         box       = box_j;
    box.extend(reach);
    const bool any_forced = !forced.empty();
    const int  antagonist = -1 - static_cast<int>(j);
    // the point xi of a slave face against the master curve: its closest point there
    // (on master face `face`, at eta, with the outward normal n) and its gap
    struct CurvePoint
    {
      double       xi = 0, N[16];
      Point<2>     p;
      Tensor<1, 2> v, tangent, n;
      unsigned int face = 0;
      double       eta = 0, gap = std::numeric_limits<double>::infinity();
      /// whether its outward normal faces the master's
      bool facing = false;
    };
    // on the face of the closest polygon segment or one of its two neighbours
    const auto at = [&](const unsigned int f, const double xi) {
      CurvePoint cp;
      cp.xi             = xi;
      const auto &nodes = slave.face(f);
      double      dN[16];
      slave.shape(xi, cp.N, dN);
      for (unsigned int a = 0; a <= ks; ++a)
        {
          cp.p += cp.N[a] * xs[nodes[a]];
          cp.v += cp.N[a] * bodies[i].velocity[nodes[a]];
          cp.tangent += dN[a] * xs[nodes[a]];
        }
      const unsigned int face0 =
          master.face_of_segment(BodyContact::project_on_polygon(cp.p, xm).segment);
      double distance = std::numeric_limits<double>::max();
      for (const unsigned int g : {face0 + master.n_faces() - 1, face0, face0 + 1})
        {
          const auto [eta, d2] = master.closest_point(g % master.n_faces(), cp.p, xm);
          if (d2 < distance)
            {
              distance = d2;
              cp.eta   = eta;
              cp.face  = g % master.n_faces();
            }
        }
      cp.n   = master.normal(cp.face, cp.eta, xm);
      cp.gap = cp.n * (cp.p - master.point(cp.face, cp.eta, xm));
      // facing surfaces only: the slave's outward normal against the master's
      const Tensor<1, 2> n_s({cp.tangent[1], -cp.tangent[0]});
      cp.facing = n_s * cp.n <= -MortarRow::facing_cosine * n_s.norm();
      return cp;
    };
    // the row of a point, if it is a candidate
    const auto add = [&](const unsigned int f,
                         const CurvePoint  &cp,
                         const unsigned int point,
                         const bool         must) {
      // too deep to be trusted, whichever way it faces (as for the node rows)
      if (cp.gap <= -trusted)
        {
          if (too_deep)
            *too_deep = std::max(*too_deep, -cp.gap);
          return;
        }
      if (!must && !cp.facing)
        return;
      if (!must && cp.gap >= reach)
        return;
      double M[16], dM[16];
      master.shape(cp.eta, M, dM);
      const auto  &master_nodes = master.face(cp.face);
      Tensor<1, 2> v_rel        = cp.v;
      for (unsigned int c = 0; c <= km; ++c)
        v_rel -= M[c] * bodies[j].velocity[master_nodes[c]];
      if (!must && cp.gap >= alert + 2 * h * std::max(-(cp.n * v_rel), 0.0))
        return;
      const auto      &nodes = slave.face(f);
      ContactCandidate c     = ContactCandidate::against_body(
          i, point, j, cp.face, cp.eta, cp.n, settings.friction);
      c.sample_point = true;
      c.n_terms      = 0;
      for (unsigned int a = 0; a <= ks; ++a)
        c.terms[c.n_terms++] = {i, nodes[a], cp.N[a], {}};
      for (unsigned int b = 0; b <= km; ++b)
        c.terms[c.n_terms++] = {j, master_nodes[b], -M[b], {}};
      c.gap0 = cp.gap + h * (1 - settings.theta) * (cp.n * v_rel);
      candidates.push_back(c);
    };
    const bool              dips = settings.midpoint_rows;
    std::vector<CurvePoint> samples(n_q + 1);
    for (unsigned int f = 0; f < slave.n_faces(); ++f)
      {
        const auto &nodes = slave.face(f);
        // a face whose curve's box misses the master curve's has no point within reach
        // (the nodes' box is not enough: the curve bulges beyond it)
        if (!any_forced && box.get_neighbor_type(face_boxes[i][f]) ==
                               dealii::NeighborType::not_neighbors)
          continue;
        for (unsigned int q = 0; q <= n_q; ++q)
          {
            samples[q].gap    = std::numeric_limits<double>::infinity();
            samples[q].facing = false;
            const double xi   = q < n_q ? sample_xi[q] : 1.0;
            const bool   must =
                q < n_q && any_forced && forced.count({i, f * n_q + q, antagonist}) > 0;
            // the face's end (the next face's first sample) only for the dips
            if (q == n_q && !dips)
              break;
            Point<2> p;
            {
              double N[16], dN[16];
              slave.shape(xi, N, dN);
              for (unsigned int a = 0; a <= ks; ++a)
                p += N[a] * xs[nodes[a]];
            }
            if (!must && !box.point_inside(p))
              continue;
            samples[q] = at(f, xi);
            if (q < n_q)
              add(f, samples[q], f * n_q + q, must);
          }
        // a row at the middle of two samples of the face where the curves cross
        // between them: two convex curves pressed together with their closest points
        // between the samples overlap in a lens whose ends the samples hold
        if (!dips)
          continue;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const double ga = samples[q].gap, gb = samples[q + 1].gap;
            // between two points that face the master, neither too deep nor too far
            if (!(samples[q].facing && samples[q + 1].facing) ||
                std::max(ga, gb) >= trusted || std::min(ga, gb) <= -trusted)
              continue;
            const unsigned int first = n_samples + (f * n_q + q) * dip_rows_per_interval;
            bool               must[dip_rows_per_interval], kept[dip_rows_per_interval];
            bool               any_must = false;
            for (unsigned int r = 0; r < dip_rows_per_interval; ++r)
              {
                must[r] = any_forced && forced.count({i, first + r, antagonist}) > 0;
                kept[r] = !held.empty() && held.count({i, first + r, antagonist}) > 0;
                any_must |= must[r];
              }
            if (!any_must && std::min(ga, gb) >= reach + settings.dip_depth)
              continue;
            const double xa = samples[q].xi, xb = samples[q + 1].xi;
            const auto   gap_at = [&](const double t) {
              const CurvePoint cp = at(f, xa + t * (xb - xa));
              return std::make_pair(cp.gap, cp);
            };
            double       lowest = 0.5;
            const double best = interval_dip(gap_at, ga, gb, settings.dip_depth, lowest);
            for_each_dip_row(
                best - std::min(ga, gb),
                settings.dip_depth,
                lowest,
                must,
                kept,
                [&](const unsigned int r) {
                  add(f, at(f, xa + dip_row_position(r) * (xb - xa)), first + r, must[r]);
                });
          }
      }
  }
} // namespace softgrain
