# Google Benchmark programs; bench/run_benchmarks.sh runs them all and the
# whole-command timings, and writes the figures for docs/performance.md.
if(NOT FUTURELOC_PREDICTOR_ONLY)
  futureloc_add_benchmark(scenes SOURCES scenes_bench.cc DEPS futureloc::scenes futureloc_test_scenes)
  futureloc_add_benchmark(render SOURCES render_bench.cc DEPS futureloc::render)
  futureloc_add_benchmark(sim SOURCES sim_bench.cc DEPS futureloc::sim futureloc_test_scenes)
  futureloc_add_benchmark(corpus SOURCES corpus_bench.cc DEPS futureloc::corpus)
endif()
futureloc_add_benchmark(predictor SOURCES predictor_bench.cc DEPS futureloc_test_training futureloc::nanoflann futureloc::hnswlib)
