// Proof that the riccati backend does not allocate inside solve() after the first call at a
// given size, on two layers:
//  * Eigen heap: CMake compiles the IPM's sources (src/solvers/riccati/*.cpp) a second time, as
//    the OBJECT library quadmpc_riccati_no_malloc linked into this test, in their own namespace
//    (QUADMPC_RICCATI_NS) with EIGEN_RUNTIME_NO_MALLOC and asserts enabled; this file gets the
//    same definitions. Any Eigen heap allocation while
//    Eigen::internal::set_is_malloc_allowed(false) then aborts;
//  * C++ heap (std::vector growth, std::string, ...): the global operator new is replaced in
//    this test binary by a counting one that is armed only around the measured solves; this
//    also covers the library build of the solver, through make_riccati_solver().
#if !defined(EIGEN_RUNTIME_NO_MALLOC) || defined(NDEBUG)
#error "built by CMake with EIGEN_RUNTIME_NO_MALLOC and without NDEBUG (see CMakeLists.txt)"
#endif
#include <Eigen/Core>

#include <atomic>
#include <cstdlib>
#include <new>

#include "solvers/riccati/ipm.hpp"

#include <gtest/gtest.h>

#include "solvers/test_riccati_problems.hpp"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_alloc_aligned(std::size_t n, std::size_t align) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  void* p = nullptr;
  if (posix_memalign(&p, std::max(align, sizeof(void*)), n == 0 ? 1 : n) != 0) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_alloc(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_alloc(n); } catch (...) { return nullptr; }
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc_aligned(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc_aligned(n, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace quadmpc::solvers {
namespace {

/// Arms both guards for the lifetime of the object.
class NoAllocScope {
 public:
  NoAllocScope() {
    g_allocations = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_armed = true;
  }
  ~NoAllocScope() {
    g_armed = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  long allocations() const { return g_allocations.load(); }
};

/// Every constraint kind: hard and soft rows, bounds, input equalities, terminal set.
ocp::OcpQp full_problem(int N) {
  riccati_test::HoverOptions o;
  o.horizon = N;
  o.halfplanes = 10;
  ocp::OcpQp qp = riccati_test::hover_problem(o);
  for (int k = 0; k <= N; ++k) {
    ocp::Stage& st = qp.stages[k];
    for (int i = 0; i < st.num_general(); i += 2) st.soft(i) = 1e3;
    if (k < N) {
      st.resize_equality(1);
      st.E.row(0) << 1, -1, 1, -1;
    }
  }
  return qp;
}

TEST(RiccatiNoMalloc, GuardIsLiveInThisTranslationUnit) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixXd m(64, 64);
        m.setZero();
      },
      "");
}

TEST(RiccatiNoMalloc, SecondSolveAllocatesNothingEigenGuard) {
  SolverSettings settings;
  settings.tolerance = 1e-9;
  riccati_no_malloc_check::RiccatiIpm ipm(settings, RiccatiOptions{});
  const ocp::OcpQp qp = full_problem(30);
  ocp::OcpSolution sol, warm;
  ASSERT_TRUE(ipm.solve(qp, nullptr, sol).ok());  // first call: workspace sized here
  warm = sol;
  ocp::OcpQp next = qp;
  next.x0 = sol.x[1];
  const ocp::OcpQp smaller = full_problem(12);
  ocp::OcpSolution sol_small;
  ASSERT_TRUE(ipm.solve(smaller, nullptr, sol_small).ok());  // sizes sol_small
  SolveResult cold, warmed, small;
  long allocations = 0;
  {
    NoAllocScope guard;
    cold = ipm.solve(next, nullptr, sol);
    warmed = ipm.solve(next, &warm, sol);
    small = ipm.solve(smaller, nullptr, sol_small);  // a smaller horizon reuses the workspace
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(cold.ok()) << cold.detail;
  EXPECT_TRUE(warmed.ok()) << warmed.detail;
  EXPECT_TRUE(small.ok()) << small.detail;
}

TEST(RiccatiNoMalloc, LibrarySolverSecondSolveAllocatesNothing) {
  SolverSettings settings;
  settings.tolerance = 1e-9;
  auto solver = make_riccati_solver(settings);
  const ocp::OcpQp qp = full_problem(30);
  ocp::OcpSolution sol;
  ASSERT_TRUE(solver->solve(qp, nullptr, sol).ok());
  const ocp::OcpSolution warm = sol;
  SolveResult result;
  g_allocations = 0;
  g_armed = true;
  result = solver->solve(qp, &warm, sol);
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(result.ok()) << result.detail;
}

}  // namespace
}  // namespace quadmpc::solvers
