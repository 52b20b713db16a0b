qmocap_benchmark(eval_bench
  SOURCES eval_bench.cc
  DEPS qmocap::eval
)
