# Pure library code, no LCM, in three libraries by what they read:
#   stickies_common   the loop's code (geometry, tracking, control, transport,
#                     supervision, the device protocol): OpenCV
#                     core, imgproc, features2d, calib3d and aruco only;
#   stickies_rig      the virtual rig, the evaluation protocol and what a
#                     display shows when (display/, built on rig/patterns):
#                     reads textures (imgcodecs);
#   stickies_content  what the projector shows: images, video, sound
#                     (imgcodecs, videoio).
# imgcodecs and videoio pull in GDAL, GStreamer and FFmpeg, ~220 shared
# libraries that cost a process 0.1-0.3 s to load; the pipeline services
# (capture, the trackers, the controller, the sim and usb projector) link
# stickies_common only, so a restarted one is listening within milliseconds
# (docs/startup.md).
# Order statistics (util/stats.h), on their own and with no dependency, so
# that tools which read only reports (tests/loop's runner) can link them.
# Percentiles are compared to the last bit between runs: no fused
# multiply-add there, whatever the target.
add_library(stickies_stats STATIC util/stats.cpp)
target_include_directories(stickies_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(stickies_stats PRIVATE -ffp-contract=off)

add_library(stickies_common STATIC
  geometry/quad.cpp
  geometry/homography.cpp
  geometry/sl3.cpp
  tracking/frame_roi.cpp
  tracking/frame_crop.cpp
  tracking/esm.cpp
  tracking/esm_kernels.cpp
  tracking/samplers.cpp
  tracking/sampler_kernels.cpp
  tracking/fiducial_pattern.cpp
  tracking/frame_pattern.cpp
  tracking/templates.cpp
  tracking/surface_tracker.cpp
  tracking/fiducial_tracker.cpp
  tracking/aruco_marker.cpp
  tracking/init_motion.cpp
  tracking/initialiser.cpp
  tracking/init_warm_up.cpp
  tracking/reacquire.cpp
  tracking/reacquire_near.cpp
  tracking/surface_prediction.cpp
  tracking/loss_detector.cpp
  tracking/drawn_fiducial.cpp
  tracking/lock_check.cpp
  supervision/reinit_machine.cpp
  supervision/owner_failover.cpp
  supervision/progress_watch.cpp
  supervision/proc_sample.cpp
  supervision/supervisor_config.cpp
  supervision/restart_policy.cpp
  supervision/liveness.cpp
  supervision/watchdog_feed.cpp
  supervision/recording.cpp
  supervision/user_request.cpp
  supervision/standby_policy.cpp
  supervision/clock_offset.cpp
  util/log.cpp
  util/pgm.cpp
  util/prefaulted_buffer.cpp
  util/loop_mode.cpp
  util/alloc_counter.cpp
  util/config.cpp
  util/run_instance.cpp
  util/realtime_policy.cpp
  transport/frame_ring.cpp
  transport/local_bus.cpp
  util/channels.cpp
  tracking/tracking_config.cpp
  control/corner_controller.cpp control/display_timing.cpp control/plant_sim.cpp
  device/projector_protocol.cpp device/shown_history.cpp device/exposure_map.cpp device/board_sequencer.cpp
  device/shown_prediction.cpp
)
target_include_directories(stickies_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stickies_common PUBLIC
  Eigen3::Eigen opencv_core opencv_imgproc opencv_features2d opencv_calib3d ${STICKIES_OPENCV_ARUCO} spdlog::spdlog hwy::hwy yaml-cpp)
# The hot loops are float; let the compiler contract a*b+c.
target_compile_options(stickies_common PRIVATE -ffp-contract=fast -fopenmp-simd)
target_link_libraries(stickies_common PUBLIC nlohmann_json::nlohmann_json stickies_stats)

add_library(stickies_rig STATIC
  rig/pose.cpp rig/camera_model.cpp rig/plane.cpp rig/trajectory.cpp rig/scene.cpp
  rig/render_kernels.cpp rig/renderer.cpp rig/patterns.cpp rig/pattern_canvas.cpp
  rig/rig_config.cpp rig/projector_timeline.cpp rig/shown_alignment.cpp rig/content.cpp
  rig/truth_anchor.cpp rig/command_intake.cpp rig/lockstep_clock.cpp rig/lockstep_outage.cpp rig/realtime_clock.cpp
  eval/protocol.cpp eval/report.cpp
  display/projector_picture.cpp display/display_sequence.cpp display/window_placement.cpp
)
target_link_libraries(stickies_rig PUBLIC stickies_common opencv_imgcodecs)
target_compile_options(stickies_rig PRIVATE -ffp-contract=fast -fopenmp-simd)

add_library(stickies_content STATIC
  content/image_source.cpp content/video_file_source.cpp content/animation_source.cpp
  content/wav_file.cpp content/audio_spectrum_source.cpp content/annotation_overlay.cpp
  content/bitplane_sequence.cpp content/observer_picture.cpp content/content_config.cpp
)
target_link_libraries(stickies_content PUBLIC stickies_rig opencv_imgcodecs opencv_videoio)
target_compile_options(stickies_content PRIVATE -ffp-contract=fast -fopenmp-simd)
