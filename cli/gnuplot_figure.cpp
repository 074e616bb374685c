#include "gnuplot_figure.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/error.hpp"

namespace granflow::cli {

void GnuplotFigure::data(const std::string& name, const std::vector<std::vector<double>>& columns) {
  std::ostringstream out;
  out.precision(9);
  out << "$" << name << " << EOD\n";
  std::size_t rows = columns.empty() ? 0 : columns[0].size();
  for (std::size_t r = 0; r < rows; ++r) {
    bool finite = true;
    for (const auto& c : columns) finite = finite && std::isfinite(c[r]);
    if (!finite) continue;
    for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? " " : "") << columns[c][r];
    out << "\n";
  }
  out << "EOD\n";
  blocks_ += out.str();
}

void GnuplotFigure::grid_data(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<std::vector<double>>& value) {
  std::ostringstream out;
  out.precision(9);
  out << "$" << name << " << EOD\n";
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < y.size(); ++j) {
      out << x[i] << " " << y[j] << " ";
      if (std::isfinite(value[i][j])) out << value[i][j];
      else out << "NaN";
      out << "\n";
    }
    out << "\n";
  }
  out << "EOD\n";
  blocks_ += out.str();
}

std::string GnuplotFigure::render(const std::string& folder, const std::string& name) const {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw Error(folder + ": cannot create the figure folder (" + error.message() + ")");
  std::string script_path = (fs::path(folder) / (name + ".gp")).string();
  std::string png_path = (fs::path(folder) / (name + ".png")).string();
  io::write_atomically(png_path, [&](const std::string& temporary) {
    std::ofstream gp(script_path);
    gp << "# granflow figure; re-draw with: gnuplot " << name << ".gp\n"
       << "set terminal pngcairo size " << width_ << "," << height_ << " font 'Sans,10'\n"
       << "set output '" << temporary << "'\n"
       << blocks_ << script_ << "unset output\n";
    gp.close();
    if (!gp) throw Error(script_path + ": cannot write gnuplot script");
    std::string command = "gnuplot '" + script_path + "' 2>'" + script_path + ".log'";
    if (std::system(command.c_str()) != 0) {
      throw Error("gnuplot failed on " + script_path + " (is gnuplot installed? see " + script_path + ".log)",
                  ErrorKind::internal);
    }
    fs::remove(script_path + ".log");
  });
  // Keep a script that writes the final name, for re-drawing by hand.
  std::ifstream in(script_path);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  auto at = s.find("set output '");
  s.replace(at, s.find('\n', at) - at, "set output '" + name + ".png'");
  std::ofstream(script_path) << s;
  return png_path;
}

}  // namespace granflow::cli
