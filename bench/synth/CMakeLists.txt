qmocap_benchmark(synth_bench SOURCES synth_bench.cc DEPS qmocap::synth)
target_compile_definitions(synth_bench PRIVATE QMOCAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
