evtrack_test(NAME solvers_tests DEPS evtrack::solvers)
