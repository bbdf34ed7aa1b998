# The `dep` command line.
