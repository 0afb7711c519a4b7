file(GLOB AMBRA_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ambra/*.cpp)
add_executable(ambra_cli ${AMBRA_CLI_SOURCES})
set_target_properties(ambra_cli PROPERTIES OUTPUT_NAME ambra RUNTIME_OUTPUT_DIRECTORY
                                           ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(ambra_cli PRIVATE AMBRA_VERSION="${PROJECT_VERSION}")
target_link_libraries(ambra_cli PRIVATE ambra::ambra CLI11::CLI11 ambra_warnings)
target_precompile_headers(ambra_cli PRIVATE ${AMBRA_PRECOMPILED_HEADERS} <CLI/CLI.hpp>)

# PNG versions of the figures (--format png): librsvg renders our SVG through cairo.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0)
target_link_libraries(ambra_cli PRIVATE PkgConfig::RSVG)
