qmocap_executable(qmocap-track
  SOURCES track_main.cc
  DEPS qmocap::tracker CLI11::CLI11
)

qmocap_executable(qmocap-sequence-video
  SOURCES sequence_video_main.cc
  DEPS qmocap::tracker CLI11::CLI11
)
