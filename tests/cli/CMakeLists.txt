# End-to-end tests of the `vantage` executable.
add_test(NAME cli.validate.seed_lab
         COMMAND vantage validate ${PROJECT_SOURCE_DIR}/examples/seed-lab/scene.yaml)
set_tests_properties(cli.validate.seed_lab PROPERTIES
    PASS_REGULAR_EXPRESSION "roi +21204 points")
add_test(NAME cli.validate.office
         COMMAND vantage validate ${PROJECT_SOURCE_DIR}/examples/office/scene.yaml)
# Bad input: exit code 2 (non-zero) and `file:line: field: problem (got X)`.
add_test(NAME cli.validate.unknown_key_exits_nonzero
         COMMAND vantage validate ${PROJECT_SOURCE_DIR}/tests/data/bad-unknown-key.yaml)
set_tests_properties(cli.validate.unknown_key_exits_nonzero PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.validate.unknown_key_message
         COMMAND vantage validate ${PROJECT_SOURCE_DIR}/tests/data/bad-unknown-key.yaml)
set_tests_properties(cli.validate.unknown_key_message PROPERTIES
    PASS_REGULAR_EXPRESSION "bad-unknown-key.yaml:3: rooms: unknown key \\(got \"rooms\"")

if(VANTAGE_EXPERIMENTAL)
# End-to-end tests of the `vantage` executable: they run the built binary.
# One <file>_test.cpp per cli/src/<file>.cpp.
vantage_test(cli_tests
  SOURCES
    main_test.cpp
    verb_check_test.cpp
    verb_export_test.cpp
    verb_validate_test.cpp
    verb_verify_test.cpp
  LIBS vantage::layout PkgConfig::CAIRO nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE
    VANTAGE_CLI="$<TARGET_FILE:vantage>"
    VANTAGE_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_tests vantage)
# `vantage simulate` (closed loop, runtime).
target_sources(cli_tests PRIVATE verb_simulate_test.cpp)
endif()
