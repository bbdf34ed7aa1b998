# test_io: scenario files and built-in scenarios.
