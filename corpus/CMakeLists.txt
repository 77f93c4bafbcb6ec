# corpus: generating synthetic corpora (config, units, per-frame products,
# exact ground labels, writing, layout, verification, workers). Depends on
# every module before it; evaluation reads what it writes.
futureloc_add_library(corpus
  SOURCES
    config.cc
    crowd_annotations.cc
    external_scene.cc
    frame_products.cc
    frame_writer.cc
    futloc_dataset.cc
    futloc_layout.cc
    generation.cc
    generation_report.cc
    generator.cc
    labels.cc
    layout.cc
    maintenance.cc
    track_export.cc
    webdataset.cc
  PUBLIC_DEPS futureloc::core futureloc::predictor futureloc::scenes futureloc::render futureloc::sim
  PRIVATE_DEPS futureloc::yaml)
