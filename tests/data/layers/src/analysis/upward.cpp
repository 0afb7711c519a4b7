// A planted file for the layer check's own test (tests/CMakeLists.txt): never compiled.
#include "ambra/analysis/root.hpp"
#include "ambra/lti/state_space.hpp"
#include "ambra/io/lti_file.hpp"
#include "lti/private.hpp"
