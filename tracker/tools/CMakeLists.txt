qmocap_executable(qmocap-track
  SOURCES track_main.cc
  DEPS qmocap::tracker CLI11::CLI11
)
