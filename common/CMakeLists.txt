# Pure library code: geometry, tracking, and (later) the virtual rig. No LCM.
add_library(stickies_common STATIC
  geometry/quad.cpp
  geometry/homography.cpp
  geometry/sl3.cpp
  tracking/frame_roi.cpp
  tracking/esm.cpp
  tracking/esm_kernels.cpp
  tracking/samplers.cpp
  tracking/sampler_kernels.cpp
  tracking/fiducial_pattern.cpp
  tracking/templates.cpp
  tracking/surface_tracker.cpp
  tracking/fiducial_tracker.cpp
  tracking/aruco_marker.cpp
  tracking/initialiser.cpp
  tracking/loss_detector.cpp
  supervision/reinit_machine.cpp
  util/log.cpp
  util/alloc_counter.cpp
  util/config.cpp
  transport/frame_ring.cpp
  transport/local_bus.cpp
  util/channels.cpp
  tracking/tracking_config.cpp
  eval/protocol.cpp
  eval/report.cpp
  rig/pose.cpp
  rig/camera_model.cpp
  rig/plane.cpp
  rig/trajectory.cpp
  rig/scene.cpp
  rig/render_kernels.cpp
  rig/renderer.cpp
  rig/patterns.cpp
  rig/pattern_canvas.cpp
  rig/rig_config.cpp
  control/corner_controller.cpp control/plant_sim.cpp
  rig/projector_timeline.cpp
  rig/shown_alignment.cpp
  rig/content.cpp
  device/projector_protocol.cpp
  display/projector_picture.cpp display/display_sequence.cpp display/window_placement.cpp
  content/image_source.cpp content/video_file_source.cpp content/animation_source.cpp
  content/wav_file.cpp content/audio_spectrum_source.cpp content/annotation_overlay.cpp
  content/bitplane_sequence.cpp content/observer_picture.cpp content/content_config.cpp
)
target_include_directories(stickies_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_common PUBLIC
  Eigen3::Eigen ${OpenCV_LIBS} spdlog::spdlog hwy::hwy yaml-cpp)
# The hot loops are float; let the compiler contract a*b+c.
target_compile_options(stickies_common PRIVATE -ffp-contract=fast -fopenmp-simd)
target_link_libraries(stickies_common PUBLIC nlohmann_json::nlohmann_json)
