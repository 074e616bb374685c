#include "granflow/fitting/order_closure.hpp"

#include "granflow/io/error.hpp"

namespace granflow::fitting {

const char* order_closure_form_name(OrderClosureForm form) {
  switch (form) {
    case OrderClosureForm::wall_nucleation: return "wall_nucleation";
    case OrderClosureForm::stress_ratio: return "stress_ratio";
  }
  return "unknown";
}

OrderClosureForm parse_order_closure_form(const std::string& name) {
  if (name == "wall_nucleation") return OrderClosureForm::wall_nucleation;
  if (name == "stress_ratio") return OrderClosureForm::stress_ratio;
  throw Error("unknown order closure form \"" + name + "\" (wall_nucleation or stress_ratio)", ErrorKind::bad_input);
}

}  // namespace granflow::fitting
