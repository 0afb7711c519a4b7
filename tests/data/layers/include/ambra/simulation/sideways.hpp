// A planted header for the layer check's own test (tests/CMakeLists.txt): never compiled.
#include "ambra/analysis/root.hpp"
#include "ambra/synthesis/hinf_synthesis.hpp"
