# Draws the projected model of docs/model.md (OpenCV is used here only; the
# model library does not depend on it).
qmocap_executable(qmocap-model-figure
  SOURCES model_figure_main.cc
  DEPS qmocap::model CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs
)
