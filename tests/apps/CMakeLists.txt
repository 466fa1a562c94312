# Tests that run the `evtrack` binary end to end (path passed as EVTRACK_BIN).
evtrack_test(NAME apps_tests DEPS evtrack::study evtrack::solvers evtrack::io nlohmann_json::nlohmann_json)
if(TARGET apps_tests)
  add_dependencies(apps_tests evtrack)
  target_compile_definitions(apps_tests PRIVATE EVTRACK_BIN="$<TARGET_FILE:evtrack>")
endif()
