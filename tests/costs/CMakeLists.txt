evtrack_test(NAME costs_tests DEPS evtrack::costs)
