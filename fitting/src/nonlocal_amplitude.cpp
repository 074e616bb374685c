#include "granflow/fitting/nonlocal_amplitude.hpp"

#include "granflow/io/error.hpp"

namespace granflow::fitting {

const char* name_of(AmplitudeOrderForm form) {
  return form == AmplitudeOrderForm::uniform ? "uniform" : "linear_q6";
}

AmplitudeOrderForm amplitude_order_form_named(const std::string& name) {
  if (name == "uniform") return AmplitudeOrderForm::uniform;
  if (name == "linear_q6") return AmplitudeOrderForm::linear_q6;
  throw Error("nonlocal amplitude form \"" + name + "\" is not one of uniform, linear_q6", ErrorKind::bad_input);
}

}  // namespace granflow::fitting
