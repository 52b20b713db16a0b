# eval: metrics, thresholds, reports and plots (qmocap::eval), the benchmark
# suite runner (qmocap::bench), and the two commands. Depends on the model
# library only: no OpenCV, no GL.
qmocap_library(eval
  SOURCES
    evaluate.cc
    input.cc
    metrics.cc
    plots.cc
    process.cc
    report.cc
    thresholds.cc
  DEPS
    qmocap::model
    nlohmann_json::nlohmann_json
)

qmocap_executable(qmocap-eval
  SOURCES eval_main.cc
  DEPS qmocap::eval CLI11::CLI11
)

qmocap_library(bench
  SOURCES
    bench.cc
    suite.cc
  DEPS
    qmocap::eval
    Threads::Threads
)

qmocap_executable(qmocap-bench
  SOURCES bench_main.cc
  DEPS qmocap::bench CLI11::CLI11
)
