// A downstream user of the installed ambra package: poles of 1/((s+1)(s+2)).
#include <ambra/lti/poles_zeros.hpp>
#include <ambra/lti/transfer_function.hpp>
#include <cmath>
#include <iostream>

int main() {
  using ambra::lti::Polynomial;
  const ambra::lti::TransferFunction g(Polynomial({1.0}), Polynomial({1.0, 3.0, 2.0}));
  const auto p = ambra::lti::poles(g);
  std::cout << "poles:";
  for (auto it = p.rbegin(); it != p.rend(); ++it) std::cout << ' ' << std::lround(it->real());
  std::cout << '\n';
  return p.size() == 2 ? 0 : 1;
}
