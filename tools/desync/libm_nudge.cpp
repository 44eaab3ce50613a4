// A test library, never shipped: loaded with LD_PRELOAD into one peer it stands in for another
// C library's math. Every result of the libm functions the physics calls (sin, cos, atan2,
// exp, ...) comes back one unit in the last place higher than glibc's — still within the
// accuracy any libm promises, and exactly the kind of difference two machines' libraries
// make. `kumite-desync match --preset cross-build` runs a joiner with it to show the drift of
// "only the math library differs" and its repair.

#include <cmath>
#include <dlfcn.h>
#include <limits>

namespace {

template <typename F>
F real(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

double up(double v) { return std::isfinite(v) ? std::nextafter(v, std::numeric_limits<double>::infinity()) : v; }

}  // namespace

#define KUMITE_NUDGE1(fn)                                \
  extern "C" double fn(double x) {                       \
    static const auto f = real<double (*)(double)>(#fn); \
    return up(f(x));                                     \
  }
#define KUMITE_NUDGE2(fn)                                        \
  extern "C" double fn(double x, double y) {                     \
    static const auto f = real<double (*)(double, double)>(#fn); \
    return up(f(x, y));                                          \
  }

KUMITE_NUDGE1(sin)
KUMITE_NUDGE1(cos)
KUMITE_NUDGE1(tan)
KUMITE_NUDGE1(asin)
KUMITE_NUDGE1(acos)
KUMITE_NUDGE1(atan)
KUMITE_NUDGE1(exp)
KUMITE_NUDGE1(log)
KUMITE_NUDGE2(atan2)
KUMITE_NUDGE2(pow)

extern "C" void sincos(double x, double* s, double* c) {
  static const auto f = real<void (*)(double, double*, double*)>("sincos");
  f(x, s, c);
  *s = up(*s);
  *c = up(*c);
}
