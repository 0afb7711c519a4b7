#pragma once

namespace ambra::numerics {

/// A visitor for `std::visit` made of one lambda per alternative:
/// `std::visit(Overloaded{[](const A&) {...}, [](const B&) {...}}, v)`.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
// Deduction for aggregates is C++20, which clang 14 (the libFuzzer build's compiler) lacks.
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace ambra::numerics
