qmocap_test(tools full_disk_test
  SOURCES full_disk_test.cc
  DEPS qmocap::model
  LABELS gl
)
add_dependencies(tools_full_disk_test qmocap-synth qmocap-track qmocap-eval
                 qmocap-bench qmocap-sequence-video)
