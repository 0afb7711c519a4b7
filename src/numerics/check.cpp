#include "ambra/numerics/check.hpp"

#include <cstdio>
#include <cstdlib>

namespace ambra::internal {

void demand_failed(const char* condition, const char* file, int line) {
  // The one place the library writes to stderr: the process is about to abort on a bug.
  std::fprintf(stderr, "ambra: internal error: AMBRA_DEMAND(%s) failed at %s:%d\n", condition, file,
               line);
  std::abort();
}

}  // namespace ambra::internal
