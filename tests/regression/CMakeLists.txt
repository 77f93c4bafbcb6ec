# The tiny corpus, evaluated and compared with committed expected values.
add_test(NAME regression/metrics COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:futureloc>)
set_tests_properties(regression/metrics PROPERTIES LABELS "regression" TIMEOUT 600)
