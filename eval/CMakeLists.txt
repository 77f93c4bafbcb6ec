# eval: the paper's experiments on a corpus: the methods (one file each in
# methods/), scoring, analyses, the report, and the stress sweeps. Depends on
# corpus (what it reads and, for stress, generates) and the modules before it.
futureloc_add_library(eval
  SOURCES
    analyses.cc
    bootstrap.cc
    discovery.cc
    document.cc
    evaluation.cc
    frames.cc
    methods/depth_retrieval.cc
    methods/egospace.cc
    methods/egospace_nms.cc
    methods/external.cc
    methods/going_straight.cc
    methods/ground_plane_2d.cc
    methods/pure_2d.cc
    methods/registry.cc
    metrics.cc
    multi_future.cc
    plot.cc
    report.cc
    scoring.cc
    stress.cc
    views.cc
  PUBLIC_DEPS futureloc::core futureloc::predictor futureloc::corpus
  PRIVATE_DEPS futureloc::opencv)
# The report names the version that wrote it (only report.cc rebuilds when it changes).
set_source_files_properties(report.cc PROPERTIES COMPILE_DEFINITIONS FUTURELOC_VERSION="${PROJECT_VERSION}")
