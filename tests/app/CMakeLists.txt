# app_cli_tests: tests that run the styleerd binary.
