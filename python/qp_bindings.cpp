// Python binding of our QpSolver interface (src/dcmwalk/qp/qp_solver.hpp), registered into dcmwalk._core by
// bindings.cpp, for the generic-solver comparison (python/dcmwalk/bench_qp.py): qpOASES has no Python wheel here,
// so `dcmwalk bench qp` reaches it through the same C++ backend the controller links.
//   DenseQp(backend, n, n_eq, n_in, eps_abs=1e-9, max_iter=1000, warm_start=True)
//   solve(g, b, C, l, u, H=None, A=None) -> (status, x, iterations)
// minimize 1/2 x'Hx + g'x s.t. A x = b, l <= C x <= u (dense, float64, row-major arrays). H, A: None keeps the
// previous ones (set them on the first call); C: None keeps the previous one. The data are copied into the
// solver's problem() and solve() is called: the backend's own warm start (qpOASES: hotstart from the previous
// active set) applies from the second call on.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/qp/qp_solver.hpp"

namespace nb = nanobind;
using namespace dcmwalk;

namespace {

using InVec = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using InMat = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using RowMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using VecMap = Eigen::Map<const Eigen::VectorXd>;

void checkShape(size_t rows, size_t cols, size_t r, size_t c, const char* name) {
  if (rows != r || cols != c)
    throw ConfigError(expectedGot(name, "shape (" + std::to_string(r) + ", " + std::to_string(c) + ")",
                                  "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")"));
}

class DenseQp {
 public:
  DenseQp(const std::string& backend, int n, int n_eq, int n_in, double eps_abs, int max_iter, bool warm_start) {
    qp::QpSettings s;
    s.eps_abs = eps_abs;
    s.max_iter = max_iter;
    s.warm_start = warm_start;
    solver_ = qp::makeQpSolver(backend, s, "backend");
    solver_->setup({n, n_eq, n_in});
    sz_ = solver_->sizes();
  }

  nb::tuple solve(const InVec& g, std::optional<InVec> b, std::optional<InMat> C, std::optional<InVec> l,
                  std::optional<InVec> u, std::optional<InMat> H, std::optional<InMat> A) {
    qp::QpProblem& p = solver_->problem();
    const size_t n = sz_.n, ne = sz_.n_eq, ni = sz_.n_in;
    checkShape(g.shape(0), 1, n, 1, "g");
    p.g = VecMap(g.data(), n);
    if (H) {
      checkShape(H->shape(0), H->shape(1), n, n, "H");
      p.H = RowMap(H->data(), n, n);
    }
    if (ne) {
      if (A) {
        checkShape(A->shape(0), A->shape(1), ne, n, "A");
        p.A = RowMap(A->data(), ne, n);
      }
      if (!b) throw ConfigError("b: expected an array of " + std::to_string(ne) + " values, got None");
      checkShape(b->shape(0), 1, ne, 1, "b");
      p.b = VecMap(b->data(), ne);
    }
    if (ni) {
      if (C) {
        checkShape(C->shape(0), C->shape(1), ni, n, "C");
        p.C = RowMap(C->data(), ni, n);
      }
      if (!l || !u) throw ConfigError("l, u: expected arrays of " + std::to_string(ni) + " values, got None");
      checkShape(l->shape(0), 1, ni, 1, "l");
      checkShape(u->shape(0), 1, ni, 1, "u");
      p.l = VecMap(l->data(), ni);
      p.u = VecMap(u->data(), ni);
    }
    const qp::QpStatus st = solver_->solve();
    const Eigen::VectorXd& x = solver_->solution();
    double* data = new double[n];
    std::copy(x.data(), x.data() + n, data);
    nb::capsule owner(data, [](void* q) noexcept { delete[] static_cast<double*>(q); });
    return nb::make_tuple(std::string(qp::toString(st)), nb::ndarray<nb::numpy, double>(data, {n}, owner),
                          solver_->iterations());
  }

 private:
  std::unique_ptr<qp::QpSolver> solver_;
  qp::QpSizes sz_;
};

}  // namespace

void bindQp(nb::module_& m) {
  nb::class_<DenseQp>(m, "DenseQp",
                      "One of our QpSolver backends (proxqp, qpoases) on a dense QP, set up once and solved per call "
                      "(python/qp_bindings.cpp).")
      .def(nb::init<const std::string&, int, int, int, double, int, bool>(), nb::arg("backend"), nb::arg("n"),
           nb::arg("n_eq"), nb::arg("n_in"), nb::arg("eps_abs") = 1e-9, nb::arg("max_iter") = 1000,
           nb::arg("warm_start") = true)
      .def("solve", &DenseQp::solve, nb::arg("g"), nb::arg("b").none() = nb::none(), nb::arg("C").none() = nb::none(),
           nb::arg("l").none() = nb::none(), nb::arg("u").none() = nb::none(), nb::arg("H").none() = nb::none(),
           nb::arg("A").none() = nb::none(),
           "Copies the data given into the problem and solves; returns (status, x, iterations).");
}
