qmocap_test(model io
  SOURCES io_test.cc
  DEPS qmocap::model)

qmocap_test(model geometry
  SOURCES
    test_scene.cc
    kinematics_test.cc
    projection_test.cc
    hidden_lines_test.cc
    segment_sweep_test.cc
  DEPS qmocap::model)

# Replaces the global operator new to count allocations: a binary of its own.
qmocap_test(model allocation
  SOURCES test_scene.cc allocation_test.cc
  DEPS qmocap::model)
