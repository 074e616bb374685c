#pragma once
// A figure drawn by gnuplot: named inline data blocks plus a script, rendered to PNG with the
// pngcairo terminal. The script (with its data) is kept beside the PNG as NAME.gp, so every figure
// can be re-drawn or restyled by hand.
#include <string>
#include <vector>

namespace granflow::cli {

class GnuplotFigure {
 public:
  GnuplotFigure(int width_pixels, int height_pixels) : width_(width_pixels), height_(height_pixels) {}

  // A data block $name with the given columns (all the same length); NaN rows are skipped.
  void data(const std::string& name, const std::vector<std::vector<double>>& columns);
  // A data block for `splot ... with image` / pm3d: rows of (x, y, value), blank line per x.
  void grid_data(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<std::vector<double>>& value /* [x][y] */);
  void script(const std::string& commands) { script_ += commands; }

  // Writes folder/name.gp and runs gnuplot to make folder/name.png (atomically); throws
  // granflow::Error if gnuplot is missing or fails.
  std::string render(const std::string& folder, const std::string& name) const;

 private:
  int width_, height_;
  std::string blocks_, script_;
};

}  // namespace granflow::cli
