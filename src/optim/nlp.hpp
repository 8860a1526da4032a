// The direct transcription as a sparse NLP: a variable layout, constraint blocks and costs that
// each fill their own rows and Jacobian/Hessian entries. Ipopt is not seen here.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ctap::optim {

// Sparse entries written in a fixed order. The first pass records (row, col); later passes write
// values into the same slots, so a block's structure and values come from one piece of code. The
// order of calls must not depend on x. Hessian entries go to the lower triangle (summed when
// repeated, as Ipopt does).
class Triplets {
 public:
  void begin_values() {
    recording_ = false;
    cursor_ = 0;
    std::fill(values_.begin(), values_.end(), 0.0);
  }
  void add(int row, int col, double value) {
    if (lower_ && col > row) std::swap(row, col);
    if (recording_) {
      rows_.push_back(row);
      cols_.push_back(col);
      values_.push_back(value);
    } else {
      values_[cursor_++] += value;
    }
  }
  // a 3 x 3 block M between variable triples at r0 and c0 (r0 != c0 and the triples disjoint)
  template <class M>
  void add3(int r0, int c0, const M& m) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) add(r0 + i, c0 + j, m(i, j));
  }
  // the lower triangle of a symmetric 3 x 3 block on the triple at r0
  template <class M>
  void add3_sym(int r0, const M& m) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) add(r0 + i, r0 + j, m(i, j));
  }
  void set_lower(bool lower) { lower_ = lower; }
  size_t size() const { return rows_.size(); }
  size_t cursor() const { return cursor_; }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }
  const std::vector<double>& values() const { return values_; }

 private:
  bool recording_ = true;
  bool lower_ = false;
  size_t cursor_ = 0;
  std::vector<int> rows_, cols_;
  std::vector<double> values_;
};

// A set of constraint rows. `x` is the whole variable vector; `y` this block's multipliers.
class ConstraintBlock {
 public:
  explicit ConstraintBlock(std::string name) : name_(std::move(name)) {}
  virtual ~ConstraintBlock() = default;
  const std::string& name() const { return name_; }
  virtual int rows() const = 0;
  virtual void bounds(double* lo, double* hi) const = 0;
  virtual void values(const double* x, double* g) const = 0;
  // entries (row0 + local row, variable) of the Jacobian
  virtual void jacobian(const double* x, int row0, Triplets& jac) const = 0;
  // entries of sum_r y_r * Hessian(g_r)
  virtual void hessian(const double* x, const double* y, Triplets& hess) const = 0;

 private:
  std::string name_;
};

class CostTerm {
 public:
  explicit CostTerm(std::string name) : name_(std::move(name)) {}
  virtual ~CostTerm() = default;
  const std::string& name() const { return name_; }
  virtual double value(const double* x) const = 0;
  virtual void gradient(const double* x, double* grad) const = 0;  // adds into grad
  virtual void hessian(const double* x, double factor, Triplets& hess) const = 0;

 private:
  std::string name_;
};

// The assembled problem: variables with bounds, blocks, costs.
struct Nlp {
  int n = 0;
  Eigen::VectorXd x_lo, x_hi;
  std::vector<std::unique_ptr<ConstraintBlock>> blocks;
  std::vector<std::unique_ptr<CostTerm>> costs;

  int rows() const;
  void bounds(Eigen::VectorXd& g_lo, Eigen::VectorXd& g_hi) const;
  double cost(const double* x) const;
  void cost_gradient(const double* x, double* grad) const;
  void constraints(const double* x, double* g) const;
  // structure on the first call, values after; jac/hess keep their state between calls
  void jacobian(const double* x, Triplets& jac) const;
  void hessian(const double* x, double obj_factor, const double* y, Triplets& hess) const;
  // max violation of the constraint and variable bounds at x
  double violation(const double* x) const;
};

}  // namespace ctap::optim
