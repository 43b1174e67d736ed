# rbslam_mono_sim: the 3-D scene of Tomono's Fig. 4 (landmarks, circle / straight-line camera
# paths, noisy feature tracks with outliers), used by examples, the Fig. 4 tool and tests.
# rbslam_mono_sim_tool: writes a scene to text files (TUM ground truth, observations,
# landmarks) and an SVG. Hosted only; may use the standard library.
if(RBSLAM_BARE_METAL)
  return()
endif()
add_library(rbslam_mono_sim STATIC src/scene.cc)
target_include_directories(rbslam_mono_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rbslam_mono_sim PUBLIC rbslam::base rbslam::geometry)
rbslam_relaxed(rbslam_mono_sim)
