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
    prm.leave_subsection();
  }

  void
  ContactDiscretisation::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Contact discretisation");
    method = prm.get("Method") == "mortar" ? Method::mortar : Method::node_to_segment;
    prm.leave_subsection();
  }
} // namespace softgrain
