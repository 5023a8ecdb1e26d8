# pipeline: image -> mesh, compute only (no files, devices, config or time). The paper's stages
# live in paper/, the shape-from-shading modes in sfs/, the backdrop outline in backdrop/; modes.cpp
# names the lists of stages and each mode's outline.
# CGAL stays inside paper/mesh_cgal.cpp.
shadescan_library(shadescan_pipeline
  HEADERS params.hpp modes.hpp reconstruct.hpp work_frame.hpp pixel_values.hpp object_samples.hpp seeded_rng.hpp
          paper/outline.hpp paper/vertices.hpp paper/mesh.hpp paper/intensity.hpp
          paper/flat_regions.hpp paper/mesh_boundary.hpp paper/cutting.hpp paper/median_smooth.hpp
          kmeans.hpp sfs/materials.hpp sfs/albedo.hpp sfs/eikonal.hpp sfs/color_sfs.hpp sfs/tsai_shah.hpp sfs/light_estimate.hpp sfs/inflation.hpp sfs/prior_fusion.hpp sfs/soft_silhouette.hpp sfs/cast_shadow.hpp sfs/walls.hpp
          backdrop/backdrop_model.hpp backdrop/backdrop_outline.hpp
          backdrop/half_coverage.hpp backdrop/colour_test.hpp backdrop/rim_bands.hpp
          backdrop/neutral_objects.hpp backdrop/sharp_step.hpp backdrop/shaded_parts.hpp
          backdrop/box_mean.hpp
  SOURCES params.cpp modes.cpp reconstruct.cpp work_frame.cpp pixel_values.cpp object_samples.cpp
          paper/outline.cpp paper/vertices.cpp paper/mesh_cgal.cpp paper/intensity.cpp
          paper/flat_regions.cpp paper/mesh_boundary.cpp paper/cutting.cpp paper/median_smooth.cpp
          kmeans.cpp sfs/materials.cpp sfs/albedo.cpp sfs/eikonal.cpp sfs/color_sfs.cpp sfs/tsai_shah.cpp sfs/light_estimate.cpp sfs/inflation.cpp sfs/prior_fusion.cpp sfs/soft_silhouette.cpp sfs/cast_shadow.cpp sfs/walls.cpp
          backdrop/backdrop_model.cpp backdrop/backdrop_outline.cpp
          backdrop/half_coverage.cpp backdrop/rim_bands.cpp
          backdrop/neutral_objects.cpp backdrop/shaded_parts.cpp backdrop/box_mean.cpp
  PUBLIC shadescan_base opencv_core opencv_imgproc
  PRIVATE CGAL::CGAL)
# The loops over every pixel (the colour test, the backdrop's surface, the shading's clamps)
# vectorise only where a comparison may be taken as not trapping: the project reads no
# floating-point exception flags, and no result changes by a bit. Not for the CGAL file, whose
# exact predicates rest on the rounding mode.
get_target_property(pipeline_sources shadescan_pipeline SOURCES)
list(FILTER pipeline_sources EXCLUDE REGEX "mesh_cgal\\.cpp$")
set_source_files_properties(${pipeline_sources} PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
