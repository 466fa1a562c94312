evtrack_test(NAME solvers_tests DEPS evtrack::study evtrack::solvers evtrack::io evtrack::sim)
