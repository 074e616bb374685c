// The scan of a scene's steady states of order and flow over β (pipeline/order_steady_state_scan.hpp)
// on the shipped disordered end case with the shipped continuum fit: one steady state well below
// the closure's threshold μ* (ordered) and well above it (disordered), the ordered one faster, and
// a file without a stress_ratio closure refused.
#include <gtest/gtest.h>

#include <string>

#include "granflow/io/error.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/pipeline/order_steady_state_scan.hpp"

namespace granflow::pipeline {
namespace {

const io::Scene& end_case() {
  static const io::Profiles p = io::read_profiles(GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.0001.h5");
  return p.scene;
}

TEST(OrderSteadyStateScan, OneStateFarFromTheThresholdOnEitherSide) {
  const fitting::RheologyFile file = fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json");
  ASSERT_TRUE(file.order_closure.has_value());
  // tan 22° = 0.40 and tan 28° = 0.53 on either side of the fitted μ* (0.49)
  const std::vector<SteadyStateRow> rows = scan_inclination(end_case(), file, {22.0, 28.0});
  ASSERT_EQ(rows.size(), 2u);
  for (const SteadyStateRow& r : rows) {
    ASSERT_TRUE(r.states.has_value()) << r.inclination_deg << ": " << r.failure;
    EXPECT_FALSE(r.states->two) << r.inclination_deg;
  }
  const auto centre_q6 = [](const continuum::Prediction& p) {
    const io::SectionMap& q6 = p.field.maps.at("q6");
    return q6(q6.rows() / 2, q6.cols() / 2);
  };
  EXPECT_GT(centre_q6(rows[0].states->from_disordered), centre_q6(rows[1].states->from_ordered) + 0.3)
      << "ordered at 22°, disordered at 28°, whatever the start";
  const std::string table = steady_state_table(rows);
  EXPECT_NE(table.find("| 22.00° | one |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 28.00° | one |"), std::string::npos) << table;
}

TEST(OrderSteadyStateScan, NeedsTheStressRatioClosure) {
  const fitting::RheologyFile table_one =
      fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json");
  try {
    scan_inclination(end_case(), table_one, {25.0});
    FAIL() << "Table I has no order closure";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_input);
  }
}

}  // namespace
}  // namespace granflow::pipeline
