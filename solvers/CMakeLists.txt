evtrack_module(NAME solvers DIRS study mapping DEPS evtrack::costs PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(evtrack_solvers PRIVATE ${OpenCV_INCLUDE_DIRS})
