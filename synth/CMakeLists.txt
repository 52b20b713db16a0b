# synth: headless renderer of ground-truth sequences. OpenGL, OSMesa and EGL
# are opened with dlopen at run time (gl_context.cc), never linked: see the
# libGL/libOSMesa pitfall in DESIGN.md.
find_path(QMOCAP_SPNG_INCLUDE_DIR spng.h REQUIRED)
find_library(QMOCAP_SPNG_LIBRARY spng REQUIRED)
find_path(QMOCAP_GL_INCLUDE_DIR GL/glcorearb.h REQUIRED)
find_path(QMOCAP_EGL_INCLUDE_DIR EGL/egl.h REQUIRED)

qmocap_library(synth
  SOURCES
    bvh.cc
    bvh_mapping.cc
    effects.cc
    gl_api.cc
    gl_context.cc
    mesh.cc
    motion.cc
    png_io.cc
    props.cc
    renderer.cc
    scene.cc
    synth.cc
    textures.cc
  DEPS
    qmocap::model
    opencv_core
    opencv_imgproc
    opencv_imgcodecs
    Eigen3::Eigen
    yaml-cpp
    Threads::Threads
  PRIVATE_DEPS
    assimp::assimp
    ${QMOCAP_SPNG_LIBRARY}
    ${CMAKE_DL_LIBS}
)
target_include_directories(qmocap_synth PUBLIC ${QMOCAP_GL_INCLUDE_DIR}
                                        PRIVATE ${QMOCAP_SPNG_INCLUDE_DIR}
                                                ${QMOCAP_EGL_INCLUDE_DIR})

qmocap_executable(qmocap-synth SOURCES main.cc DEPS qmocap::synth CLI11::CLI11)
qmocap_executable(qmocap-synth-sheet SOURCES contact_sheet_main.cc
                  DEPS qmocap::model opencv_core opencv_imgproc opencv_imgcodecs CLI11::CLI11)
