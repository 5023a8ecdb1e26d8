# One test executable per file, so that a stage's tests build and run on their own. The synth
# library renders the scenes of the end-to-end tests.
shadescan_add_tests(pipeline shadescan_pipeline shadescan_models shadescan_synth)
