qmocap_library(model
  SOURCES
    camera.cc
    dof.cc
    error.cc
    hidden_lines.cc
    kinematics.cc
    model.cc
    model_io.cc
    output.cc
    pose_csv.cc
    progress.cc
    projection.cc
    quadric.cc
    segment_sweep.cc
    sequence.cc
    yaml_util.cc
  DEPS
    Eigen3::Eigen
    yaml-cpp
)

add_subdirectory(tools)

# The projection calls std::sqrt in its inner loops and never reads errno:
# without errno the compiler emits the square-root instruction inline instead
# of a guarded call into libm (the results are the same, correctly rounded).
target_compile_options(qmocap_model PRIVATE -fno-math-errno)
