# Tests of the software renderer (issue 5 item 6) and `shadescan render`.
shadescan_add_tests(render shadescan_render shadescan_synth shadescan_pipeline shadescan_models)
