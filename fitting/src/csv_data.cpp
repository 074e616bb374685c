#include "granflow/fitting/csv_data.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>

#include "granflow/io/error.hpp"
#include "granflow/io/text_file.hpp"

namespace granflow::fitting {
namespace {

struct Column {
  const char* name;
  double FitBin::*value;                 // a required column
  std::optional<double> FitBin::*spread; // or an optional std column
};
constexpr Column kColumns[] = {{"I", &FitBin::I, nullptr},          {"mu", &FitBin::mu, nullptr},
                               {"phi", &FitBin::phi, nullptr},      {"q6", &FitBin::q6, nullptr},
                               {"mu_std", nullptr, &FitBin::mu_std}, {"phi_std", nullptr, &FitBin::phi_std}};

std::string_view trim(std::string_view s) {
  const char* blanks = " \t\r";
  std::size_t first = s.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(blanks) - first + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

bool skipped(std::string_view line) {
  std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

FitData parse_csv_data(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  long line_number = 0;
  // Header: which of kColumns each field is.
  std::vector<const Column*> layout;
  while (std::getline(in, line)) {
    ++line_number;
    if (skipped(line)) continue;
    for (std::string_view name : split(line)) {
      const Column* found = nullptr;
      for (const Column& c : kColumns)
        if (name == c.name) found = &c;
      if (!found)
        throw Error(source + ":" + std::to_string(line_number) + ": unknown column '" + std::string(name) +
                    "' (the header names I, mu, phi, q6 and optionally mu_std, phi_std)");
      for (const Column* c : layout)
        if (c == found) throw Error(source + ":" + std::to_string(line_number) + ": column '" + std::string(name) + "' appears twice");
      layout.push_back(found);
    }
    break;
  }
  if (layout.empty()) throw Error(source + ": empty CSV file (expected a header I,mu,phi,q6[,mu_std,phi_std])");
  for (const Column& c : kColumns) {
    bool present = false;
    for (const Column* l : layout) present = present || l == &c;
    if (c.value && !present)
      throw Error(source + ":" + std::to_string(line_number) + ": the header has no column '" + c.name +
                  "' (required: I, mu, phi, q6)");
  }

  FitData bins;
  while (std::getline(in, line)) {
    ++line_number;
    if (skipped(line)) continue;
    const std::string where = source + ":" + std::to_string(line_number);
    std::vector<std::string_view> fields = split(line);
    if (fields.size() != layout.size())
      throw Error(where + ": " + std::to_string(fields.size()) + " values, the header has " + std::to_string(layout.size()));
    FitBin bin;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const char* name = layout[k]->name;
      std::string_view field = fields[k];
      double value = 0.0;
      auto [end, status] = std::from_chars(field.data(), field.data() + field.size(), value);
      if (field.empty() || status != std::errc() || end != field.data() + field.size())
        throw Error(where + ": " + name + " = '" + std::string(field) + "' is not a number");
      if (!std::isfinite(value)) throw Error(where + ": " + name + " = " + std::string(field) + " is not finite");
      if (value < 0.0) throw Error(where + ": " + name + " = " + std::string(field) + " is negative");
      const std::string_view column = name;
      if (column == "q6" && value > 1.0) throw Error(where + ": q6 = " + std::string(field) + " is outside [0, 1]");
      if (column == "phi" && !(value > 0.0 && value < 1.0))
        throw Error(where + ": phi = " + std::string(field) + " is outside (0, 1)");
      if (column == "I" && value == 0.0) throw Error(where + ": I = " + std::string(field) + " is not positive");
      if (layout[k]->value) bin.*(layout[k]->value) = value;
      else bin.*(layout[k]->spread) = value;
    }
    bin.origin = where;
    bins.push_back(std::move(bin));
  }
  if (bins.empty()) throw Error(source + ": no data rows after the header");
  return bins;
}

FitData read_csv_data(const std::string& path) {
  return parse_csv_data(io::read_text_file(path, "CSV file"), path);
}

}  // namespace granflow::fitting
