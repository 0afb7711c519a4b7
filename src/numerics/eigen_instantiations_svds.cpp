// The explicit instantiation definitions behind ambra/numerics/eigen_instantiations.hpp, in four
// files so that a two-core build compiles them side by side.
#include "ambra/numerics/eigen_instantiations.hpp"

#define AMBRA_EIGEN_DEFINE_INSTANTIATION(decomposition, matrix) \
  template class Eigen::decomposition<matrix>;

AMBRA_EIGEN_SVDS(AMBRA_EIGEN_DEFINE_INSTANTIATION)
