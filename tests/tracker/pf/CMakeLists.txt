add_library(qmocap_tracker_test_scene STATIC test_scene.cc)
target_compile_features(qmocap_tracker_test_scene PUBLIC cxx_std_20)
target_include_directories(qmocap_tracker_test_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qmocap_tracker_test_scene PUBLIC qmocap::tracker)
qmocap_set_warnings(qmocap_tracker_test_scene)

add_executable(qmocap_write_test_sequence write_test_sequence_main.cc)
target_link_libraries(qmocap_write_test_sequence PRIVATE qmocap_tracker_test_scene)
qmocap_set_warnings(qmocap_write_test_sequence)

qmocap_test(tracker pf
  SOURCES
    particle_filter_test.cc
    depth_flip_test.cc
    hand_proposals_test.cc
    chamfer_test.cc
    cost_terms_test.cc
    tracker_test.cc
    lens_test.cc
    camera_pose_test.cc
  DEPS qmocap_tracker_test_scene qmocap::tracker assimp::assimp nlohmann_json::nlohmann_json
)
# The command tests run the built executable.
add_dependencies(tracker_pf qmocap-track qmocap-sequence-video)
