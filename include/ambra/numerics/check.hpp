#pragma once

/// AMBRA_DEMAND(condition) aborts the process when an internal invariant is broken (a bug in
/// ambra, never a user error: those throw). Like Drake's DRAKE_DEMAND it is active in every build
/// type and reports the condition, file and line on stderr just before aborting.
#define AMBRA_DEMAND(condition)       \
  ((condition) ? static_cast<void>(0) \
               : ::ambra::internal::demand_failed(#condition, __FILE__, __LINE__))

namespace ambra::internal {
[[noreturn]] void demand_failed(const char* condition, const char* file, int line);
}  // namespace ambra::internal
