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
