qmocap_benchmark(bench_model
  SOURCES projection_bench.cc
  DEPS qmocap::model)
