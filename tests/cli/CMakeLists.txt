# The CLI's own contract: --help lists the subcommands, a bad subcommand exits non-zero.
add_test(NAME cli.help_lists_subcommands COMMAND $<TARGET_FILE:hitch> --help)
set_tests_properties(cli.help_lists_subcommands PROPERTIES PASS_REGULAR_EXPRESSION "Subcommands:")
add_test(NAME cli.unknown_subcommand_fails COMMAND $<TARGET_FILE:hitch> no-such-command)
set_tests_properties(cli.unknown_subcommand_fails PROPERTIES WILL_FAIL TRUE)
