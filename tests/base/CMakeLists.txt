# The base layer: files, text, union-find, hashing.
shadescan_add_tests(base shadescan_base)
