# Every .cpp under src/ belongs to the library (CONFIGURE_DEPENDS re-globs when files are added).
file(GLOB_RECURSE AMBRA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ambra ${AMBRA_SOURCES})
add_library(ambra::ambra ALIAS ambra)
target_include_directories(ambra PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                          PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# toml++ is public: io/toml_reader.hpp exposes toml::table to readers of new machine files.
target_link_libraries(ambra PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
                            PRIVATE $<BUILD_INTERFACE:Boost::headers>
                                    $<BUILD_INTERFACE:ambra_warnings> ${DSDP_LIBRARY} ${SLICOT_LIBRARY}
                                    NLopt::nlopt)
target_include_directories(ambra SYSTEM PRIVATE ${DSDP_INCLUDE_DIR})
target_compile_features(ambra PUBLIC cxx_std_20)
set_target_properties(ambra PROPERTIES POSITION_INDEPENDENT_CODE ON)
