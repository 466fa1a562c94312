evtrack_test(NAME representations_tests DEPS evtrack::representations)
