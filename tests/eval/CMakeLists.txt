set(EVAL_TEST_DEPS futureloc::eval futureloc_test_scenes)
futureloc_add_test(eval metrics DEPS ${EVAL_TEST_DEPS})
futureloc_add_test(eval multi_future DEPS futureloc::eval)
futureloc_add_test(eval bootstrap DEPS futureloc::eval)
futureloc_add_test(eval discovery DEPS futureloc::eval)
futureloc_add_test(eval evaluation DEPS ${EVAL_TEST_DEPS})
futureloc_add_test(eval methods DEPS futureloc::eval futureloc_test_training)
futureloc_add_test(eval imported DEPS futureloc::eval)
futureloc_add_test(eval planted_fork DEPS ${EVAL_TEST_DEPS})

# The fuzzers' kept inputs, replayed through the harness code in this build too.
set(FUZZ_DIR ${PROJECT_SOURCE_DIR}/tests/fuzz)
futureloc_add_test(eval fuzz_regressions DEPS ${EVAL_TEST_DEPS}
  SOURCES ${FUZZ_DIR}/fuzz_mesh.cc ${FUZZ_DIR}/fuzz_image.cc ${FUZZ_DIR}/fuzz_text.cc ${FUZZ_DIR}/fuzz_model.cc)
set_source_files_properties(${FUZZ_DIR}/fuzz_mesh.cc PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=FuzzMesh)
set_source_files_properties(${FUZZ_DIR}/fuzz_image.cc PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=FuzzImage)
set_source_files_properties(${FUZZ_DIR}/fuzz_text.cc PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=FuzzText)
set_source_files_properties(${FUZZ_DIR}/fuzz_model.cc PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=FuzzModel)
# Each harness renames its entry point with a definition of its own: each compiles alone.
set_source_files_properties(${FUZZ_DIR}/fuzz_mesh.cc ${FUZZ_DIR}/fuzz_image.cc ${FUZZ_DIR}/fuzz_text.cc
  ${FUZZ_DIR}/fuzz_model.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
futureloc_add_test(eval plot DEPS futureloc::eval)
futureloc_add_test(eval stress DEPS ${EVAL_TEST_DEPS})
