qmocap_executable(qmocap-track-cost-probe
  SOURCES cost_probe_main.cc
  DEPS qmocap::tracker
)

if(TARGET qmocap_tracker_test_scene)
  qmocap_benchmark(tracker_bench
    SOURCES tracker_bench.cc
    DEPS qmocap::tracker qmocap_tracker_test_scene
  )
endif()
