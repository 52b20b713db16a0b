add_library(qmocap_eval_test_util STATIC eval_test_util.cc)
target_link_libraries(qmocap_eval_test_util PUBLIC qmocap::model GTest::gtest)
target_compile_features(qmocap_eval_test_util PUBLIC cxx_std_20)
qmocap_set_warnings(qmocap_eval_test_util)

qmocap_test(eval metrics_test
  SOURCES metrics_test.cc
  DEPS qmocap::eval qmocap_eval_test_util
)

qmocap_test(eval eval_cli_test
  SOURCES eval_cli_test.cc
  DEPS qmocap_eval_test_util nlohmann_json::nlohmann_json
)
add_dependencies(eval_eval_cli_test qmocap-eval)

qmocap_test(eval thresholds_test
  SOURCES thresholds_test.cc
  DEPS qmocap::eval qmocap_eval_test_util
)

# Stand-ins for qmocap-synth and qmocap-track, so qmocap-bench is tested on
# its own.
foreach(fake fake_synth fake_track)
  add_executable(eval_${fake} ${fake}.cc)
  target_link_libraries(eval_${fake} PRIVATE qmocap_eval_test_util yaml-cpp)
  target_compile_features(eval_${fake} PRIVATE cxx_std_20)
  qmocap_set_warnings(eval_${fake})
endforeach()

qmocap_test(eval bench_test
  SOURCES bench_test.cc
  DEPS qmocap::bench qmocap_eval_test_util nlohmann_json::nlohmann_json
)
target_compile_definitions(eval_bench_test PRIVATE
  FAKE_SYNTH_PATH="$<TARGET_FILE:eval_fake_synth>"
  FAKE_TRACK_PATH="$<TARGET_FILE:eval_fake_track>")
add_dependencies(eval_bench_test qmocap-bench eval_fake_synth eval_fake_track)
