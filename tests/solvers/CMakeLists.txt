evtrack_test(NAME solvers_tests DEPS evtrack::study evtrack::solvers evtrack::io evtrack::sim)
# esvo_literal_test transcribes the original with OpenCV's Sobel.
target_link_libraries(solvers_tests PRIVATE ${OpenCV_LIBS})
target_include_directories(solvers_tests PRIVATE ${OpenCV_INCLUDE_DIRS})
