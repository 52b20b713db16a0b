qmocap_test(synth scene
  SOURCES scene_test.cc
  DEPS qmocap::synth opencv_core)

qmocap_test(synth bvh
  SOURCES bvh_test.cc
  DEPS qmocap::synth)

qmocap_test(synth bvh_mapping
  SOURCES bvh_mapping_test.cc
  DEPS qmocap::synth)

qmocap_test(synth render
  SOURCES render_test.cc
  DEPS qmocap::synth opencv_imgproc opencv_imgcodecs
  LABELS gl)

qmocap_test(synth cli
  SOURCES cli_test.cc
  DEPS qmocap::synth opencv_imgcodecs
  LABELS gl)
add_dependencies(synth_cli qmocap-synth)

qmocap_test(synth plausibility
  SOURCES plausibility_test.cc
  DEPS qmocap::synth qmocap::tracker)
