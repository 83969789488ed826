#include "sparse_cholesky.h"

#include <cholmod.h>

#include <cstring>
#include <string>

#include "rendezvous/interfaces/errors.h"

// From libgomp, which CHOLMOD links; declared here so that our own code is not compiled with
// -fopenmp (that would also turn on Eigen's threaded products).
extern "C" int omp_get_max_active_levels(void);
extern "C" void omp_set_max_active_levels(int);

namespace rendezvous::optimizer {

struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  Impl() {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
  }
  ~Impl() {
    if (factor) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  // A cholmod_sparse header that borrows the arrays of `a` (no copy).
  cholmod_sparse View(const UpperCsc& a) {
    cholmod_sparse s;
    std::memset(&s, 0, sizeof(s));
    s.nrow = s.ncol = static_cast<size_t>(a.n);
    s.nzmax = a.row_idx.size();
    s.p = const_cast<int*>(a.col_ptr.data());
    s.i = const_cast<int*>(a.row_idx.data());
    s.x = const_cast<double*>(a.values.data());
    s.stype = 1;  // upper triangle stored
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::Analyze(const UpperCsc& a) {
  if (impl_->factor) cholmod_free_factor(&impl_->factor, &impl_->common);
  cholmod_sparse s = impl_->View(a);
  impl_->factor = cholmod_analyze(&s, &impl_->common);
  if (!impl_->factor)
    throw SolverError("CHOLMOD analysis failed (status " + std::to_string(impl_->common.status) +
                      ")");
}

bool SparseCholesky::Factorize(const UpperCsc& a) {
  if (!impl_->factor) Analyze(a);
  cholmod_sparse s = impl_->View(a);
  // Debian's CHOLMOD opens an OpenMP region with 4 threads per supernode; on pose graphs
  // (small supernodes, 2 cores) the hand-offs cost more than the factorisation itself (measured:
  // 1.4 s against 0.6 s for sphere2500). Run its regions inactive, then restore the setting.
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(0);
  cholmod_factorize(&s, impl_->factor, &impl_->common);
  omp_set_max_active_levels(levels);
  return impl_->common.status == CHOLMOD_OK && impl_->factor->minor == impl_->factor->n;
}

bool SparseCholesky::FactorIsPositiveDefinite() const {
  const cholmod_factor* f = impl_->factor;
  if (!f || f->minor != f->n) return false;
  if (f->is_super || f->is_ll) return true;
  // Simplicial LDL^T: column j starts with its diagonal entry, D(j, j).
  const int* p = static_cast<const int*>(f->p);
  const double* x = static_cast<const double*>(f->x);
  for (size_t j = 0; j < f->n; ++j) {
    if (!(x[p[j]] > 0.0)) return false;
  }
  return true;
}

Eigen::MatrixXd SparseCholesky::Solve(const Eigen::MatrixXd& b) const {
  cholmod_dense rhs;
  std::memset(&rhs, 0, sizeof(rhs));
  rhs.nrow = static_cast<size_t>(b.rows());
  rhs.ncol = static_cast<size_t>(b.cols());
  rhs.nzmax = rhs.nrow * rhs.ncol;
  rhs.d = rhs.nrow;
  rhs.x = const_cast<double*>(b.data());
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, impl_->factor, &rhs, &impl_->common);
  if (!x)
    throw SolverError("CHOLMOD solve failed (status " + std::to_string(impl_->common.status) + ")");
  Eigen::MatrixXd out = Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(x->x), b.rows(), b.cols());
  cholmod_free_dense(&x, &impl_->common);
  return out;
}

}  // namespace rendezvous::optimizer
