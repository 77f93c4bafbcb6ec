set(EVAL_TEST_DEPS futureloc::eval futureloc_test_scenes)
futureloc_add_test(eval corpus_config DEPS ${EVAL_TEST_DEPS})
futureloc_add_test(eval occlusion_labels DEPS ${EVAL_TEST_DEPS})
futureloc_add_test(eval corpus DEPS ${EVAL_TEST_DEPS})

# The corpus read with numpy, OpenCV, pandas and xxhash alone (docs/dataset.md).
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SYSTEM_PYTHON3)
  add_test(NAME eval/python_readers COMMAND ${SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/read_corpus.py)
  set_tests_properties(eval/python_readers PROPERTIES LABELS "eval" TIMEOUT 300
    ENVIRONMENT "FUTURELOC_BIN=$<TARGET_FILE:futureloc>;LP_NUM_THREADS=1")
endif()
futureloc_add_test(eval metrics DEPS ${EVAL_TEST_DEPS})
futureloc_add_test(eval evaluation DEPS ${EVAL_TEST_DEPS})

# The fuzzers' kept inputs, replayed through the harness code in this build too.
set(FUZZ_DIR ${PROJECT_SOURCE_DIR}/tests/fuzz)
futureloc_add_test(eval fuzz_regressions DEPS ${EVAL_TEST_DEPS}
  SOURCES ${FUZZ_DIR}/fuzz_mesh.cc ${FUZZ_DIR}/fuzz_image.cc ${FUZZ_DIR}/fuzz_text.cc ${FUZZ_DIR}/fuzz_model.cc)
set_source_files_properties(${FUZZ_DIR}/fuzz_mesh.cc PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=FuzzMesh)
set_source_files_properties(${FUZZ_DIR}/fuzz_image.cc PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=FuzzImage)
set_source_files_properties(${FUZZ_DIR}/fuzz_text.cc PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=FuzzText)
set_source_files_properties(${FUZZ_DIR}/fuzz_model.cc PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=FuzzModel)
