"""The machinery that runs scenes and judges them: runner, verify, report, command line."""
