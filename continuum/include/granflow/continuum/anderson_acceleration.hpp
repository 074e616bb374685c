#pragma once
// Anderson acceleration of a fixed point x = x + f(x) (Walker & Ni 2011, "type II", damping β):
// with the last m differences ΔX = [x_{i+1} − x_i], ΔF = [f_{i+1} − f_i],
//
//   γ = argmin ‖f_n − ΔF γ‖₂,   x_{n+1} = x_n + β f_n − (ΔX + β ΔF) γ,
//
// which is x_n + β f_n (the damped plain iteration) with no history, and for a linear map the
// secant (multisecant) step of the last m iterates. The least-squares problem is solved by a
// column-pivoted QR; a history column that adds nothing (rank-deficient ΔF) is dropped by it.
// Where the residual grew since the last call the history is cleared and the step is the plain
// one (a restart): a stale secant model can otherwise stall the iteration. The caller restarts it
// too where an accelerated iterate is refused by the map.
#include <Eigen/Core>
#include <deque>

namespace granflow::continuum {

class AndersonAcceleration {
 public:
  AndersonAcceleration(int depth, double damping) : depth_(depth), damping_(damping) {}
  // The next iterate from x_n and its residual f_n = (what the map returns) − x_n.
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& f);
  // Forget the history (the next step is the plain one); false if there was none, i.e. the last
  // step was already the plain one.
  bool restart();

 private:
  int depth_;
  double damping_;
  Eigen::VectorXd x_last_, f_last_;
  std::deque<Eigen::VectorXd> dx_, df_;
};

}  // namespace granflow::continuum
