// C2C_ASSERT: invariant checks, on in Debug and CI builds (C2C_ENABLE_ASSERTS), free otherwise.
#pragma once

namespace c2c::detail {
[[noreturn]] void assert_fail(const char* expr, const char* file, int line);
}

#ifdef C2C_ENABLE_ASSERTS
#define C2C_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : ::c2c::detail::assert_fail(#expr, __FILE__, __LINE__))
#else
#define C2C_ASSERT(expr) static_cast<void>(0)
#endif
