// Commits one memory or undefined-behaviour error on purpose, named by its argument (heap,
// leak, ub), so the asan: canary tests can check that the sanitizer build reports it: the
// proof that the asan: unit-test runs beside them really run under the sanitizers.

#include <climits>
#include <cstdio>
#include <string_view>

int main(int argc, char** argv) {
  const std::string_view what = argc > 1 ? argv[1] : "";
  // volatile: the compiler must not see the error coming and fold it away.
  volatile int index = 4;
  if (what == "heap") {
    // A use after free: UBSan cannot see it, so the report can only come from ASan.
    int* four = new int[4];
    delete[] four;
    four[index - 1] = 1;
  } else if (what == "leak") {
    [[maybe_unused]] int* volatile leaked = new int[4];
    leaked = nullptr;  // the only pointer to it is gone
  } else if (what == "ub") {
    volatile int big = INT_MAX;
    std::printf("%d\n", big + index);  // signed overflow
  } else {
    std::fprintf(stderr, "usage: kumite-asan-canary heap|leak|ub\n");
    return 2;
  }
  return 0;
}
