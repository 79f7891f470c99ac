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
        Patterns::Selection("mortar|node to segment"),
        "mortar: one constraint per slave boundary node, its gap and slip weighted by "
        "its shape function and integrated over its faces of the curved (mapped Q_k) "
        "boundary, against a wall or the curved boundary of the other body (the finer "
        "of a pair is the slave); node to segment: one constraint per boundary node "
        "against a wall or the polygon (or spline, Body contact/Master surface) "
        "through the other body's boundary nodes.");
    prm.declare_entry(
        "Multipliers",
        "standard",
        Patterns::Selection("standard|linear"),
        "Mortar: the multiplier of a slave node. standard: its shape function N_a "
        "(degree k over its faces); linear: the hat over the two polygon segments next "
        "to it (piecewise linear between the faces' support points; the same for k = "
        "1), whose rows reach over one node spacing instead of a face.");
    prm.leave_subsection();
  }

  void
  ContactDiscretisation::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Contact discretisation");
    method = prm.get("Method") == "mortar" ? Method::mortar : Method::node_to_segment;
    linear_multipliers = prm.get("Multipliers") == "linear";
    prm.leave_subsection();
  }
} // namespace softgrain
