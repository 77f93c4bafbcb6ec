set(EVAL_TEST_DEPS futureloc::eval futureloc_test_scenes)
futureloc_add_test(eval corpus_config DEPS ${EVAL_TEST_DEPS})
futureloc_add_test(eval occlusion_labels DEPS ${EVAL_TEST_DEPS})
futureloc_add_test(eval corpus DEPS ${EVAL_TEST_DEPS})
