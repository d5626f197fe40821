# The command line is tested too: exit codes and output of azt itself.
add_test(NAME apps.help COMMAND azt --help)
set_tests_properties(apps.help PROPERTIES PASS_REGULAR_EXPRESSION "commands:")
add_test(NAME apps.unknown_command COMMAND azt frobnicate)
set_tests_properties(apps.unknown_command PROPERTIES WILL_FAIL TRUE)
add_test(NAME apps.unknown_command_exit2 COMMAND sh -c "$<TARGET_FILE:azt> frobnicate; test $? -eq 2")
add_test(NAME apps.unknown_option_exit2 COMMAND sh -c "$<TARGET_FILE:azt> version --bogus; test $? -eq 2")
