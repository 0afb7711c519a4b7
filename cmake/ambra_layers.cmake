# The library's layers, lowest first, and what each may use (README "Layout",
# shared/design-sketch.md). One list read by src/CMakeLists.txt (the targets and what they link)
# and by check_layer_includes.cmake (the include check the build and the tests run), so the two
# cannot disagree.
set(AMBRA_LAYERS numerics lti geometry models analysis synthesis simulation io)
set(AMBRA_LAYER_BELOW_numerics "")
set(AMBRA_LAYER_BELOW_lti numerics)
set(AMBRA_LAYER_BELOW_geometry numerics)
set(AMBRA_LAYER_BELOW_models numerics lti geometry)
set(AMBRA_LAYER_BELOW_analysis numerics lti geometry models)
set(AMBRA_LAYER_BELOW_synthesis numerics lti geometry models analysis)
set(AMBRA_LAYER_BELOW_simulation numerics lti geometry models analysis)
set(AMBRA_LAYER_BELOW_io numerics lti geometry models analysis synthesis simulation)
