# eval: corpus generation, evaluation and reports. Depends on every module before it.
futureloc_add_library(eval
  SOURCES
    corpus.cc
    corpus_config.cc
    evaluation.cc
    metrics.cc
    module_info.cc
    occlusion_labels.cc
    plot.cc
    report.cc
    training_set.cc
  PUBLIC_DEPS futureloc::core futureloc::scenes futureloc::predictor futureloc::render futureloc::sim
  PRIVATE_DEPS futureloc::assimp futureloc::yaml futureloc::opencv)
