#pragma once
// The measurement frame of the native engine's current state: its flowing particles and every
// active contact (particle pairs once, base spheres, sidewalls), in the conventions of
// measurement_frame.hpp (force on i, branch x_i − x_partner).
#include "granflow/dem/measurement_frame.hpp"
#include "granflow/dem/simulation.hpp"

namespace granflow::dem {

// Fills frame (reusing its storage); contacts only when with_contacts.
void fill_frame(const Simulation& sim, bool with_contacts, MeasurementFrame& frame);

}  // namespace granflow::dem
