#pragma once
/// The adjoint residual history of `rotormdo adjoint` (Euler, viscous and rotating-frame paths):
/// ‖Jᵀψ + ∂f/∂Q‖₂ of every function's adjoint at every linear iteration, written beside
/// summary.json as adjoint_history.csv, one row per function and iteration:
///   function,iteration,residual_l2,orders
/// (orders = log10 of the function's first recorded residual, after its first iteration, over
/// this one). GMRES solves the functions one after another (its history comes back at the end of
/// each solve, so no per-iteration time is written), the defect correction all together; a
/// function's rows stop once its residual stops changing (it converged while others go on).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/errors.hpp"
#include "flow/adjoint/linear_solver.hpp"

namespace rmdo::apps {

class AdjointHistory {
 public:
  explicit AdjointHistory(std::vector<std::string> names)
      : names_(std::move(names)), first_(names_.size(), 0.0), last_(names_.size(), -1.0) {}

  void record(const flow::adjoint::LinearIterationRecord& r) {
    RMDO_CHECK(r.residual_l2.size() == names_.size(), InputError,
               "adjoint history: " << r.residual_l2.size() << " residuals at iteration " << r.iteration << " for "
                                   << names_.size() << " functions");
    for (std::size_t k = 0; k < names_.size(); ++k) {
      const double x = r.residual_l2[k];
      if (!(x > 0.0) || x == last_[k]) continue;  // GMRES: another function's turn; converged
      if (first_[k] == 0.0) first_[k] = x;
      last_[k] = x;
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s,%d,%.17g,%.6f\n", names_[k].c_str(), r.iteration, x,
                    std::log10(first_[k] / x));
      text_ += buf;
      ++rows_;
    }
  }
  std::size_t rows() const { return rows_; }

  /// Writes dir/adjoint_history.csv and returns its file name.
  std::string write(const std::filesystem::path& dir) const {
    const std::string file = "adjoint_history.csv";
    write_file_atomic(dir / file, "function,iteration,residual_l2,orders\n" + text_);
    return file;
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> first_, last_;
  std::string text_;
  std::size_t rows_ = 0;
};

}  // namespace rmdo::apps
