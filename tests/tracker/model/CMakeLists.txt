qmocap_test(model io
  SOURCES io_test.cc
  DEPS qmocap::model)
