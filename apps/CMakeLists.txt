# The one program. Each subcommand lives in its own cmd_<name>.cc and registers itself.
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(evtrack ${app_srcs})
target_link_libraries(evtrack PRIVATE evtrack::study evtrack::solvers evtrack::costs
                      evtrack::representations evtrack::io evtrack::sim evtrack::core evtrack::gflags glog::glog ${OpenCV_LIBS} Threads::Threads)
target_include_directories(evtrack PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(evtrack PRIVATE ${EVTRACK_WARNINGS})
target_compile_definitions(evtrack PRIVATE EVTRACK_VERSION="${PROJECT_VERSION}")
# Only the sweep needs the checkout (plot script, config search path); keeping the
# absolute path off the other files' compile lines lets checkouts share ccache.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cmd_sweep.cc PROPERTIES
                            COMPILE_DEFINITIONS EVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS evtrack RUNTIME DESTINATION bin)
