#include <softgrain/contact/contact_discretisation.h>

namespace softgrain
{
  void
  ContactDiscretisation::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Contact discretisation");
    prm.declare_entry(
        "Method",
        "node to segment",
        Patterns::Selection("mortar|node to segment|points to curve"),
        "mortar: one constraint per slave boundary node, its gap and slip weighted by "
        "its shape function and integrated over its faces of the curved (mapped Q_k) "
        "boundary, against a wall or the curved boundary of the other body (the finer "
        "of a pair is the slave); node to segment: one constraint per boundary node "
        "against a wall or the polygon (or spline, Body contact/Master surface) "
        "through the other body's boundary nodes; points to curve: one constraint per "
        "sample point of every face of the curved boundary (Points per face) against "
        "a wall or the closest point of the other body's curved boundary, both ways "
        "with Body contact/Two passes, and midpoint rows where the gap dips between "
        "them (Gauss-point-to-segment on the curves; Body contact/Master surface does "
        "not apply to it, nor to mortar; with Time integration/Maximum penetration = "
        "1e-4 and Contact solver/Active set = proximal, as in "
        "prm/isotropic_compression_curved.prm).");
    prm.declare_entry(
        "Multipliers",
        "standard",
        Patterns::Selection("standard|linear"),
        "Mortar: the multiplier of a slave node. standard: its shape function N_a "
        "(degree k over its faces); linear: the hat over the two polygon segments next "
        "to it (piecewise linear between the faces' support points; the same for k = "
        "1), whose rows reach over one node spacing instead of a face.");
    prm.declare_entry("Points per face",
                      "6",
                      Patterns::Integer(1, 16),
                      "Points to curve: the sample points of a face, the Gauss-Lobatto "
                      "points of this many + 1 on the face without its end (each vertex "
                      "once; for Q2, an even number holds its support points) [-].");
    prm.declare_entry(
        "Midpoint rows",
        "true",
        Patterns::Bool(),
        "Points to curve: where the gap between two neighbouring sample points of a "
        "face dips more than half of Time integration/Maximum penetration below both "
        "(two curves pressed together between the samples: a lens whose ends the "
        "samples hold), a row at the fixed point (a quarter, the middle or three "
        "quarters of the interval) nearest its lowest point. A row stays while it "
        "carries force and the interval's lowest point is no more than that above the "
        "lower sample.");
    prm.leave_subsection();
  }

  void
  ContactDiscretisation::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Contact discretisation");
    const std::string name = prm.get("Method");
    method                 = name == "mortar"            ? Method::mortar
                             : name == "points to curve" ? Method::points_to_curve
                                                         : Method::node_to_segment;
    points_per_face        = prm.get_integer("Points per face");
    linear_multipliers     = prm.get("Multipliers") == "linear";
    midpoint_rows          = prm.get_bool("Midpoint rows");
    prm.leave_subsection();
  }
} // namespace softgrain
