# Image decoding, the model built from a reconstruction, and the model files.
shadescan_add_tests(io shadescan_images shadescan_models shadescan_synth opencv_imgcodecs z CGAL::CGAL)
