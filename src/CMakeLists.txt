# The library, one object library per layer (cmake/ambra_layers.cmake: lowest first, each linking
# only the layers below it), gathered into one static archive `ambra` (ambra::ambra, the one
# target find_package users link). Before a layer compiles, the build checks that its files
# include only headers of the layers it may use (cmake/check_layer_includes.cmake): an upward or
# sideways include fails the build with the file and line. There is no src/ include directory:
# a header private to a layer is included from beside it, so another layer cannot reach it.
include(${PROJECT_SOURCE_DIR}/cmake/ambra_layers.cmake)

# What every layer compiles with: our headers and the third-party ones, all with identical
# flags so that every layer uses the one precompiled header below.
add_library(ambra_layer_base INTERFACE)
target_include_directories(ambra_layer_base INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(ambra_layer_base SYSTEM INTERFACE ${DSDP_INCLUDE_DIR})
target_link_libraries(ambra_layer_base INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json
                                                 tomlplusplus::tomlplusplus Boost::headers
                                                 NLopt::nlopt Spectra::Spectra ambra_warnings)
target_compile_features(ambra_layer_base INTERFACE cxx_std_20)

set(objects "")
foreach(layer IN LISTS AMBRA_LAYERS)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/ambra/${layer}/*.hpp
                                      ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.hpp)
  add_library(ambra_${layer} OBJECT ${sources})
  # The explicit instantiations of Eigen's decompositions stay four translation units of their
  # own (numerics/eigen_instantiations.hpp): merged, they would be the build's one long pole.
  foreach(source IN LISTS sources)
    if(source MATCHES "eigen_instantiations_")
      set_source_files_properties(${source} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endforeach()
  target_link_libraries(ambra_${layer} PUBLIC ambra_layer_base)
  foreach(below IN LISTS AMBRA_LAYER_BELOW_${layer})
    target_link_libraries(ambra_${layer} PUBLIC ambra_${below})
  endforeach()
  if(layer STREQUAL "numerics")
    target_precompile_headers(ambra_numerics PRIVATE ${AMBRA_PRECOMPILED_HEADERS})
  else()
    target_precompile_headers(ambra_${layer} REUSE_FROM ambra_numerics)
  endif()

  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/layer_check_${layer}.stamp)
  add_custom_command(OUTPUT ${stamp}
                     COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DLAYER=${layer}
                             -DSTAMP=${stamp} -P ${PROJECT_SOURCE_DIR}/cmake/check_layer_includes.cmake
                     DEPENDS ${sources} ${headers} ${PROJECT_SOURCE_DIR}/cmake/ambra_layers.cmake
                             ${PROJECT_SOURCE_DIR}/cmake/check_layer_includes.cmake
                     COMMENT "Checking the includes of the ${layer} layer" VERBATIM)
  add_custom_target(ambra_${layer}_layer_check DEPENDS ${stamp})
  add_dependencies(ambra_${layer} ambra_${layer}_layer_check)
  list(APPEND objects $<TARGET_OBJECTS:ambra_${layer}>)
endforeach()

add_library(ambra STATIC ${objects})
add_library(ambra::ambra ALIAS ambra)
target_include_directories(ambra PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# toml++ is public: io/toml_reader.hpp exposes toml::table to readers of new machine files.
target_link_libraries(ambra PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                            PRIVATE ${DSDP_LIBRARY} ${SLICOT_LIBRARY} ${LAPACK_LIBRARIES} NLopt::nlopt)
target_compile_features(ambra PUBLIC cxx_std_20)
