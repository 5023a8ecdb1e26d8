# Tests of the benchmark (issue 5): the metric, the ordering of modes on a reduced scene set,
# `shadescan eval` as a user runs it.
shadescan_add_tests(eval shadescan_eval shadescan_synth shadescan_pipeline shadescan_models)
