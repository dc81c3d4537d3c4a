#pragma once
// Counting malloc for the no-allocation tests: glibc lets a program interpose malloc (the real
// one is __libc_malloc), and the wrapper below counts calls only while a CountMallocs object is
// alive. Include it in exactly one source file of a test executable (it defines malloc).
// QUADMPC_COUNT_MALLOC is 0 under AddressSanitizer, which owns malloc itself, and off glibc:
// the tests then skip.
#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define QUADMPC_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define QUADMPC_COUNT_MALLOC 0
#endif
#endif
#if !defined(QUADMPC_COUNT_MALLOC) && defined(__GLIBC__)
#define QUADMPC_COUNT_MALLOC 1
#endif
#if !defined(QUADMPC_COUNT_MALLOC)
#define QUADMPC_COUNT_MALLOC 0
#endif

#if QUADMPC_COUNT_MALLOC
namespace quadmpc_test_malloc {
inline std::atomic<bool> counting{false};
inline std::atomic<long> mallocs{0};
}  // namespace quadmpc_test_malloc
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (quadmpc_test_malloc::counting.load(std::memory_order_relaxed)) quadmpc_test_malloc::mallocs.fetch_add(1);
  return __libc_malloc(size);
}

/// Counts the mallocs of its lifetime.
struct CountMallocs {
  CountMallocs() {
    quadmpc_test_malloc::mallocs = 0;
    quadmpc_test_malloc::counting = true;
  }
  ~CountMallocs() { quadmpc_test_malloc::counting = false; }
  long count() const { return quadmpc_test_malloc::mallocs.load(); }
};
#endif
