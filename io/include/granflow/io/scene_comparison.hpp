#pragma once
// Comparisons of two scenes by the keys that matter for one purpose.
//
// Whether a continuum prediction is of a given scene: the two scenes agree in every key that
// changes the prediction, those the continuum reads (continuum/src/prediction.cpp): the channel's
// length, width, inclination and wall friction, the particles' count, diameter and
// polydispersity (they fix the height), and every [continuum] key (grid, solver, height, wall
// condition, regularisation, φ floor, breakdown policy). The DEM's own keys (base thickness,
// contact law, [run], [measure]) do not change it.
//
// Whether two scenes make the same DEM flow: they agree in every [channel] and [particles] key and
// in run.dt. They may differ in the seed (another run of the flow), the schedule (sets, set_time,
// waits, sample interval), the measurement and the continuum settings: two profiles of one run
// measured at different times (a quasi-steady state and the later steady one) are of one flow.
#include <string>
#include <vector>

#include "granflow/io/scene.hpp"

namespace granflow::io {

// Whether a dotted scene key ("channel.width") changes the continuum prediction.
bool changes_the_prediction(const std::string& key);

// The keys that change the prediction and differ, each as "KEY = B (not A)" in file order; an
// unset optional key reads "unset". Empty: a prediction of b is one of a.
std::vector<std::string> prediction_differences(const Scene& a, const Scene& b);

// Whether a dotted scene key changes the DEM flow; two scenes make the same flow when they agree
// in every such key.
bool changes_the_flow(const std::string& key);
bool same_flow(const Scene& a, const Scene& b);

}  // namespace granflow::io
